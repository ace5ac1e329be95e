// The counter's append-only event log: one human-readable line per flow event, each with its
// CRC-32 and fsync'd before append() returns, so totals rebuilt from it survive a restart or a
// power cut (seed 003 section 2.4.4 counts; this file keeps them).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "components/counter/core/flow_counter.hpp"

namespace ptg::counting {

// The first line of every event log.
inline constexpr std::string_view kEventLogHeader =
    "# ptgraph counter.flow event log v1: stamp_ns track_id direction entered_ns exited_ns crc32";

// CRC-32 of zlib / IEEE 802.3 (reflected 0xEDB88320, initial and final complement); the check
// value of "123456789" is 0xCBF43926.
[[nodiscard]] std::uint32_t crc32(std::string_view bytes);

// "v1 <stamp_ns> <track_id> <A_TO_B|B_TO_A> <entered_ns> <exited_ns> <crc32>", without the line
// feed; the CRC-32 (8 lowercase hex digits) is of everything before the space that precedes it.
[[nodiscard]] std::string format_event_line(const FlowEvent& event);

// Owns one POSIX file descriptor and closes it; move-only.
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) noexcept : fd_(fd) {}
  ~FileDescriptor();
  FileDescriptor(FileDescriptor&& other) noexcept;
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;

  [[nodiscard]] int get() const { return fd_; }
  [[nodiscard]] bool valid() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

struct OpenedEventLog;

// One writer per file: open() takes an exclusive flock, and a second open (from this process or
// another) is refused rather than interleaving lines.
class EventLog {
 public:
  // Opens the log, creating it (with its header) if missing, and replays it. The last line may
  // be damaged (a write cut by a power failure): it is dropped, counted in torn_lines, and the
  // file is cut back to the last good line so the next append starts on a clean line. A damaged
  // line anywhere else, or a first line that is not the header, throws std::runtime_error
  // "path:line: expected ...". Errors of the system throw std::system_error naming the path.
  static OpenedEventLog open(const std::filesystem::path& path);

  // Writes the event's line and fsyncs it: once it returns the event is on disk. On failure it
  // throws, having cut the file back to its last good line; if even that fails, or fsync failed
  // (the file's state is then unknown), every later append throws too.
  void append(const FlowEvent& event);
  // All in one write and one fsync (several trajectories may complete in one message).
  void append_all(std::span<const FlowEvent> events);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  EventLog(std::filesystem::path path, FileDescriptor fd, std::uint64_t size_bytes);
  void write_synced(std::string_view text);

  std::filesystem::path path_;
  FileDescriptor fd_;
  std::uint64_t size_bytes_ = 0;  // the file's length, up to its last good line
  bool broken_ = false;
};

struct OpenedEventLog {
  EventLog log;
  std::vector<FlowEvent> events;  // every event in the file, in file order
  std::uint64_t torn_lines = 0;   // 0 or 1: a damaged last line, dropped
  std::uint64_t truncated_bytes = 0;
};

}  // namespace ptg::counting
