// MCAP recording files (https://mcap.dev/spec, major version 0): a writer for the recorder and
// a reader for the player and tools, in plain C++ with no third-party code.
//
// Layout the writer produces:
//   Magic Header [Schema|Channel]* ([Chunk MessageIndex*] [Schema|Channel]*)* DataEnd
//   Schema* Channel* Statistics ChunkIndex* SummaryOffset* Footer Magic
// Chunks are uncompressed (compression ""), each carries the CRC-32 of its records, and the file
// is flushed after each chunk: a recording cut by a crash keeps every closed chunk, and the reader
// returns all of them with `truncated_at` set instead of failing.
//
// Readers: McapReader::read_all (whole file in memory), McapReader::scan (push, callbacks) and
// McapCursor (pull, one message per call, for a player); the last two hold one chunk at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "components/record/core/crc32.hpp"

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

namespace detail {
// Closes a std::FILE owned by a unique_ptr.
struct FileCloser {
  void operator()(std::FILE* file) const;
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Writer

struct McapWriterOptions {
  // An open chunk is written out once its records reach this many bytes; a crash loses at most
  // the open chunk, so this trades file overhead against data at risk.
  std::size_t chunk_size_bytes = std::size_t{1} << 20U;
  std::string profile;  // "" or an "x-" custom profile
  std::string library = "ptgraph";
};

// Writes one MCAP file. Not thread-safe: one recorder thread owns it. Not movable, because the
// destructor finishes the file; hold it in a unique_ptr or optional to pass it around.
class McapWriter {
 public:
  // Creates (truncates) `path` and writes the magic and Header record.
  // Throws std::runtime_error naming the path and the system error when it cannot.
  explicit McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  // Finishes the file like close(), but never throws: an error there is lost, so call close()
  // to learn about it.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  McapWriter(McapWriter&&) = delete;
  McapWriter& operator=(McapWriter&&) = delete;

  // Registers a schema and writes its record to the data section; ids count from 1.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding,
                           std::span<const std::byte> data);
  // Registers a channel and writes its record; ids count from 1. schema_id 0 means no schema;
  // any other value must have come from add_schema (std::invalid_argument otherwise).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // Appends a message to the open chunk. Its sequence is the number of messages written on the
  // channel before it (0, 1, 2, ...; wraps at 2^32). Throws std::invalid_argument for a channel
  // id that add_channel did not return, std::logic_error after close().
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::byte> payload);
  // Writes out the open chunk (if any) and flushes the file to the operating system.
  void flush();
  // Writes the open chunk, DataEnd, the summary, Footer and closing magic, and closes the file.
  // A second call does nothing. Throws std::runtime_error on an I/O error.
  void close();

