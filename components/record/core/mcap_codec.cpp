#include "components/record/core/mcap_codec.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace ptg::record {

void detail::FileCloser::operator()(std::FILE* file) const {
  // Errors that matter were caught by the fflush before; there is no one to tell here.
  // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): called only by the owning unique_ptr
  static_cast<void>(std::fclose(file));
}

namespace detail {
namespace {

constexpr std::uint64_t kMaxUint32 = std::numeric_limits<std::uint32_t>::max();

std::span<const std::byte> as_bytes(std::string_view text) {
  return std::as_bytes(std::span<const char>(text.data(), text.size()));
}

}  // namespace

// ----- Error text and files ----------------------------------------------------------------

std::string system_error_text(int error_number) {
  return std::generic_category().message(error_number);
}

std::string hex(std::uint64_t value, int digits) {
  static constexpr std::string_view kDigits = "0123456789abcdef";
  std::string text = "0x";
  for (int shift = (digits - 1) * 4; shift >= 0; shift -= 4) {
    text += kDigits[(value >> static_cast<unsigned>(shift)) & 0xFU];
  }
  return text;
}

std::string opcode_text(std::uint8_t opcode) {
  return "opcode " + hex(opcode, 2);
}

std::string_view record_name(std::uint8_t opcode) {
  // Indexed by opcode; 0x00 is not a valid opcode.
  static constexpr std::array<std::string_view, 16> kNames = {
      "invalid",  "Header",        "Footer",        "Schema",     "Channel",         "Message",
      "Chunk",    "MessageIndex",  "ChunkIndex",    "Attachment", "AttachmentIndex", "Statistics",
      "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  return opcode < kNames.size() ? kNames[opcode] : "unknown";
}

bool is_known_opcode(std::uint8_t opcode) {
  return opcode >= static_cast<std::uint8_t>(McapOpcode::kHeader) &&
         opcode <= static_cast<std::uint8_t>(McapOpcode::kDataEnd);
}

FilePtr open_file(const std::filesystem::path& path, const char* mode, std::string_view purpose) {
  // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): the unique_ptr is the owner
  FilePtr file(std::fopen(path.c_str(), mode));
  if (file == nullptr) {
    throw std::runtime_error(path.string() + ": cannot open for " + std::string(purpose) + ": " +
                             system_error_text(errno));
  }
  return file;
}

namespace {

// The process holding an open file description lock on (device, inode): the kernel lists each
// fd's locks in /proc/PID/fdinfo/FD. Empty when it cannot be found (another user's process).
std::string lock_holder(dev_t device, ino_t inode) {
  char id[64];
  std::snprintf(id, sizeof id, " %02x:%02x:%llu ", major(device), minor(device),
                static_cast<unsigned long long>(inode));
  std::error_code ec;
  for (const auto& process : std::filesystem::directory_iterator("/proc", ec)) {
    const auto pid = process.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code fd_ec;
    for (const auto& info : std::filesystem::directory_iterator(process.path() / "fdinfo", fd_ec)) {
      std::ifstream in(info.path());
      for (std::string line; std::getline(in, line);) {
        if (!line.starts_with("lock:") || line.find(id) == std::string::npos) continue;
        std::ifstream cmdline(process.path() / "cmdline");
        std::string command;
        for (std::string arg; std::getline(cmdline, arg, '\0');) {
          command += (command.empty() ? "" : " ") + arg;
        }
        const bool self = std::stol(pid) == static_cast<long>(getpid());
        return "pid " + pid + (self ? ", this process" : "") +
               (command.empty() ? "" : ": " + command.substr(0, 160));
      }
    }
  }
  return "";
}

}  // namespace

FilePtr open_exclusive_for_writing(const std::filesystem::path& path, bool replace) {
  std::error_code ec;
  const bool existed = std::filesystem::exists(path, ec);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error(path.string() +
                             ": cannot open for writing: " + system_error_text(errno));
  }
  const auto fail = [&](const std::string& message) {
    ::close(fd);
    throw std::runtime_error(message);
  };
  flock lock{};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  if (::fcntl(fd, F_OFD_SETLK, &lock) != 0) {
    const int error = errno;
    if (error != EAGAIN && error != EACCES) {
      fail(path.string() + ": cannot lock for writing: " + system_error_text(error));
    }
    struct stat st {};
    const std::string holder =
        ::fstat(fd, &st) == 0 ? lock_holder(st.st_dev, st.st_ino) : std::string();
    fail(path.string() + " is being written by another recorder (" +
         (holder.empty() ? "a process this user cannot see" : holder) +
         "): two recorders never share a file; give this one another file");
  }
  if (existed && !replace) {
    fail(path.string() + " exists: refusing to overwrite it (set overwrite: true)");
  }
  if (::ftruncate(fd, 0) != 0) {
    fail(path.string() + ": cannot empty it for writing: " + system_error_text(errno));
  }
  // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): the unique_ptr is the owner
  FilePtr file(::fdopen(fd, "wb"));
  if (file == nullptr)
    fail(path.string() + ": cannot open for writing: " + system_error_text(errno));
  return file;
}

// ----- Little-endian encoding --------------------------------------------------------------

std::uint32_t checked_u32_length(std::size_t length, std::string_view what) {
  if (length > kMaxUint32) {
    throw std::invalid_argument(std::string(what) + " is " + std::to_string(length) +
                                " bytes, MCAP allows at most 4 GiB");
  }
  return static_cast<std::uint32_t>(length);
}

void put_string(std::vector<std::byte>& out, std::string_view text, std::string_view what) {
  put_u32(out, checked_u32_length(text.size(), what));
  put_bytes(out, as_bytes(text));
}

void put_string_map(std::vector<std::byte>& out, const std::map<std::string, std::string>& map,
                    std::string_view what) {
  std::vector<std::byte> entries;
  for (const auto& [key, value] : map) {
    put_string(entries, key, what);
    put_string(entries, value, what);
  }
  put_u32(out, checked_u32_length(entries.size(), what));
  put_bytes(out, entries);
}

void put_u16_u64_map(std::vector<std::byte>& out,
                     const std::map<std::uint16_t, std::uint64_t>& map) {
  put_u32(out, static_cast<std::uint32_t>(map.size() * (2 + 8)));  // at most 65536 entries
  for (const auto& [key, value] : map) {
    put_u16(out, key);
    put_u64(out, value);
  }
}

void put_record_prefix(std::vector<std::byte>& out, McapOpcode opcode,
                       std::uint64_t content_length) {
  put_u8(out, static_cast<std::uint8_t>(opcode));
  put_u64(out, content_length);
}

std::vector<std::byte> framed_record(McapOpcode opcode, std::span<const std::byte> content) {
  std::vector<std::byte> record;
  record.reserve(kMcapRecordPrefixSize + content.size());
  put_record_prefix(record, opcode, content.size());
  put_bytes(record, content);
  return record;
}

// ----- Little-endian decoding --------------------------------------------------------------

std::string ByteCursor::string() {
  const auto text = bytes(u32());
  std::string result(text.size(), '\0');
  std::transform(text.begin(), text.end(), result.begin(),
                 [](std::byte b) { return static_cast<char>(b); });
  return result;
}

std::vector<std::byte> ByteCursor::byte_vector(std::uint64_t count) {
  const auto field = bytes(count);
  return {field.begin(), field.end()};
}

std::map<std::string, std::string> ByteCursor::string_map() {
  ByteCursor entries(bytes(u32()), path_, record_offset_, record_name_);
  std::map<std::string, std::string> map;
  while (entries.remaining() > 0) {
    std::string key = entries.string();
    map.insert_or_assign(std::move(key), entries.string());
  }
  return map;
}

std::map<std::uint16_t, std::uint64_t> ByteCursor::u16_u64_map() {
  ByteCursor entries(bytes(u32()), path_, record_offset_, record_name_);
  std::map<std::uint16_t, std::uint64_t> map;
  while (entries.remaining() > 0) {
    const std::uint16_t key = entries.u16();
    map.insert_or_assign(key, entries.u64());
  }
  return map;
}

void ByteCursor::fail(std::string_view problem) const {
  throw McapFormatError(path_.string() + ": malformed " + std::string(record_name_) +
                        " record at offset " + std::to_string(record_offset_) + ": " +
                        std::string(problem));
}

// ----- Records -----------------------------------------------------------------------------

std::vector<std::byte> header_record(std::string_view profile, std::string_view library) {
  std::vector<std::byte> content;
  put_string(content, profile, "profile");
  put_string(content, library, "library");
  return framed_record(McapOpcode::kHeader, content);
}

std::vector<std::byte> schema_record(const McapSchema& schema) {
  std::vector<std::byte> content;
  put_u16(content, schema.id);
  put_string(content, schema.name, "schema name");
  put_string(content, schema.encoding, "schema encoding");
  put_u32(content, checked_u32_length(schema.data.size(), "schema data"));
  put_bytes(content, schema.data);
  return framed_record(McapOpcode::kSchema, content);
}

McapSchema parse_schema(ByteCursor& cursor) {
  McapSchema schema;
  schema.id = cursor.u16();
  schema.name = cursor.string();
  schema.encoding = cursor.string();
  schema.data = cursor.byte_vector(cursor.u32());
  return schema;
}

std::vector<std::byte> channel_record(const McapChannel& channel) {
  std::vector<std::byte> content;
  put_u16(content, channel.id);
  put_u16(content, channel.schema_id);
  put_string(content, channel.topic, "channel topic");
  put_string(content, channel.message_encoding, "channel message encoding");
  put_string_map(content, channel.metadata, "channel metadata");
  return framed_record(McapOpcode::kChannel, content);
}

McapChannel parse_channel(ByteCursor& cursor) {
  McapChannel channel;
  channel.id = cursor.u16();
  channel.schema_id = cursor.u16();
  channel.topic = cursor.string();
  channel.message_encoding = cursor.string();
  channel.metadata = cursor.string_map();
  return channel;
}

void put_message_record(std::vector<std::byte>& out, const McapMessageView& message) {
  put_record_prefix(out, McapOpcode::kMessage, kMessageFixedFieldsSize + message.payload.size());
  put_u16(out, message.channel_id);
  put_u32(out, message.sequence);
  put_u64(out, message.log_time_ns);
  put_u64(out, message.publish_time_ns);
  put_bytes(out, message.payload);
}

std::vector<std::byte> chunk_record_head(const ChunkFields& fields) {
  std::vector<std::byte> head;
  put_record_prefix(
      head, McapOpcode::kChunk,
      kChunkFixedFieldsSize + 4 + fields.compression.size() + 8 + fields.records_size);
  put_u64(head, fields.message_start_time_ns);
  put_u64(head, fields.message_end_time_ns);
  put_u64(head, fields.uncompressed_size);
  put_u32(head, fields.uncompressed_crc);
  put_string(head, fields.compression, "compression");
  put_u64(head, fields.records_size);
  return head;
}

ChunkFields parse_chunk_fields(ByteCursor& cursor) {
  ChunkFields fields;
  fields.message_start_time_ns = cursor.u64();
  fields.message_end_time_ns = cursor.u64();
  fields.uncompressed_size = cursor.u64();
  fields.uncompressed_crc = cursor.u32();
  fields.compression = cursor.string();
  fields.records_size = cursor.u64();
  return fields;
}

std::vector<std::byte> data_end_record(std::uint32_t data_section_crc) {
  std::vector<std::byte> content;
  put_u32(content, data_section_crc);
  return framed_record(McapOpcode::kDataEnd, content);
}

std::vector<std::byte> statistics_record(const McapStatistics& statistics) {
  std::vector<std::byte> content;
  put_u64(content, statistics.message_count);
  put_u16(content, statistics.schema_count);
  put_u32(content, statistics.channel_count);
  put_u32(content, statistics.attachment_count);
  put_u32(content, statistics.metadata_count);
  put_u32(content, statistics.chunk_count);
  put_u64(content, statistics.message_start_time_ns);
  put_u64(content, statistics.message_end_time_ns);
  put_u16_u64_map(content, statistics.channel_message_counts);
  return framed_record(McapOpcode::kStatistics, content);
}

McapStatistics parse_statistics(ByteCursor& cursor) {
  McapStatistics statistics;
  statistics.message_count = cursor.u64();
  statistics.schema_count = cursor.u16();
  statistics.channel_count = cursor.u32();
  statistics.attachment_count = cursor.u32();
  statistics.metadata_count = cursor.u32();
  statistics.chunk_count = cursor.u32();
  statistics.message_start_time_ns = cursor.u64();
  statistics.message_end_time_ns = cursor.u64();
  statistics.channel_message_counts = cursor.u16_u64_map();
  return statistics;
}

std::vector<std::byte> chunk_index_record(const McapChunkIndex& index) {
  std::vector<std::byte> content;
  put_u64(content, index.message_start_time_ns);
  put_u64(content, index.message_end_time_ns);
  put_u64(content, index.chunk_start_offset);
  put_u64(content, index.chunk_length);
  put_u16_u64_map(content, index.message_index_offsets);
  put_u64(content, index.message_index_length);
  put_string(content, index.compression, "compression");
  put_u64(content, index.compressed_size);
  put_u64(content, index.uncompressed_size);
  return framed_record(McapOpcode::kChunkIndex, content);
}

McapChunkIndex parse_chunk_index(ByteCursor& cursor) {
  McapChunkIndex index;
  index.message_start_time_ns = cursor.u64();
  index.message_end_time_ns = cursor.u64();
  index.chunk_start_offset = cursor.u64();
  index.chunk_length = cursor.u64();
  index.message_index_offsets = cursor.u16_u64_map();
  index.message_index_length = cursor.u64();
  index.compression = cursor.string();
  index.compressed_size = cursor.u64();
  index.uncompressed_size = cursor.u64();
  return index;
}

std::vector<std::byte> summary_offset_record(const McapSummaryOffset& offset) {
  std::vector<std::byte> content;
  put_u8(content, static_cast<std::uint8_t>(offset.group_opcode));
  put_u64(content, offset.group_start);
  put_u64(content, offset.group_length);
  return framed_record(McapOpcode::kSummaryOffset, content);
}

McapSummaryOffset parse_summary_offset(ByteCursor& cursor) {
  McapSummaryOffset offset;
  offset.group_opcode = static_cast<McapOpcode>(cursor.u8());
  offset.group_start = cursor.u64();
  offset.group_length = cursor.u64();
  return offset;
}

bool add_summary_record(McapSummary& summary, std::uint8_t opcode, ByteCursor& cursor) {
  switch (static_cast<McapOpcode>(opcode)) {
    case McapOpcode::kStatistics:
      if (summary.statistics.has_value()) cursor.fail("a second Statistics record");
      summary.statistics = parse_statistics(cursor);
      return true;
    case McapOpcode::kChunkIndex:
      summary.chunk_indexes.push_back(parse_chunk_index(cursor));
      return true;
    case McapOpcode::kSummaryOffset:
      summary.summary_offsets.push_back(parse_summary_offset(cursor));
      return true;
    default:
      return false;
  }
}

std::vector<std::byte> footer_record_head(std::uint64_t summary_start,
                                          std::uint64_t summary_offset_start) {
  std::vector<std::byte> head;
  put_record_prefix(head, McapOpcode::kFooter, kFooterContentSize);
  put_u64(head, summary_start);
  put_u64(head, summary_offset_start);
  return head;
}

FooterFields parse_footer(ByteCursor& cursor) {
  FooterFields footer;
  footer.summary_start = cursor.u64();
  footer.summary_offset_start = cursor.u64();
  footer.summary_crc = cursor.u32();
  return footer;
}

}  // namespace detail
}  // namespace ptg::record
