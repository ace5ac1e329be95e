#include "components/counter/core/event_log.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "components/util/core/crc32.hpp"

namespace ptg::counting {
namespace {

// An event line is under 100 bytes; anything much longer is not one, and is not kept whole.
constexpr std::size_t kMaxLineBytes = 256;
constexpr std::size_t kReadChunkBytes = std::size_t{64} * 1024;

constexpr std::string_view kExpectedEventLine =
    "expected an event line 'v1 <stamp_ns> <track_id> <A_TO_B|B_TO_A> <entered_ns> <exited_ns> "
    "<crc32>'";

[[noreturn]] void throw_system_error(const std::filesystem::path& path, std::string_view what) {
  const int error = errno;
  throw std::system_error(error, std::generic_category(), path.string() + ": " + std::string(what));
}

std::string hex8(std::uint32_t value) {
  std::array<char, 8> digits{};
  constexpr std::string_view kHex = "0123456789abcdef";
  for (std::size_t i = 0; i < digits.size(); ++i) {
    digits[digits.size() - 1 - i] = kHex[(value >> (4 * i)) & 0xFU];
  }
  return std::string(digits.data(), digits.size());
}

template <typename Integer>
std::optional<Integer> parse_integer(std::string_view text, int base = 10) {
  Integer value{};
  const char* const end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value, base);
  if (text.empty() || error != std::errc() || stop != end) return std::nullopt;
  return value;
}

// The event of a line, or why the line is not one.
struct ParsedLine {
  std::optional<FlowEvent> event;
  std::string problem;
};

ParsedLine parse_event_line(std::string_view line) {
  const std::size_t crc_space = line.rfind(' ');
  if (crc_space == std::string_view::npos) return {std::nullopt, "it has no CRC-32 field"};
  const std::string_view body = line.substr(0, crc_space);
  const std::string_view crc_text = line.substr(crc_space + 1);
  const std::optional<std::uint32_t> written_crc = parse_integer<std::uint32_t>(crc_text, 16);
  if (crc_text.size() != 8 || !written_crc) {
    return {std::nullopt, "its last field '" + std::string(crc_text) + "' is not 8 hex digits"};
  }
  const std::uint32_t actual_crc = crc32(body);
  if (actual_crc != *written_crc) {
    return {std::nullopt,
            "the CRC-32 of the line is " + hex8(actual_crc) + ", it says " + std::string(crc_text)};
  }
  std::array<std::string_view, 6> fields{};
  std::size_t count = 0;
  std::size_t start = 0;
  while (start <= body.size()) {
    const std::size_t space = std::min(body.find(' ', start), body.size());
    if (count == fields.size()) return {std::nullopt, "it has more than 7 fields"};
    fields[count++] = body.substr(start, space - start);
    start = space + 1;
  }
  if (count != fields.size()) return {std::nullopt, "it has fewer than 7 fields"};
  if (fields[0] != "v1") {
    return {std::nullopt, "its version '" + std::string(fields[0]) + "' is not v1"};
  }
  const auto stamp = parse_integer<std::int64_t>(fields[1]);
  const auto track_id = parse_integer<std::uint32_t>(fields[2]);
  const auto direction = direction_from_string(fields[3]);
  const auto entered = parse_integer<std::int64_t>(fields[4]);
  const auto exited = parse_integer<std::int64_t>(fields[5]);
  const auto bad_field = [&fields](std::size_t index, std::string_view what) {
    return ParsedLine{std::nullopt, "field " + std::to_string(index + 1) + " '" +
                                        std::string(fields[index]) + "' is not " +
                                        std::string(what)};
  };
  if (!stamp) return bad_field(1, "a stamp in ns");
  if (!track_id) return bad_field(2, "a track id");
  if (!direction) return bad_field(3, "A_TO_B or B_TO_A");
  if (!entered) return bad_field(4, "a stamp in ns");
  if (!exited) return bad_field(5, "a stamp in ns");
  return {FlowEvent{.track_id = *track_id,
                    .direction = *direction,
                    .entered_ns = *entered,
                    .exited_ns = *exited,
                    .stamp_ns = *stamp},
          {}};
}

// A first line cut short while the header was being written: a prefix of the header, or the
// zeros some file systems leave in a block allocated before the crash.
bool is_torn_header(std::string_view partial) {
  return kEventLogHeader.starts_with(partial) ||
         partial.find_first_not_of('\0') == std::string_view::npos;
}

void fsync_directory_of(const std::filesystem::path& path) {
  const std::filesystem::path parent = path.parent_path().empty() ? "." : path.parent_path();
  const FileDescriptor directory(::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!directory.valid()) throw_system_error(parent, "cannot open the directory to fsync it");
  // Some file systems cannot fsync a directory (EINVAL); the file itself is still synced.
  if (::fsync(directory.get()) != 0 && errno != EINVAL) {
    throw_system_error(parent, "fsync of the directory failed");
  }
}

// Reads the whole log from the start, line by line, keeping one line in memory at a time.
class Replayer {
 public:
  explicit Replayer(std::string path) : path_(std::move(path)) {}

