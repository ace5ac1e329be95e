#include "components/record/core/mcap.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <exception>
#include <limits>
#include <system_error>
#include <utility>

namespace ptg::record {
namespace {

constexpr std::array<std::byte, kMcapMagicSize> kMagic = {
    std::byte{0x89}, std::byte{'M'},  std::byte{'C'},  std::byte{'A'},
    std::byte{'P'},  std::byte{0x30}, std::byte{'\r'}, std::byte{'\n'}};

// Fixed part of a Chunk record before the compression string: message_start_time,
// message_end_time, uncompressed_size (uint64 each) and uncompressed_crc (uint32).
constexpr std::size_t kChunkFixedFieldsSize = 8 + 8 + 8 + 4;
// Fixed part of a Message record before its data: channel_id, sequence, log_time, publish_time.
constexpr std::size_t kMessageFixedFieldsSize = 2 + 4 + 8 + 8;
// Footer content: summary_start, summary_offset_start (uint64 each), summary_crc (uint32).
constexpr std::size_t kFooterContentSize = 8 + 8 + 4;
// The summary CRC covers the footer up to and including summary_offset_start.
constexpr std::size_t kFooterCrcCoveredSize = kMcapRecordPrefixSize + 8 + 8;
constexpr std::size_t kFooterRecordSize = kMcapRecordPrefixSize + kFooterContentSize;

constexpr std::uint64_t kMaxUint32 = std::numeric_limits<std::uint32_t>::max();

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

std::span<const std::byte> as_bytes(std::string_view text) {
  return std::as_bytes(std::span<const char>(text.data(), text.size()));
}

// ----- Little-endian encoding --------------------------------------------------------------

void put_uint(std::vector<std::byte>& out, std::uint64_t value, std::size_t width) {
  for (std::size_t i = 0; i < width; ++i) {
    out.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFFU));
  }
}
void put_u8(std::vector<std::byte>& out, std::uint8_t value) {
  put_uint(out, value, 1);
}
void put_u16(std::vector<std::byte>& out, std::uint16_t value) {
  put_uint(out, value, 2);
}
void put_u32(std::vector<std::byte>& out, std::uint32_t value) {
  put_uint(out, value, 4);
}
void put_u64(std::vector<std::byte>& out, std::uint64_t value) {
  put_uint(out, value, 8);
}

void put_bytes(std::vector<std::byte>& out, std::span<const std::byte> bytes) {
  out.insert(out.end(), bytes.begin(), bytes.end());
}

// MCAP prefixes strings, schema data, arrays and maps with a uint32 byte length.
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

std::vector<std::byte> framed_record(McapOpcode opcode, std::span<const std::byte> content) {
  std::vector<std::byte> record;
  record.reserve(kMcapRecordPrefixSize + content.size());
  put_u8(record, static_cast<std::uint8_t>(opcode));
  put_u64(record, content.size());
  put_bytes(record, content);
  return record;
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

std::vector<std::byte> channel_record(const McapChannel& channel) {
  std::vector<std::byte> content;
  put_u16(content, channel.id);
  put_u16(content, channel.schema_id);
  put_string(content, channel.topic, "channel topic");
  put_string(content, channel.message_encoding, "channel message encoding");
  put_string_map(content, channel.metadata, "channel metadata");
  return framed_record(McapOpcode::kChannel, content);
}

// ----- Little-endian decoding --------------------------------------------------------------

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

  std::string string() {
    const auto text = bytes(u32());
    std::string result(text.size(), '\0');
    std::transform(text.begin(), text.end(), result.begin(),
                   [](std::byte b) { return static_cast<char>(b); });
    return result;
  }

  std::vector<std::byte> byte_vector(std::uint64_t count) {
    const auto field = bytes(count);
    return {field.begin(), field.end()};
  }

  std::map<std::string, std::string> string_map() {
    ByteCursor entries(bytes(u32()), path_, record_offset_, record_name_);
    std::map<std::string, std::string> map;
    while (entries.remaining() > 0) {
      std::string key = entries.string();
      map.insert_or_assign(std::move(key), entries.string());
    }
    return map;
  }

  std::map<std::uint16_t, std::uint64_t> u16_u64_map() {
    ByteCursor entries(bytes(u32()), path_, record_offset_, record_name_);
    std::map<std::uint16_t, std::uint64_t> map;
    while (entries.remaining() > 0) {
      const std::uint16_t key = entries.u16();
      map.insert_or_assign(key, entries.u64());
    }
    return map;
  }

  [[nodiscard]] std::size_t position() const { return position_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - position_; }

  [[noreturn]] void fail(std::string_view problem) const {
    throw McapFormatError(path_.string() + ": malformed " + std::string(record_name_) +
                          " record at offset " + std::to_string(record_offset_) + ": " +
                          std::string(problem));
  }

 private:
  std::uint64_t uint(std::size_t width) {
    const auto field = bytes(width);
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < width; ++i) {
      value |= static_cast<std::uint64_t>(field[i]) << (8 * i);
    }
    return value;
  }

  std::span<const std::byte> bytes_;
  const std::filesystem::path& path_;
  std::uint64_t record_offset_;
  std::string_view record_name_;
  std::size_t position_ = 0;
};

std::uint64_t read_uint_le(std::span<const std::byte> bytes) {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    value |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  }
  return value;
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

