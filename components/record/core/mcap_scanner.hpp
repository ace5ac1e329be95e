// The reading engine behind McapReader and McapCursor (mcap_reader.cpp only; the public headers
// do not include it): a file opened for reading, the linear scan of a file front to back, and
// the summary section read from the footer backwards.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "components/record/core/mcap_codec.hpp"
#include "components/record/core/mcap_format.hpp"
#include "components/record/core/mcap_reader.hpp"
#include "components/util/core/crc32.hpp"

namespace ptg::record::detail {

// A file opened for reading, with its size taken once at open.
class InputFile {
 public:
  explicit InputFile(const std::filesystem::path& path);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::uint64_t position() const { return position_; }
  [[nodiscard]] std::uint64_t remaining() const {
    return position_ < size_ ? size_ - position_ : 0;
  }

  // Reads exactly out.size() bytes; the callers check remaining() first, so a short read means
  // the file shrank or failed under us.
  void read(std::span<std::byte> out);
  // Reads the next `length` bytes into `crc` only, in blocks, so that checking a large section
  // or skipping a large record takes no memory.
  void read_into(util::Crc32& crc, std::uint64_t length);
  void seek(std::uint64_t offset);

 private:
  const std::filesystem::path& path_;
  FilePtr file_;
  std::uint64_t size_ = 0;
  std::uint64_t position_ = 0;
};

// Checks the opening magic, or as much of it as the file holds; false when the file is shorter
// than the magic (every byte present matched).
bool check_opening_magic(InputFile& file, const std::filesystem::path& path);

// Reads a file front to back, one message per next_message() call; scan() drives it to the end
// and McapCursor one call at a time. Everything consumed feeds a running CRC, so the data
// section and summary CRCs are checked without reading anything twice.
class Scanner {
 public:
  // Starts a pass at the first byte of `file`: checks the opening magic (McapFormatError for a
  // file that is not MCAP). `file`, `options` and `visitor` must outlive the scanner.
  Scanner(InputFile& file, const McapReadOptions& options, const McapVisitor& visitor);

  // Reads on to the next message, reporting the schemas, channels and chunks passed on the way
  // to the visitor (on_message is the caller's to call). nullopt once the file is finished,
  // complete or truncated. The payload points into the scanner's buffer and is valid until the
  // next call.
  std::optional<McapMessageView> next_message() {
    while (true) {
      if (chunk_.has_value()) {
        if (auto message = next_in_chunk()) return message;
      } else if (finished_) {
        return std::nullopt;
      } else if (auto message = read_record()) {
        return message;
      }
    }
  }

  McapScanResult run();

  [[nodiscard]] const McapScanResult& result() const { return result_; }
  [[nodiscard]] std::size_t buffer_capacity() const { return record_buffer_.capacity(); }

 private:
  // The chunk whose records are being handed out; they live in record_buffer_, which no other
  // record is read into until the chunk is done.
  struct CurrentChunk {
    McapChunkInfo info;
    std::span<const std::byte> records;
    std::uint64_t records_offset = 0;  // file offset of records[0]
    std::size_t position = 0;          // of the next record in `records`
  };

  // Reads one record outside chunks; returns it if it is a message.
  std::optional<McapMessageView> read_record();
  void read_footer(std::uint64_t offset, std::uint64_t length, const util::Crc32& crc_after_prefix);
  // Checks a chunk's header and CRC; its records are then handed out by next_in_chunk().
  void open_chunk(ByteCursor& cursor, std::uint64_t chunk_offset, std::uint64_t chunk_length);
  // Reads the current chunk's records on to its next message. When none is left, closes the
  // chunk (on_chunk runs after the chunk's messages) and returns nullopt.
  std::optional<McapMessageView> next_in_chunk();

  void add_schema(McapSchema schema, const ByteCursor& cursor);
  void add_channel(McapChannel channel, const ByteCursor& cursor);
  // Counts a message whose channel was defined before it (a format error otherwise).
  McapMessageView accept(const McapMessageView& message, const ByteCursor& cursor);
  void truncate(std::uint64_t offset, std::string reason);

  void read(std::span<std::byte> out);
  void consumed(std::span<const std::byte> bytes);
  // One record's content, in a buffer reused across records (its size is bounded by the file).
  std::span<const std::byte> read_content(std::uint64_t length);
  void skip(std::uint64_t length);

  const std::filesystem::path& path_;
  const McapReadOptions& options_;
  const McapVisitor& visitor_;
  InputFile& file_;
  McapScanResult result_;
  McapSummary summary_;
  std::map<std::uint16_t, std::size_t> schema_positions_;   // id -> index in result_.schemas
  std::map<std::uint16_t, std::size_t> channel_positions_;  // id -> index in result_.channels
  std::vector<std::byte> record_buffer_;
  std::optional<CurrentChunk> chunk_;
  util::Crc32 running_crc_;
  std::uint64_t summary_section_start_ = 0;
  bool header_seen_ = false;
  bool data_end_seen_ = false;
  bool finished_ = false;
};

// Reads the footer and the summary section it points at; nullopt when the file has no footer
// (truncated) or no summary. The section is checked against its CRC in blocks and then parsed
// one record at a time in `buffer`, so that memory stays at one record even when a damaged
// footer points far back into the data section.
std::optional<McapSummary> read_summary_section(InputFile& file, const McapReadOptions& options,
                                                std::vector<std::byte>& buffer);

}  // namespace ptg::record::detail
