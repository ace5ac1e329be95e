// The bytes of MCAP records, for mcap_writer.cpp and the readers only (the public headers do not
// include it): little-endian fields, record framing, the magic, and each record's encoding next
// to its parsing, so that the two sides of one layout are read and changed together.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "components/record/core/mcap_format.hpp"

namespace ptg::record::detail {

inline constexpr std::array<std::byte, kMcapMagicSize> kMagic = {
    std::byte{0x89}, std::byte{'M'},  std::byte{'C'},  std::byte{'A'},
    std::byte{'P'},  std::byte{0x30}, std::byte{'\r'}, std::byte{'\n'}};

// Fixed part of a Chunk record before the compression string: message_start_time,
// message_end_time, uncompressed_size (uint64 each) and uncompressed_crc (uint32).
inline constexpr std::size_t kChunkFixedFieldsSize = 8 + 8 + 8 + 4;
// Fixed part of a Message record before its data: channel_id, sequence, log_time, publish_time.
inline constexpr std::size_t kMessageFixedFieldsSize = 2 + 4 + 8 + 8;
// Footer content: summary_start, summary_offset_start (uint64 each), summary_crc (uint32).
inline constexpr std::size_t kFooterContentSize = 8 + 8 + 4;
// The summary CRC covers the footer up to and including summary_offset_start.
inline constexpr std::size_t kFooterCrcCoveredSize = kMcapRecordPrefixSize + 8 + 8;
inline constexpr std::size_t kFooterRecordSize = kMcapRecordPrefixSize + kFooterContentSize;

// ----- Error text and files ----------------------------------------------------------------

std::string system_error_text(int error_number);
std::string hex(std::uint64_t value, int digits);
std::string opcode_text(std::uint8_t opcode);
// The record type's name in the specification, for errors: "Chunk", "unknown", ...
std::string_view record_name(std::uint8_t opcode);
// One of the opcodes the specification defines (0x01-0x0F).
bool is_known_opcode(std::uint8_t opcode);

// The one place a std::FILE is opened: it goes straight into its owning unique_ptr.
// `purpose` completes "cannot open for ..." in the error.
FilePtr open_file(const std::filesystem::path& path, const char* mode, std::string_view purpose);
// Opens `path` for writing under an exclusive lock that lasts as long as the file stays open
// (an open file description lock: another writer, in this process or another, is refused),
// then empties it; with `replace` false an existing file is refused instead, untouched. The
// errors name the path, and for a locked file the process holding the lock.
FilePtr open_exclusive_for_writing(const std::filesystem::path& path, bool replace);

// ----- Little-endian encoding --------------------------------------------------------------

inline void put_uint(std::vector<std::byte>& out, std::uint64_t value, std::size_t width) {
  for (std::size_t i = 0; i < width; ++i) {
    out.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFFU));
  }
}
inline void put_u8(std::vector<std::byte>& out, std::uint8_t value) {
  put_uint(out, value, 1);
}
inline void put_u16(std::vector<std::byte>& out, std::uint16_t value) {
  put_uint(out, value, 2);
}
inline void put_u32(std::vector<std::byte>& out, std::uint32_t value) {
  put_uint(out, value, 4);
}
inline void put_u64(std::vector<std::byte>& out, std::uint64_t value) {
  put_uint(out, value, 8);
}
inline void put_bytes(std::vector<std::byte>& out, std::span<const std::byte> bytes) {
  out.insert(out.end(), bytes.begin(), bytes.end());
}

// MCAP prefixes strings, schema data, arrays and maps with a uint32 byte length; `what` names
// the field in the std::invalid_argument thrown for one over 4 GiB.
std::uint32_t checked_u32_length(std::size_t length, std::string_view what);
void put_string(std::vector<std::byte>& out, std::string_view text, std::string_view what);
void put_string_map(std::vector<std::byte>& out, const std::map<std::string, std::string>& map,
                    std::string_view what);
void put_u16_u64_map(std::vector<std::byte>& out,
                     const std::map<std::uint16_t, std::uint64_t>& map);

// The opcode and content length that open every record.
void put_record_prefix(std::vector<std::byte>& out, McapOpcode opcode,
                       std::uint64_t content_length);
std::vector<std::byte> framed_record(McapOpcode opcode, std::span<const std::byte> content);