McapSchema parse_schema(ByteCursor& cursor) {
  McapSchema schema;
  schema.id = cursor.u16();
  schema.name = cursor.string();
  schema.encoding = cursor.string();
  schema.data = cursor.byte_vector(cursor.u32());
  return schema;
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

McapMessageView parse_message(ByteCursor& cursor) {
  McapMessageView message;
  message.channel_id = cursor.u16();
  message.sequence = cursor.u32();
  message.log_time_ns = cursor.u64();
  message.publish_time_ns = cursor.u64();
  message.payload = cursor.rest();
  return message;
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

McapSummaryOffset parse_summary_offset(ByteCursor& cursor) {
  McapSummaryOffset offset;
  offset.group_opcode = static_cast<McapOpcode>(cursor.u8());
  offset.group_start = cursor.u64();
  offset.group_length = cursor.u64();
  return offset;
}

// Takes the records that only the summary section holds; false for any other opcode.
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

// ----- Files -------------------------------------------------------------------------------

// The one place a std::FILE is opened: it goes straight into its owning unique_ptr.
// `purpose` completes "cannot open for ..." in the error.
detail::FilePtr open_file(const std::filesystem::path& path, const char* mode,
                          std::string_view purpose) {
  // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): the unique_ptr is the owner
  detail::FilePtr file(std::fopen(path.c_str(), mode));
  if (file == nullptr) {
    throw std::runtime_error(path.string() + ": cannot open for " + std::string(purpose) + ": " +
                             system_error_text(errno));
  }
  return file;
}

// A file opened for reading, with its size taken once at open.
class InputFile {
 public:
  explicit InputFile(const std::filesystem::path& path)
      : path_(path), file_(open_file(path, "rb", "reading")) {
    std::error_code error;
    size_ = std::filesystem::file_size(path, error);
    if (error) {
      throw std::runtime_error(path.string() + ": cannot get the file size: " + error.message());
    }
  }

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::uint64_t position() const { return position_; }
  [[nodiscard]] std::uint64_t remaining() const {
    return position_ < size_ ? size_ - position_ : 0;
  }

  // Reads exactly out.size() bytes; the callers check remaining() first, so a short read means
  // the file shrank or failed under us.
  void read(std::span<std::byte> out) {
    if (out.empty()) return;
    const std::size_t got = std::fread(out.data(), 1, out.size(), file_.get());
    if (got != out.size()) {
      throw std::runtime_error(path_.string() + ": read failed at offset " +
                               std::to_string(position_ + got) +
                               (std::ferror(file_.get()) != 0 ? ": " + system_error_text(errno)
                                                              : ": unexpected end of file"));
    }
    position_ += got;
  }

  void seek(std::uint64_t offset) {
    if (offset > static_cast<std::uint64_t>(std::numeric_limits<long>::max()) ||
        std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) != 0) {
      throw std::runtime_error(path_.string() + ": cannot seek to offset " +
                               std::to_string(offset) + ": " + system_error_text(errno));
    }
    position_ = offset;
  }

 private:
  const std::filesystem::path& path_;
  detail::FilePtr file_;
  std::uint64_t size_ = 0;
  std::uint64_t position_ = 0;
};

[[noreturn]] void throw_bad_magic(const std::filesystem::path& path) {
  throw McapFormatError(path.string() + ": not an MCAP file (bad magic)");
}

// Checks the opening magic, or as much of it as the file holds; false when the file is shorter
// than the magic (every byte present matched).
bool check_opening_magic(InputFile& file, const std::filesystem::path& path) {
  std::array<std::byte, kMcapMagicSize> magic{};
  const auto present = static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), magic.size()));
  file.read(std::span(magic).first(present));
  if (!std::equal(magic.begin(), magic.begin() + static_cast<std::ptrdiff_t>(present),
                  kMagic.begin())) {
    throw_bad_magic(path);
  }
  return present == magic.size();
}

// ----- Linear scan -------------------------------------------------------------------------

// Reads a file front to back, one message per next_message() call; scan() drives it to the end
// and McapCursor one call at a time. Everything consumed feeds a running CRC, so the data
// section and summary CRCs are checked without reading anything twice.
class Scanner {
 public:
  // Starts a pass at the first byte of `file`: checks the opening magic (McapFormatError for a
  // file that is not MCAP). `file`, `options` and `visitor` must outlive the scanner.
  Scanner(InputFile& file, const McapReadOptions& options, const McapVisitor& visitor)
      : path_(file.path()), options_(options), visitor_(visitor), file_(file) {
    file_.seek(0);
    if (check_opening_magic(file_, path_)) {
      consumed(kMagic);
    } else {
      truncate(0, "the file ends inside the opening magic");
    }
  }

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

