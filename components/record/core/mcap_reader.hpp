// The MCAP readers of the player and tools (https://mcap.dev/spec, major version 0), in plain C++
// with no third-party code.
//
// Readers: McapReader::read_all (whole file in memory), McapReader::scan (push, callbacks) and
// McapCursor (pull, one message per call, for a player); the last two hold one chunk at a time.
// A recording cut by a crash is not an error: the readers return every complete chunk, with
// `truncated_at` set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/record/core/mcap_format.hpp"

namespace ptg::record {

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
  struct Impl;  // the scanner of mcap_scanner.hpp, which the header does not need to show
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptg::record