  void feed(std::string_view bytes) {
    while (!bytes.empty()) {
      const std::size_t newline = bytes.find('\n');
      const std::string_view piece = bytes.substr(0, newline);
      append_to_line(piece);
      if (newline == std::string_view::npos) return;
      end_line();
      bytes.remove_prefix(newline + 1);
    }
  }

  // At the end of the file: whether its last line is torn (to be cut off).
  bool finish() {
    if (line_bytes_ > 0) {
      // A line without its line feed: append() never returned for it, so it was never reported.
      throw_if_bad_line_pending();
      if (line_number_ == 0 && !is_torn_header(line_)) {
        throw std::runtime_error(location(1) + "expected the header '" +
                                 std::string(kEventLogHeader) + "': this is not an event log");
      }
      return true;
    }
    return pending_problem_.has_value();
  }

  [[nodiscard]] std::uint64_t good_bytes() const { return good_bytes_; }
  std::vector<FlowEvent>& events() { return events_; }

 private:
  void append_to_line(std::string_view piece) {
    line_bytes_ += piece.size();
    const std::size_t room = kMaxLineBytes + 1 - std::min(line_.size(), kMaxLineBytes + 1);
    line_.append(piece.substr(0, std::min(room, piece.size())));
  }

  void end_line() {
    throw_if_bad_line_pending();
    ++line_number_;
    if (line_number_ == 1) {
      if (line_ != kEventLogHeader) {
        // Not cut off as a torn last line: a file that is not ours is refused, never truncated.
        throw std::runtime_error(location(1) + "expected the header '" +
                                 std::string(kEventLogHeader) + "': this is not an event log");
      }
      accept_line();
    } else {
      ParsedLine parsed = line_.size() > kMaxLineBytes
                              ? ParsedLine{std::nullopt, "it is longer than any event line"}
                              : parse_event_line(line_);
      if (parsed.event) {
        events_.push_back(*parsed.event);
        accept_line();
      } else {
        // Fatal only if something follows: a damaged last line is a torn write.
        pending_problem_ = location(line_number_) + std::string(kExpectedEventLine) + ", but " +
                           parsed.problem +
                           " (a damaged line is only tolerated as the last one, cut by a crash)";
      }
    }
    line_.clear();
    line_bytes_ = 0;
  }

  void accept_line() { good_bytes_ += line_bytes_ + 1; }

  void throw_if_bad_line_pending() const {
    if (pending_problem_) throw std::runtime_error(*pending_problem_);
  }

  [[nodiscard]] std::string location(std::uint64_t line) const {
    return path_ + ":" + std::to_string(line) + ": ";
  }

  std::string path_;
  std::string line_;
  std::uint64_t line_bytes_ = 0;  // the current line's length, even past what line_ keeps
  std::uint64_t line_number_ = 0;
  std::uint64_t good_bytes_ = 0;
  std::optional<std::string> pending_problem_;
  std::vector<FlowEvent> events_;
};

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  return util::crc32(std::as_bytes(std::span(bytes.data(), bytes.size())));
}

std::string format_event_line(const FlowEvent& event) {
  std::string body = "v1 " + std::to_string(event.stamp_ns) + " " + std::to_string(event.track_id) +
                     " " + std::string(to_string(event.direction)) + " " +
                     std::to_string(event.entered_ns) + " " + std::to_string(event.exited_ns);
  const std::uint32_t crc = crc32(body);
  return body + " " + hex8(crc);
}