  McapScanResult run() {
    while (const auto message = next_message()) {
      if (visitor_.on_message) visitor_.on_message(*message);
    }
    return std::move(result_);
  }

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
  std::optional<McapMessageView> read_record() {
    const std::uint64_t offset = file_.position();
    if (file_.remaining() == 0) {
      truncate(offset, "the file ends without a Footer");
      return std::nullopt;
    }
    if (file_.remaining() < kMcapRecordPrefixSize) {
      truncate(offset, "the file ends inside a record prefix");
      return std::nullopt;
    }
    const Crc32 crc_before_record = running_crc_;
    std::array<std::byte, kMcapRecordPrefixSize> prefix{};
    read(prefix);
    const auto opcode = static_cast<std::uint8_t>(prefix[0]);
    const std::uint64_t length = read_uint_le(std::span(prefix).subspan(1));
    if (opcode == 0) {
      // 0x00 is no valid opcode; after a crash a file system can leave the unwritten tail of a
      // file zero-filled, so this is where the recording stopped.
      truncate(offset, "zero bytes where a record should start");
      return std::nullopt;
    }
    if (length > file_.remaining()) {
      truncate(offset, "the " + std::string(record_name(opcode)) + " record (" +
                           opcode_text(opcode) + ") needs " + std::to_string(length) +
                           " bytes, the file has " + std::to_string(file_.remaining()));
      return std::nullopt;
    }
    if (!header_seen_ && opcode != static_cast<std::uint8_t>(McapOpcode::kHeader)) {
      throw McapFormatError(path_.string() + ": expected a Header record at offset " +
                            std::to_string(offset) + ", found " + opcode_text(opcode));
    }
    const Crc32 crc_after_prefix = running_crc_;

    switch (static_cast<McapOpcode>(opcode)) {
      case McapOpcode::kHeader: {
        ByteCursor cursor(read_content(length), path_, offset, "Header");
        if (header_seen_) cursor.fail("a second Header record");
        header_seen_ = true;
        result_.profile = cursor.string();
        result_.library = cursor.string();
        return std::nullopt;
      }
      case McapOpcode::kFooter:
        read_footer(offset, length, crc_after_prefix);
        return std::nullopt;
      case McapOpcode::kSchema: {
        ByteCursor cursor(read_content(length), path_, offset, "Schema");
        McapSchema schema = parse_schema(cursor);
        if (data_end_seen_) summary_.schemas.push_back(schema);
        add_schema(std::move(schema), cursor);
        return std::nullopt;
      }
      case McapOpcode::kChannel: {
        ByteCursor cursor(read_content(length), path_, offset, "Channel");
        McapChannel channel = parse_channel(cursor);
        if (data_end_seen_) summary_.channels.push_back(channel);
        add_channel(std::move(channel), cursor);
        return std::nullopt;
      }
      case McapOpcode::kMessage: {
        ByteCursor cursor(read_content(length), path_, offset, "Message");
        if (data_end_seen_) cursor.fail("a Message record after DataEnd");
        return accept(parse_message(cursor), cursor);
      }
      case McapOpcode::kChunk: {
        ByteCursor cursor(read_content(length), path_, offset, "Chunk");
        if (data_end_seen_) cursor.fail("a Chunk record after DataEnd");
        open_chunk(cursor, offset, kMcapRecordPrefixSize + length);
        return std::nullopt;
      }
      case McapOpcode::kDataEnd: {
        ByteCursor cursor(read_content(length), path_, offset, "DataEnd");
        if (data_end_seen_) cursor.fail("a second DataEnd record");
        const std::uint32_t stored = cursor.u32();
        const std::uint32_t computed = crc_before_record.value();
        if (options_.verify_crcs && stored != 0 && stored != computed) {
          throw McapFormatError(path_.string() + ": data section CRC mismatch at offset " +
                                std::to_string(offset) + " (stored " + hex(stored, 8) +
                                ", computed " + hex(computed, 8) + ")");
        }
        data_end_seen_ = true;
        // The summary section, and its CRC, start right after DataEnd.
        summary_section_start_ = file_.position();
        running_crc_.reset();
        return std::nullopt;
      }
      default:
        break;
    }
    if (opcode == static_cast<std::uint8_t>(McapOpcode::kStatistics) ||
        opcode == static_cast<std::uint8_t>(McapOpcode::kChunkIndex) ||
        opcode == static_cast<std::uint8_t>(McapOpcode::kSummaryOffset)) {
      ByteCursor cursor(read_content(length), path_, offset, record_name(opcode));
      add_summary_record(summary_, opcode, cursor);
      return std::nullopt;
    }
    // MessageIndex, attachments, metadata and their indexes carry nothing a replay needs, and
    // the spec requires readers to skip opcodes they do not know.
    skip(length);
    return std::nullopt;
  }

  void read_footer(std::uint64_t offset, std::uint64_t length, const Crc32& crc_after_prefix) {
    const auto content = read_content(length);
    ByteCursor cursor(content, path_, offset, "Footer");
    const std::uint64_t summary_start = cursor.u64();
    static_cast<void>(cursor.u64());  // summary_offset_start: a scan does not need it
    const std::uint32_t stored_crc = cursor.u32();
    if (summary_start != 0 && data_end_seen_ && summary_start != summary_section_start_) {
      cursor.fail("summary_start " + std::to_string(summary_start) +
                  " is not where the data section ends (" + std::to_string(summary_section_start_) +
                  ")");
    }
    if (options_.verify_crcs && stored_crc != 0 && summary_start != 0 && data_end_seen_) {
      Crc32 summary_crc = crc_after_prefix;
      summary_crc.update(content.first(kFooterCrcCoveredSize - kMcapRecordPrefixSize));
      if (summary_crc.value() != stored_crc) {
        throw McapFormatError(path_.string() + ": summary CRC mismatch in the Footer at offset " +
                              std::to_string(offset) + " (stored " + hex(stored_crc, 8) +
                              ", computed " + hex(summary_crc.value(), 8) + ")");
      }
    }
    const std::uint64_t magic_offset = file_.position();
    if (file_.remaining() < kMcapMagicSize) {
      return truncate(magic_offset, "the file ends inside the closing magic");
    }
    std::array<std::byte, kMcapMagicSize> magic{};
    file_.read(magic);
    if (magic != kMagic) {
      throw McapFormatError(path_.string() + ": bad closing magic at offset " +
                            std::to_string(magic_offset));
    }
    if (summary_start != 0) result_.summary = std::move(summary_);
    finished_ = true;
  }

