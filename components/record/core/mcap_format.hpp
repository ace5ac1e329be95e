// MCAP recording files (https://mcap.dev/spec, major version 0): the records and constants that
// the writer (mcap_writer.hpp) and the readers (mcap_reader.hpp) share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace ptg::record {

// Record types of the MCAP specification. 0x80-0xFF are for application extensions; readers
// skip every opcode they do not know.
enum class McapOpcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The 8 bytes that open and close every MCAP file: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::size_t kMcapMagicSize = 8;
// Record framing: 1 byte opcode, then the content length as uint64.
inline constexpr std::size_t kMcapRecordPrefixSize = 9;

struct McapSchema {
  std::uint16_t id = 0;  // never 0 in a valid file
  std::string name;
  std::string encoding;  // e.g. "ros2msg", "jsonschema", "" for none
  std::vector<std::byte> data;
  bool operator==(const McapSchema&) const = default;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // e.g. "cdr", "json"
  std::map<std::string, std::string> metadata;
  bool operator==(const McapChannel&) const = default;
};

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::byte> payload;
  bool operator==(const McapMessage&) const = default;
};

// A message as the streaming reader hands it out: `payload` points into the reader's chunk
// buffer and is valid only during the callback.
struct McapMessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::span<const std::byte> payload;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;  // 0 when the file has no messages
  std::uint64_t message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  bool operator==(const McapStatistics&) const = default;
};

struct McapChunkIndex {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;  // file offset of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        // whole record, opcode and length prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel id -> file offset
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  bool operator==(const McapChunkIndex&) const = default;
};

struct McapSummaryOffset {
  McapOpcode group_opcode = McapOpcode::kHeader;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

// The summary section of a complete file: copies of the schemas and channels, the statistics
// and the chunk index, for tools that must not scan the whole recording.
struct McapSummary {
  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::optional<McapStatistics> statistics;
  std::vector<McapChunkIndex> chunk_indexes;
  std::vector<McapSummaryOffset> summary_offsets;
};

// A file that is not valid MCAP (bad magic, bad CRC, malformed record, unsupported
// compression). The message starts with the path and names the file offset where it can.
class McapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
// Closes a std::FILE owned by a unique_ptr.
struct FileCloser {
  void operator()(std::FILE* file) const;
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace detail

}  // namespace ptg::record