// ----- Little-endian decoding --------------------------------------------------------------

inline std::uint64_t read_uint_le(std::span<const std::byte> bytes) {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    value |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  }
  return value;
}

// Reads the fields of one record; running past its end is a format error naming the record.
// The error text is built only on failure, so a replay does not allocate per message.
class ByteCursor {
 public:
  ByteCursor(std::span<const std::byte> bytes, const std::filesystem::path& path,
             std::uint64_t record_offset, std::string_view record_name)
      : bytes_(bytes), path_(path), record_offset_(record_offset), record_name_(record_name) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() { return uint(8); }

  std::span<const std::byte> bytes(std::uint64_t count) {
    if (count > remaining()) fail("a field runs past the end of the record");
    const auto field = bytes_.subspan(position_, static_cast<std::size_t>(count));
    position_ += field.size();
    return field;
  }
  std::span<const std::byte> rest() { return bytes(remaining()); }

  std::string string();
  std::vector<std::byte> byte_vector(std::uint64_t count);
  std::map<std::string, std::string> string_map();
  std::map<std::uint16_t, std::uint64_t> u16_u64_map();

  [[nodiscard]] std::size_t position() const { return position_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - position_; }

  [[noreturn]] void fail(std::string_view problem) const;

 private:
  std::uint64_t uint(std::size_t width) { return read_uint_le(bytes(width)); }

  std::span<const std::byte> bytes_;
  const std::filesystem::path& path_;
  std::uint64_t record_offset_;
  std::string_view record_name_;
  std::size_t position_ = 0;
};

// ----- Records: the writer's encoding, then the readers' parsing ---------------------------

struct RecordPrefix {
  std::uint8_t opcode = 0;
  std::uint64_t content_length = 0;
};
inline RecordPrefix parse_record_prefix(ByteCursor& cursor) {
  RecordPrefix prefix;
  prefix.opcode = cursor.u8();
  prefix.content_length = cursor.u64();
  return prefix;
}

std::vector<std::byte> header_record(std::string_view profile, std::string_view library);

std::vector<std::byte> schema_record(const McapSchema& schema);
McapSchema parse_schema(ByteCursor& cursor);

std::vector<std::byte> channel_record(const McapChannel& channel);
McapChannel parse_channel(ByteCursor& cursor);

// Appends the whole Message record to `out` (a chunk's records).
void put_message_record(std::vector<std::byte>& out, const McapMessageView& message);
// Inline: a replay parses one per message.
inline McapMessageView parse_message(ByteCursor& cursor) {
  McapMessageView message;
  message.channel_id = cursor.u16();
  message.sequence = cursor.u32();
  message.log_time_ns = cursor.u64();
  message.publish_time_ns = cursor.u64();
  message.payload = cursor.rest();
  return message;
}

// The fields of a Chunk record before its records.
struct ChunkFields {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::uint64_t records_size = 0;
};
// The prefix and fields of a Chunk record; its `records_size` bytes of records follow apart, so
// that a large chunk is never copied.
std::vector<std::byte> chunk_record_head(const ChunkFields& fields);
// Leaves the cursor at the first byte of the records.
ChunkFields parse_chunk_fields(ByteCursor& cursor);

std::vector<std::byte> data_end_record(std::uint32_t data_section_crc);

std::vector<std::byte> statistics_record(const McapStatistics& statistics);
McapStatistics parse_statistics(ByteCursor& cursor);

std::vector<std::byte> chunk_index_record(const McapChunkIndex& index);
McapChunkIndex parse_chunk_index(ByteCursor& cursor);

std::vector<std::byte> summary_offset_record(const McapSummaryOffset& offset);
McapSummaryOffset parse_summary_offset(ByteCursor& cursor);

// Takes the records that only the summary section holds; false for any other opcode.
bool add_summary_record(McapSummary& summary, std::uint8_t opcode, ByteCursor& cursor);

struct FooterFields {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
// The Footer record up to the summary CRC (kFooterCrcCoveredSize bytes): the CRC covers these
// bytes, so the writer appends it as a uint32 once they have been counted.
std::vector<std::byte> footer_record_head(std::uint64_t summary_start,
                                          std::uint64_t summary_offset_start);
FooterFields parse_footer(ByteCursor& cursor);

}  // namespace ptg::record::detail