  // Checks a chunk's header and CRC; its records are then handed out by next_in_chunk().
  void open_chunk(ByteCursor& cursor, std::uint64_t chunk_offset, std::uint64_t chunk_length) {
    CurrentChunk chunk;
    chunk.info.offset = chunk_offset;
    chunk.info.length = chunk_length;
    chunk.info.message_start_time_ns = cursor.u64();
    chunk.info.message_end_time_ns = cursor.u64();
    chunk.info.uncompressed_size = cursor.u64();
    const std::uint32_t stored_crc = cursor.u32();
    const std::string compression = cursor.string();
    const std::uint64_t records_size = cursor.u64();
    chunk.records_offset = chunk_offset + kMcapRecordPrefixSize + cursor.position();
    chunk.records = cursor.bytes(records_size);
    if (!compression.empty()) {
      throw McapFormatError(path_.string() + ": " + chunk_text(chunk_offset) +
                            " uses compression \"" + compression +
                            "\"; this reader supports only uncompressed chunks (compression \"\")");
    }
    if (chunk.records.size() != chunk.info.uncompressed_size) {
      cursor.fail("uncompressed_size " + std::to_string(chunk.info.uncompressed_size) +
                  " differs from the records size " + std::to_string(chunk.records.size()));
    }
    // Checked before the first of its messages is handed out, so none from a corrupt chunk is.
    if (options_.verify_crcs && stored_crc != 0) {
      const std::uint32_t computed = crc32(chunk.records);
      if (computed != stored_crc) {
        throw McapFormatError(path_.string() + ": chunk CRC mismatch in the " +
                              chunk_text(chunk_offset) + " (stored " + hex(stored_crc, 8) +
                              ", computed " + hex(computed, 8) + ")");
      }
    }
    chunk_ = chunk;
  }

  // Reads the current chunk's records on to its next message. When none is left, closes the
  // chunk (on_chunk runs after the chunk's messages) and returns nullopt.
  std::optional<McapMessageView> next_in_chunk() {
    CurrentChunk& chunk = *chunk_;
    while (chunk.position < chunk.records.size()) {
      const std::uint64_t record_offset = chunk.records_offset + chunk.position;
      ByteCursor prefix(chunk.records.subspan(chunk.position), path_, record_offset, "chunked");
      const std::uint8_t opcode = prefix.u8();
      const auto content = prefix.bytes(prefix.u64());
      chunk.position += kMcapRecordPrefixSize + content.size();
      ByteCursor record(content, path_, record_offset, record_name(opcode));
      switch (static_cast<McapOpcode>(opcode)) {
        case McapOpcode::kSchema:
          add_schema(parse_schema(record), record);
          break;
        case McapOpcode::kChannel:
          add_channel(parse_channel(record), record);
          break;
        case McapOpcode::kMessage: {
          auto message = accept(parse_message(record), record);
          ++chunk.info.message_count;
          return message;
        }
        default:
          if (opcode == 0 || is_known_opcode(opcode)) {
            record.fail("a record with " + opcode_text(opcode) + " inside the " +
                        chunk_text(chunk.info.offset));
          }
          break;  // an extension record: skipped
      }
    }
    result_.chunks.push_back(chunk.info);
    chunk_.reset();
    if (visitor_.on_chunk) visitor_.on_chunk(result_.chunks.back());
    return std::nullopt;
  }

  static std::string chunk_text(std::uint64_t chunk_offset) {
    return "chunk at offset " + std::to_string(chunk_offset);
  }

  void add_schema(McapSchema schema, const ByteCursor& cursor) {
    if (schema.id == 0) return;  // the spec: invalid, to be ignored by readers
    if (const auto known = schema_positions_.find(schema.id); known != schema_positions_.end()) {
      if (result_.schemas[known->second] != schema) {
        cursor.fail("schema id " + std::to_string(schema.id) + " was defined differently before");
      }
      return;
    }
    schema_positions_.emplace(schema.id, result_.schemas.size());
    result_.schemas.push_back(std::move(schema));
    if (visitor_.on_schema) visitor_.on_schema(result_.schemas.back());
  }

  void add_channel(McapChannel channel, const ByteCursor& cursor) {
    if (channel.schema_id != 0 && !schema_positions_.contains(channel.schema_id)) {
      cursor.fail("channel " + std::to_string(channel.id) + " refers to schema " +
                  std::to_string(channel.schema_id) + ", which has no Schema record before it");
    }
    if (const auto known = channel_positions_.find(channel.id); known != channel_positions_.end()) {
      if (result_.channels[known->second] != channel) {
        cursor.fail("channel id " + std::to_string(channel.id) + " was defined differently before");
      }
      return;
    }
    channel_positions_.emplace(channel.id, result_.channels.size());
    result_.channels.push_back(std::move(channel));
    if (visitor_.on_channel) visitor_.on_channel(result_.channels.back());
  }

  // Counts a message whose channel was defined before it (a format error otherwise).
  McapMessageView accept(const McapMessageView& message, const ByteCursor& cursor) {
    if (!channel_positions_.contains(message.channel_id)) {
      cursor.fail("the message is on channel " + std::to_string(message.channel_id) +
                  ", which has no Channel record before it");
    }
    ++result_.message_count;
    return message;
  }

  void truncate(std::uint64_t offset, std::string reason) {
    result_.truncated_at = offset;
    result_.truncation_reason = std::move(reason);
    finished_ = true;
  }