  [[nodiscard]] bool is_open() const { return state_ == State::kOpen; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::uint64_t messages_written() const { return message_count_; }
  // Bytes handed to the file so far; the open chunk is not counted until it is written.
  [[nodiscard]] std::uint64_t bytes_written() const { return file_offset_; }
  [[nodiscard]] std::uint64_t chunks_written() const { return chunk_indexes_.size(); }
  // Bytes of records waiting in the open chunk.
  [[nodiscard]] std::size_t open_chunk_bytes() const { return chunk_records_.size(); }

 private:
  enum class State : std::uint8_t { kOpen, kClosed, kFailed };
  struct ChannelState {
    McapChannel channel;
    std::uint32_t next_sequence = 0;
    std::uint64_t message_count = 0;
  };
  struct IndexEntry {
    std::uint64_t log_time_ns;
    std::uint64_t offset;  // into the chunk's uncompressed records
  };

  void require_open(std::string_view operation) const;
  void close_chunk();
  void write_summary_and_footer();
  // Writes bytes to the file, counting them and feeding the running CRC; marks the writer failed
  // and throws on a short write.
  void emit(std::span<const std::byte> bytes);
  void flush_file();

  std::filesystem::path path_;
  McapWriterOptions options_;
  detail::FilePtr file_;
  State state_ = State::kOpen;
  std::uint64_t file_offset_ = 0;
  // CRC of everything written since the start of the current section (data, then summary).
  Crc32 running_crc_;

  std::vector<McapSchema> schemas_;     // id i + 1 at index i
  std::vector<ChannelState> channels_;  // id i + 1 at index i

  std::vector<std::byte> chunk_records_;
  std::map<std::uint16_t, std::vector<IndexEntry>> chunk_message_index_;
  std::uint64_t chunk_start_time_ns_ = 0;
  std::uint64_t chunk_end_time_ns_ = 0;

  std::vector<McapChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_log_time_ns_ = 0;
  std::uint64_t last_log_time_ns_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Reader

// A file that is not valid MCAP (bad magic, bad CRC, malformed record, unsupported
// compression). The message starts with the path and names the file offset where it can.
class McapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapReadOptions {
  // Check the chunk, data section and summary CRCs where the file has them (nonzero).
  bool verify_crcs = true;
};

// One chunk as found in the data section.
struct McapChunkInfo {
  std::uint64_t offset = 0;  // file offset of the Chunk record's opcode
  std::uint64_t length = 0;  // whole record, opcode and length prefix included
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t message_count = 0;
  std::uint64_t uncompressed_size = 0;
};

// What a scan of a file found, except the messages themselves.
struct McapScanResult {
  std::string profile;
  std::string library;
  std::vector<McapSchema> schemas;    // distinct ids, in order of first appearance
  std::vector<McapChannel> channels;  // distinct ids, in order of first appearance
  std::vector<McapChunkInfo> chunks;  // every complete chunk, in file order
  std::uint64_t message_count = 0;
  // The summary section, present only for a complete file whose footer points at one.
  std::optional<McapSummary> summary;
  // Set when the file ends before its closing magic (a recording cut by a crash): the offset of
  // the first record that is missing or incomplete. Everything before it was returned.
  std::optional<std::uint64_t> truncated_at;
  std::string truncation_reason;

  [[nodiscard]] bool truncated() const { return truncated_at.has_value(); }
};

struct McapContents : McapScanResult {
  std::vector<McapMessage> messages;  // in file order
};

// Callbacks of a streaming scan, each optional. They run in file order; a schema or channel is
// reported once, when first seen. on_chunk runs after the messages of its chunk.
struct McapVisitor {
  std::function<void(const McapSchema&)> on_schema;
  std::function<void(const McapChannel&)> on_channel;
  std::function<void(const McapMessageView&)> on_message;
  std::function<void(const McapChunkInfo&)> on_chunk;
};

class McapReader {
 public:
  explicit McapReader(McapReadOptions options = {}) : options_(options) {}

  // Reads the whole file into memory. Throws McapFormatError for a file that is not MCAP
  // ("PATH: not an MCAP file (bad magic)") or is corrupt, std::runtime_error when it cannot be
  // opened; a truncated file is not an error (see McapScanResult::truncated_at).
  [[nodiscard]] McapContents read_all(const std::filesystem::path& path) const;

  // Reads the file front to back, holding one record (at most one chunk) in memory at a time, so
  // a player can replay a recording larger than memory. Same errors as read_all.
  McapScanResult scan(const std::filesystem::path& path, const McapVisitor& visitor) const;

  // Reads only the footer and summary section, without touching the data section. nullopt when
  // the file has no footer (truncated) or no summary. Throws McapFormatError for bad magic, a
  // summary CRC mismatch or a malformed summary.
  [[nodiscard]] std::optional<McapSummary> read_summary(const std::filesystem::path& path) const;

 private:
  McapReadOptions options_;
};

// Pull-based reader for a player: hands out one message per next() in file order, holding at
// most one chunk's records in memory, so a recording of gigabytes replays in constant memory.
// Same checks and errors as read_all (CRCs, a message before its channel, unknown opcodes
// skipped), and a truncated file ends where read_all's result ends. Not thread-safe. Movable; a
// moved-from cursor may only be destroyed or assigned to.
class McapCursor {
 public:
  // Opens `path` and checks the opening magic. Throws std::runtime_error naming the path when it
  // cannot be opened, McapFormatError when it is not MCAP. A file with a valid summary section
  // has its schemas, channels and statistics known at once; an invalid summary is not an error
  // here, but where read_all reports it: at the Footer, after the last message.
  explicit McapCursor(const std::filesystem::path& path, McapReadOptions options = {});
  ~McapCursor();
  McapCursor(McapCursor&&) noexcept;
  McapCursor& operator=(McapCursor&&) noexcept;
  McapCursor(const McapCursor&) = delete;
  McapCursor& operator=(const McapCursor&) = delete;

  // The next message in file order, with its own copy of the payload; nullopt at the end of the
  // file, or where a cut file stops (then truncated() is true), and on every call after that.
  // Throws McapFormatError for a corrupt file, where read_all would; the cursor then stays
  // failed, each later call throwing the same error, until rewind().
  [[nodiscard]] std::optional<McapMessage> next();

  // Back to the first message, for looping playback; the file stays open (a recording that grows
  // meanwhile is read to the size it had when the cursor opened it). schemas() and channels()
  // keep what they know. Throws like the constructor if the file changed under the cursor.
  void rewind();

  // By id: every schema and channel from the summary and those passed so far in this or an
  // earlier pass, so each message's channel (and its schema) is here when next() returns it.
  // Where the data section defines an id differently from the summary, the data section's
  // definition, which its messages are decoded with, replaces the summary's once passed.
  [[nodiscard]] const std::map<std::uint16_t, McapSchema>& schemas() const;
  [[nodiscard]] const std::map<std::uint16_t, McapChannel>& channels() const;
  // The summary section, read when the cursor opened the file; nullopt when the file has none or
  // it is invalid. Its statistics give a player the message count and time range up front.
  [[nodiscard]] const std::optional<McapSummary>& summary() const;

  // As in McapScanResult, for a file cut before its end: set once the pass reaches the cut, at
  // the latest when next() returns nullopt there.
  [[nodiscard]] bool truncated() const;
  [[nodiscard]] std::optional<std::uint64_t> truncated_at() const;
  [[nodiscard]] const std::string& truncation_reason() const;

  // The largest record buffer (one chunk's records, or one record outside chunks, or one
  // summary record at open) the cursor has held, in bytes of capacity, over all passes. Payloads
  // returned by next() belong to the caller and are not counted.
  [[nodiscard]] std::size_t largest_buffer_bytes() const;

 private:
  struct Impl;  // the scanner of mcap.cpp, which the header does not need to show
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptg::record
