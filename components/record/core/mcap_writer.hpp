// The MCAP writer of the recorder (https://mcap.dev/spec, major version 0), in plain C++ with no
// third-party code.
//
// Layout the writer produces:
//   Magic Header [Schema|Channel]* ([Chunk MessageIndex*] [Schema|Channel]*)* DataEnd
//   Schema* Channel* Statistics ChunkIndex* SummaryOffset* Footer Magic
// Chunks are uncompressed (compression ""), each carries the CRC-32 of its records, and the file
// is flushed after each chunk: a recording cut by a crash keeps every closed chunk, and the reader
// returns all of them with `truncated_at` set instead of failing.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "components/record/core/mcap_format.hpp"
#include "components/util/core/crc32.hpp"

namespace ptg::record {

struct McapWriterOptions {
  // An open chunk is written out once its records reach this many bytes; a crash loses at most
  // the open chunk, so this trades file overhead against data at risk.
  std::size_t chunk_size_bytes = std::size_t{1} << 20U;
  std::string profile;  // "" or an "x-" custom profile
  std::string library = "ptgraph";
  // An existing file is emptied and written; false: refused, untouched.
  bool overwrite = true;
};

// Writes one MCAP file. Not thread-safe: one recorder thread owns it. Not movable, because the
// destructor finishes the file; hold it in a unique_ptr or optional to pass it around.
class McapWriter {
 public:
  // Creates (empties) `path` and writes the magic and Header record. The file stays locked
  // while the writer lives: a second writer of the same path, in this process or another, is
  // refused with the holder's pid and command, before anything of the file is touched.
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
  // The earliest and latest log time of the messages counted so far; both 0 while there are none.
  struct TimeRange {
    std::uint64_t start_ns = 0;
    std::uint64_t end_ns = 0;
    bool empty = true;

    void include(std::uint64_t log_time_ns) {
      start_ns = empty ? log_time_ns : std::min(start_ns, log_time_ns);
      end_ns = empty ? log_time_ns : std::max(end_ns, log_time_ns);
      empty = false;
    }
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
  util::Crc32 running_crc_;

  std::vector<McapSchema> schemas_;     // id i + 1 at index i
  std::vector<ChannelState> channels_;  // id i + 1 at index i

  std::vector<std::byte> chunk_records_;
  std::map<std::uint16_t, std::vector<IndexEntry>> chunk_message_index_;
  TimeRange chunk_times_;  // of the open chunk

  std::vector<McapChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0;
  TimeRange file_times_;  // of every message written
};

}  // namespace ptg::record