  void read(std::span<std::byte> out) {
    file_.read(out);
    consumed(out);
  }

  void consumed(std::span<const std::byte> bytes) {
    if (options_.verify_crcs) running_crc_.update(bytes);
  }

  // One record's content, in a buffer reused across records (its size is bounded by the file).
  std::span<const std::byte> read_content(std::uint64_t length) {
    if (length > record_buffer_.capacity()) {
      // Grown to exactly this record, with the old buffer freed first: vector's own growth
      // would copy the stale bytes and could reserve up to twice the largest chunk.
      record_buffer_ = std::vector<std::byte>();
      record_buffer_.reserve(static_cast<std::size_t>(length));
    }
    record_buffer_.resize(static_cast<std::size_t>(length));
    read(record_buffer_);
    return record_buffer_;
  }

  void skip(std::uint64_t length) {
    if (!options_.verify_crcs) return file_.seek(file_.position() + length);
    // The skipped bytes still count for the data section and summary CRCs.
    std::array<std::byte, std::size_t{64} * 1024> block{};
    while (length > 0) {
      const auto step = static_cast<std::size_t>(std::min<std::uint64_t>(length, block.size()));
      read(std::span(block).first(step));
      length -= step;
    }
  }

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
  Crc32 running_crc_;
  std::uint64_t summary_section_start_ = 0;
  bool header_seen_ = false;
  bool data_end_seen_ = false;
  bool finished_ = false;
};

// ----- Summary -----------------------------------------------------------------------------

// Reads the footer and the summary section it points at; nullopt when the file has no footer
// (truncated) or no summary. The section is checked against its CRC in blocks and then parsed
// one record at a time in `buffer`, so that memory stays at one record even when a damaged
// footer points far back into the data section.
std::optional<McapSummary> read_summary_section(InputFile& file, const McapReadOptions& options,
                                                std::vector<std::byte>& buffer) {
  const std::filesystem::path& path = file.path();
  file.seek(0);
  if (!check_opening_magic(file, path)) return std::nullopt;
  // The smallest file with a footer: magic, a Header of two empty strings, Footer, magic.
  constexpr std::uint64_t kSmallestFile =
      kMcapMagicSize + kMcapRecordPrefixSize + 4 + 4 + kFooterRecordSize + kMcapMagicSize;
  if (file.size() < kSmallestFile) return std::nullopt;

  const std::uint64_t footer_offset = file.size() - kMcapMagicSize - kFooterRecordSize;
  file.seek(footer_offset);
  std::array<std::byte, kFooterRecordSize + kMcapMagicSize> tail{};
  file.read(tail);
  if (!std::equal(kMagic.begin(), kMagic.end(), tail.begin() + kFooterRecordSize)) {
    return std::nullopt;  // no closing magic: a truncated recording
  }
  ByteCursor footer(tail, path, footer_offset, "Footer");
  const std::uint8_t opcode = footer.u8();
  const std::uint64_t length = footer.u64();
  if (opcode != static_cast<std::uint8_t>(McapOpcode::kFooter) || length != kFooterContentSize) {
    footer.fail("expected a Footer record of " + std::to_string(kFooterContentSize) +
                " bytes before the closing magic, found " + opcode_text(opcode) + " of " +
                std::to_string(length) + " bytes");
  }
  const std::uint64_t summary_start = footer.u64();
  static_cast<void>(footer.u64());  // summary_offset_start
  const std::uint32_t stored_crc = footer.u32();
  if (summary_start == 0) return std::nullopt;
  if (summary_start < kMcapMagicSize + kMcapRecordPrefixSize || summary_start > footer_offset) {
    footer.fail("summary_start " + std::to_string(summary_start) + " is outside the file");
  }

  if (options.verify_crcs && stored_crc != 0) {
    // Checked before parsing, so that a damaged summary is reported as such and not as the
    // malformed record the damage may have made.
    file.seek(summary_start);
    Crc32 crc;
    std::array<std::byte, std::size_t{64} * 1024> block{};
    for (std::uint64_t left = footer_offset - summary_start; left > 0;) {
      const auto step = static_cast<std::size_t>(std::min<std::uint64_t>(left, block.size()));
      file.read(std::span(block).first(step));
      crc.update(std::span(block).first(step));
      left -= step;
    }
    crc.update(std::span(tail).first(kFooterCrcCoveredSize));
    if (crc.value() != stored_crc) {
      throw McapFormatError(path.string() + ": summary CRC mismatch in the Footer at offset " +
                            std::to_string(footer_offset) + " (stored " + hex(stored_crc, 8) +
                            ", computed " + hex(crc.value(), 8) + ")");
    }
  }

  McapSummary summary;
  file.seek(summary_start);
  while (file.position() < footer_offset) {
    const std::uint64_t record_offset = file.position();
    const std::uint64_t left = footer_offset - record_offset;
    std::array<std::byte, kMcapRecordPrefixSize> prefix_bytes{};
    const auto prefix_size =
        static_cast<std::size_t>(std::min<std::uint64_t>(left, prefix_bytes.size()));
    const std::span<std::byte> prefix_read = std::span(prefix_bytes).first(prefix_size);
    file.read(prefix_read);
    ByteCursor prefix(prefix_read, path, record_offset, "summary");
    const std::uint8_t record_opcode = prefix.u8();
    const std::uint64_t content_size = prefix.u64();
    if (content_size > left - kMcapRecordPrefixSize) {
      prefix.fail("a field runs past the end of the record");
    }
    buffer.resize(static_cast<std::size_t>(content_size));
    file.read(buffer);
    ByteCursor record(buffer, path, record_offset, record_name(record_opcode));
    if (record_opcode == static_cast<std::uint8_t>(McapOpcode::kSchema)) {
      summary.schemas.push_back(parse_schema(record));
    } else if (record_opcode == static_cast<std::uint8_t>(McapOpcode::kChannel)) {
      summary.channels.push_back(parse_channel(record));
    } else {
      add_summary_record(summary, record_opcode, record);  // anything else is skipped
    }
  }
  return summary;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// McapWriter

void detail::FileCloser::operator()(std::FILE* file) const {
  // Errors that matter were caught by the fflush before; there is no one to tell here.
  // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): called only by the owning unique_ptr
  static_cast<void>(std::fclose(file));
}

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)), file_(open_file(path, "wb", "writing")) {
  emit(kMagic);
  std::vector<std::byte> header;
  put_string(header, options_.profile, "profile");
  put_string(header, options_.library, "library");
  emit(framed_record(McapOpcode::kHeader, header));
  flush_file();
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; a caller that needs to know calls close() itself.
  }
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::span<const std::byte> data) {
  require_open("add_schema");
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error(path_.string() + ": add_schema: all 65535 schema ids are used");
  }
  McapSchema schema;
  schema.id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schema.name = name;
  schema.encoding = encoding;
  schema.data.assign(data.begin(), data.end());
  emit(schema_record(schema));
  // Flushed at once: the records a reader needs to decode the next chunk must survive a crash.
  flush_file();
  schemas_.push_back(std::move(schema));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  require_open("add_channel");
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument(path_.string() + ": add_channel(\"" + std::string(topic) +
                                "\"): unknown schema id " + std::to_string(schema_id));
  }
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error(path_.string() + ": add_channel: all 65535 channel ids are used");
  }
  ChannelState state;
  state.channel.id = static_cast<std::uint16_t>(channels_.size() + 1);
  state.channel.schema_id = schema_id;
  state.channel.topic = topic;
  state.channel.message_encoding = message_encoding;
  state.channel.metadata = metadata;
  emit(channel_record(state.channel));
  flush_file();
  channels_.push_back(std::move(state));
  return channels_.back().channel.id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::span<const std::byte> payload) {
  require_open("write");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument(path_.string() + ": write: unknown channel id " +
                                std::to_string(channel_id));
  }
  ChannelState& channel = channels_[channel_id - 1];

  const std::uint64_t offset_in_chunk = chunk_records_.size();
  put_u8(chunk_records_, static_cast<std::uint8_t>(McapOpcode::kMessage));
  put_u64(chunk_records_, kMessageFixedFieldsSize + payload.size());
  put_u16(chunk_records_, channel_id);
  put_u32(chunk_records_, channel.next_sequence);
  put_u64(chunk_records_, log_time_ns);
  put_u64(chunk_records_, publish_time_ns);
  put_bytes(chunk_records_, payload);

  if (chunk_message_index_.empty()) {
    chunk_start_time_ns_ = log_time_ns;
    chunk_end_time_ns_ = log_time_ns;
  } else {
    chunk_start_time_ns_ = std::min(chunk_start_time_ns_, log_time_ns);
    chunk_end_time_ns_ = std::max(chunk_end_time_ns_, log_time_ns);
  }
  chunk_message_index_[channel_id].push_back(IndexEntry{log_time_ns, offset_in_chunk});

  if (message_count_ == 0) {
    first_log_time_ns_ = log_time_ns;
    last_log_time_ns_ = log_time_ns;
  } else {
    first_log_time_ns_ = std::min(first_log_time_ns_, log_time_ns);
    last_log_time_ns_ = std::max(last_log_time_ns_, log_time_ns);
  }
  ++channel.next_sequence;  // unsigned: wraps at 2^32 as the field does
  ++channel.message_count;
  ++message_count_;

  if (chunk_records_.size() >= options_.chunk_size_bytes) close_chunk();
}