FileDescriptor::~FileDescriptor() {
  // A close error cannot be acted on here; every write that matters was already fsync'd.
  if (valid()) static_cast<void>(::close(fd_));
}

FileDescriptor::FileDescriptor(FileDescriptor&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)) {}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
  if (this != &other) {
    if (valid()) static_cast<void>(::close(fd_));
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

EventLog::EventLog(std::filesystem::path path, FileDescriptor fd, std::uint64_t size_bytes)
    : path_(std::move(path)), fd_(std::move(fd)), size_bytes_(size_bytes) {}

OpenedEventLog EventLog::open(const std::filesystem::path& path) {
  constexpr mode_t kMode = 0644;
  bool created = true;
  FileDescriptor fd(::open(path.c_str(), O_RDWR | O_APPEND | O_CREAT | O_EXCL | O_CLOEXEC, kMode));
  if (!fd.valid() && errno == EEXIST) {
    created = false;
    fd = FileDescriptor(::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC));
  }
  if (!fd.valid()) throw_system_error(path, "cannot open the event log");
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      throw std::runtime_error(path.string() +
                               ": the event log is already open for writing (another counter?)");
    }
    throw_system_error(path, "cannot lock the event log");
  }
  // A new file's name must survive a power cut as well as its contents.
  if (created) fsync_directory_of(path);

  Replayer replayer(path.string());
  std::uint64_t file_bytes = 0;
  std::string buffer(kReadChunkBytes, '\0');
  for (;;) {
    const ssize_t got = ::read(fd.get(), buffer.data(), buffer.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      throw_system_error(path, "cannot read the event log");
    }
    if (got == 0) break;
    const auto got_bytes = static_cast<std::size_t>(got);
    file_bytes += got_bytes;
    replayer.feed(std::string_view(buffer.data(), got_bytes));
  }
  const bool torn = replayer.finish();
  const std::uint64_t good_bytes = replayer.good_bytes();
  if (torn) {
    if (::ftruncate(fd.get(), static_cast<off_t>(good_bytes)) != 0) {
      throw_system_error(path, "cannot cut the torn last line off the event log");
    }
    if (::fsync(fd.get()) != 0) throw_system_error(path, "fsync of the event log failed");
  }
  OpenedEventLog opened{.log = EventLog(path, std::move(fd), good_bytes),
                        .events = std::move(replayer.events()),
                        .torn_lines = torn ? 1U : 0U,
                        .truncated_bytes = file_bytes - good_bytes};
  if (good_bytes == 0) opened.log.write_synced(std::string(kEventLogHeader) + "\n");
  return opened;
}

void EventLog::append(const FlowEvent& event) {
  append_all(std::span(&event, 1));
}

void EventLog::append_all(std::span<const FlowEvent> events) {
  if (events.empty()) return;
  std::string text;
  for (const FlowEvent& event : events) {
    text += format_event_line(event);
    text += '\n';
  }
  write_synced(text);
}

void EventLog::write_synced(std::string_view text) {
  if (broken_) {
    throw std::runtime_error(path_.string() +
                             ": an earlier write to the event log failed; reopen it to recover");
  }
  std::string_view rest = text;
  while (!rest.empty()) {
    const ssize_t wrote = ::write(fd_.get(), rest.data(), rest.size());
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) {
      const int error = wrote < 0 ? errno : EIO;
      // Cut the partial line off so that the next append does not follow a damaged line.
      if (::ftruncate(fd_.get(), static_cast<off_t>(size_bytes_)) != 0) broken_ = true;
      throw std::system_error(error, std::generic_category(),
                              path_.string() + ": cannot write to the event log");
    }
    rest.remove_prefix(static_cast<std::size_t>(wrote));
  }
  if (::fsync(fd_.get()) != 0) {
    // After a failed fsync the kernel may have dropped the dirty pages: nothing written since
    // the last good fsync can be trusted, so refuse to go on rather than report events as kept.
    broken_ = true;
    throw_system_error(path_, "fsync of the event log failed");
  }
  size_bytes_ += text.size();
}

}  // namespace ptg::counting