void McapWriter::flush() {
  require_open("flush");
  close_chunk();
  flush_file();
}

void McapWriter::close() {
  if (state_ == State::kClosed) return;
  if (state_ == State::kFailed) {
    // The failing call already threw; the file cannot be finished.
    file_.reset();
    state_ = State::kClosed;
    return;
  }
  try {
    write_summary_and_footer();
  } catch (...) {
    file_.reset();
    state_ = State::kClosed;
    throw;
  }
  file_.reset();
  state_ = State::kClosed;
}

void McapWriter::require_open(std::string_view operation) const {
  if (state_ == State::kClosed) {
    throw std::logic_error(path_.string() + ": " + std::string(operation) + " after close()");
  }
  if (state_ == State::kFailed) {
    throw std::logic_error(path_.string() + ": " + std::string(operation) +
                           " after an earlier write error");
  }
}

void McapWriter::close_chunk() {
  if (chunk_records_.empty()) return;
  const std::uint64_t chunk_offset = file_offset_;

  std::vector<std::byte> chunk_header;
  put_u8(chunk_header, static_cast<std::uint8_t>(McapOpcode::kChunk));
  put_u64(chunk_header, kChunkFixedFieldsSize + 4 + 8 + chunk_records_.size());
  put_u64(chunk_header, chunk_start_time_ns_);
  put_u64(chunk_header, chunk_end_time_ns_);
  put_u64(chunk_header, chunk_records_.size());  // uncompressed_size
  put_u32(chunk_header, crc32(chunk_records_));
  put_string(chunk_header, "", "compression");
  put_u64(chunk_header, chunk_records_.size());
  // Header and records written separately so that a large chunk is never copied.
  emit(chunk_header);
  emit(chunk_records_);

  McapChunkIndex index;
  index.message_start_time_ns = chunk_start_time_ns_;
  index.message_end_time_ns = chunk_end_time_ns_;
  index.chunk_start_offset = chunk_offset;
  index.chunk_length = file_offset_ - chunk_offset;
  index.compressed_size = chunk_records_.size();
  index.uncompressed_size = chunk_records_.size();

  const std::uint64_t message_index_start = file_offset_;
  for (auto& [channel_id, entries] : chunk_message_index_) {
    // Indexed readers look messages up by time; the index is kept in log_time order (stable,
    // so equal times stay in write order) even when the messages were not.
    std::stable_sort(entries.begin(), entries.end(), [](const IndexEntry& a, const IndexEntry& b) {
      return a.log_time_ns < b.log_time_ns;
    });
    std::vector<std::byte> content;
    content.reserve(2 + 4 + entries.size() * 16);
    put_u16(content, channel_id);
    put_u32(content, checked_u32_length(entries.size() * 16, "message index"));
    for (const IndexEntry& entry : entries) {
      put_u64(content, entry.log_time_ns);
      put_u64(content, entry.offset);
    }
    index.message_index_offsets.emplace(channel_id, file_offset_);
    emit(framed_record(McapOpcode::kMessageIndex, content));
  }
  index.message_index_length = file_offset_ - message_index_start;
  chunk_indexes_.push_back(std::move(index));

  chunk_records_.clear();
  // One oversized message must not pin its buffer for the rest of the recording.
  if (chunk_records_.capacity() > 2 * options_.chunk_size_bytes + (std::size_t{1} << 16U)) {
    chunk_records_.shrink_to_fit();
  }
  chunk_message_index_.clear();
  // A crash from here on loses at most the next chunk.
  flush_file();
}

void McapWriter::write_summary_and_footer() {
  close_chunk();

  std::vector<std::byte> data_end;
  put_u32(data_end, running_crc_.value());  // every byte from the file start up to DataEnd
  emit(framed_record(McapOpcode::kDataEnd, data_end));

  const std::uint64_t summary_start = file_offset_;
  running_crc_.reset();
  std::vector<McapSummaryOffset> groups;
  const auto write_group = [&](McapOpcode opcode, const auto& write_records) {
    const std::uint64_t group_start = file_offset_;
    write_records();
    if (file_offset_ > group_start) {
      groups.push_back(McapSummaryOffset{opcode, group_start, file_offset_ - group_start});
    }
  };

  write_group(McapOpcode::kSchema, [&] {
    for (const McapSchema& schema : schemas_) emit(schema_record(schema));
  });
  write_group(McapOpcode::kChannel, [&] {
    for (const ChannelState& state : channels_) emit(channel_record(state.channel));
  });
  write_group(McapOpcode::kStatistics, [&] {
    std::vector<std::byte> content;
    put_u64(content, message_count_);
    put_u16(content, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(content, static_cast<std::uint32_t>(channels_.size()));
    put_u32(content, 0);  // attachments
    put_u32(content, 0);  // metadata
    put_u32(content, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put_u64(content, first_log_time_ns_);
    put_u64(content, last_log_time_ns_);
    std::map<std::uint16_t, std::uint64_t> channel_message_counts;
    for (const ChannelState& state : channels_) {
      channel_message_counts.emplace(state.channel.id, state.message_count);
    }
    put_u16_u64_map(content, channel_message_counts);
    emit(framed_record(McapOpcode::kStatistics, content));
  });
  write_group(McapOpcode::kChunkIndex, [&] {
    for (const McapChunkIndex& index : chunk_indexes_) {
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
      emit(framed_record(McapOpcode::kChunkIndex, content));
    }
  });

  const std::uint64_t summary_offset_start = file_offset_;
  for (const McapSummaryOffset& group : groups) {
    std::vector<std::byte> content;
    put_u8(content, static_cast<std::uint8_t>(group.group_opcode));
    put_u64(content, group.group_start);
    put_u64(content, group.group_length);
    emit(framed_record(McapOpcode::kSummaryOffset, content));
  }

  std::vector<std::byte> footer;
  put_u8(footer, static_cast<std::uint8_t>(McapOpcode::kFooter));
  put_u64(footer, kFooterContentSize);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  emit(footer);
  // The summary CRC covers the summary section and the footer up to summary_offset_start.
  std::vector<std::byte> footer_crc;
  put_u32(footer_crc, running_crc_.value());
  emit(footer_crc);
  emit(kMagic);
  flush_file();
}

void McapWriter::emit(std::span<const std::byte> bytes) {
  if (bytes.empty()) return;
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), file_.get());
  if (written != bytes.size()) {
    state_ = State::kFailed;
    throw std::runtime_error(path_.string() + ": write failed at offset " +
                             std::to_string(file_offset_ + written) + ": " +
                             system_error_text(errno));
  }
  running_crc_.update(bytes);
  file_offset_ += written;
}

void McapWriter::flush_file() {
  if (std::fflush(file_.get()) != 0) {
    state_ = State::kFailed;
    throw std::runtime_error(path_.string() + ": flush failed: " + system_error_text(errno));
  }
}

// ---------------------------------------------------------------------------------------------
// McapReader

McapContents McapReader::read_all(const std::filesystem::path& path) const {
  McapContents contents;
  McapVisitor visitor;
  visitor.on_message = [&contents](const McapMessageView& view) {
    contents.messages.push_back(McapMessage{view.channel_id,
                                            view.sequence,
                                            view.log_time_ns,
                                            view.publish_time_ns,
                                            {view.payload.begin(), view.payload.end()}});
  };
  static_cast<McapScanResult&>(contents) = scan(path, visitor);
  return contents;
}

McapScanResult McapReader::scan(const std::filesystem::path& path,
                                const McapVisitor& visitor) const {
  InputFile file(path);
  return Scanner(file, options_, visitor).run();
}

std::optional<McapSummary> McapReader::read_summary(const std::filesystem::path& path) const {
  InputFile file(path);
  std::vector<std::byte> buffer;
  return read_summary_section(file, options_, buffer);
}

// ---------------------------------------------------------------------------------------------
// McapCursor

struct McapCursor::Impl {
  Impl(const std::filesystem::path& file_path, McapReadOptions read_options)
      : path(file_path), options(read_options), file(path) {
    read_summary_up_front();
  }

  // A pass reports each schema and channel once, when first seen; they are kept here so that
  // the player can look up any message's channel.
  McapVisitor keeping_definitions() {
    McapVisitor keeper;
    keeper.on_schema = [this](const McapSchema& schema) {
      schemas.insert_or_assign(schema.id, schema);
    };
    keeper.on_channel = [this](const McapChannel& channel) {
      channels.insert_or_assign(channel.id, channel);
    };
    return keeper;
  }

  // Fills schemas and channels from the summary, so that a player can list the topics before
  // playing. Its own file handle, so the scanner's position stays where it is.
  void read_summary_up_front() {
    InputFile summary_file(path);
    std::vector<std::byte> buffer;
    try {
      summary = read_summary_section(summary_file, options, buffer);
    } catch (const McapFormatError&) {
      // Not an error yet: read_all reports a bad summary at the Footer, after every message,
      // and so does the pass when it gets there. Until then the cursor plays without it.
      summary.reset();
    }
    largest_buffer = std::max(largest_buffer, buffer.capacity());
    if (!summary.has_value()) return;
    for (const McapSchema& schema : summary->schemas) {
      if (schema.id != 0) schemas.insert_or_assign(schema.id, schema);  // 0: invalid, ignored
    }
    for (const McapChannel& channel : summary->channels) {
      channels.insert_or_assign(channel.id, channel);
    }
  }

  [[nodiscard]] std::size_t largest_buffer_bytes() const {
    return std::max(largest_buffer, scanner->buffer_capacity());
  }

  // Declared in the order they are built: the file refers to `path`, the scanner to `file`,
  // `options` and `visitor`; all stay put because the cursor holds the Impl by pointer.
  const std::filesystem::path path;
  const McapReadOptions options;
  const McapVisitor visitor = keeping_definitions();
  InputFile file;
  // Never null; a pointer because a Scanner, bound to its file, cannot be assigned.
  std::unique_ptr<Scanner> scanner = std::make_unique<Scanner>(file, options, visitor);
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::optional<McapSummary> summary;
  // The error that stopped the pass; next() repeats it until rewind().
  std::exception_ptr failure;
  // Of the buffers released so far: the summary's, and those of earlier passes.
  std::size_t largest_buffer = 0;
};

McapCursor::McapCursor(const std::filesystem::path& path, McapReadOptions options)
    : impl_(std::make_unique<Impl>(path, options)) {}

McapCursor::~McapCursor() = default;
McapCursor::McapCursor(McapCursor&&) noexcept = default;
McapCursor& McapCursor::operator=(McapCursor&&) noexcept = default;

std::optional<McapMessage> McapCursor::next() {
  if (impl_->failure) std::rethrow_exception(impl_->failure);
  std::optional<McapMessageView> view;
  try {
    view = impl_->scanner->next_message();
  } catch (const std::exception&) {
    // The pass stopped part-way through a record; going on from there would hand out messages
    // that read_all never returns.
    impl_->failure = std::current_exception();
    throw;
  }
  if (!view.has_value()) return std::nullopt;
  return McapMessage{view->channel_id,
                     view->sequence,
                     view->log_time_ns,
                     view->publish_time_ns,
                     {view->payload.begin(), view->payload.end()}};
}

void McapCursor::rewind() {
  impl_->largest_buffer = impl_->largest_buffer_bytes();
  try {
    impl_->scanner = std::make_unique<Scanner>(impl_->file, impl_->options, impl_->visitor);
  } catch (const std::exception&) {
    // The old pass lost its file position to the failed start: it cannot go on either.
    impl_->failure = std::current_exception();
    throw;
  }
  impl_->failure = nullptr;
}

const std::map<std::uint16_t, McapSchema>& McapCursor::schemas() const {
  return impl_->schemas;
}

const std::map<std::uint16_t, McapChannel>& McapCursor::channels() const {
  return impl_->channels;
}

const std::optional<McapSummary>& McapCursor::summary() const {
  return impl_->summary;
}

bool McapCursor::truncated() const {
  return truncated_at().has_value();
}

std::optional<std::uint64_t> McapCursor::truncated_at() const {
  return impl_->scanner->result().truncated_at;
}

const std::string& McapCursor::truncation_reason() const {
  return impl_->scanner->result().truncation_reason;
}

std::size_t McapCursor::largest_buffer_bytes() const {
  return impl_->largest_buffer_bytes();
}

}  // namespace ptg::record
