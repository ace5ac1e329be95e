#include "components/record/core/mcap_scanner.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace ptg::record::detail {
namespace {

// " (stored 0x..., computed 0x...)", the end of every CRC mismatch error.
std::string stored_and_computed(std::uint32_t stored, std::uint32_t computed) {
  return " (stored " + hex(stored, 8) + ", computed " + hex(computed, 8) + ")";
}

[[noreturn]] void throw_summary_crc_mismatch(const std::filesystem::path& path,
                                             std::uint64_t footer_offset, std::uint32_t stored,
                                             std::uint32_t computed) {
  throw McapFormatError(path.string() + ": summary CRC mismatch in the Footer at offset " +
                        std::to_string(footer_offset) + stored_and_computed(stored, computed));
}

[[noreturn]] void throw_bad_magic(const std::filesystem::path& path) {
  throw McapFormatError(path.string() + ": not an MCAP file (bad magic)");
}

std::string chunk_text(std::uint64_t chunk_offset) {
  return "chunk at offset " + std::to_string(chunk_offset);
}

// Keeps the first definition of an id, at its position in `known`; a later one must be the
// same (a format error naming `kind` otherwise). True when the id is new.
template <typename Record>
bool keep_definition(Record record, std::vector<Record>& known,
                     std::map<std::uint16_t, std::size_t>& positions, const ByteCursor& cursor,
                     std::string_view kind) {
  if (const auto found = positions.find(record.id); found != positions.end()) {
    if (known[found->second] != record) {
      cursor.fail(std::string(kind) + " id " + std::to_string(record.id) +
                  " was defined differently before");
    }
    return false;
  }
  positions.emplace(record.id, known.size());
  known.push_back(std::move(record));
  return true;
}

}  // namespace

// ----- Files -------------------------------------------------------------------------------

InputFile::InputFile(const std::filesystem::path& path)
    : path_(path), file_(open_file(path, "rb", "reading")) {
  std::error_code error;
  size_ = std::filesystem::file_size(path, error);
  if (error) {
    throw std::runtime_error(path.string() + ": cannot get the file size: " + error.message());
  }
}

void InputFile::read(std::span<std::byte> out) {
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

void InputFile::read_into(util::Crc32& crc, std::uint64_t length) {
  std::array<std::byte, std::size_t{64} * 1024> block{};
  while (length > 0) {
    const auto step = static_cast<std::size_t>(std::min<std::uint64_t>(length, block.size()));
    read(std::span(block).first(step));
    crc.update(std::span(block).first(step));
    length -= step;
  }
}

void InputFile::seek(std::uint64_t offset) {
  if (offset > static_cast<std::uint64_t>(std::numeric_limits<long>::max()) ||
      std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) != 0) {
    throw std::runtime_error(path_.string() + ": cannot seek to offset " + std::to_string(offset) +
                             ": " + system_error_text(errno));
  }
  position_ = offset;
}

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

Scanner::Scanner(InputFile& file, const McapReadOptions& options, const McapVisitor& visitor)
    : path_(file.path()), options_(options), visitor_(visitor), file_(file) {
  file_.seek(0);
  if (check_opening_magic(file_, path_)) {
    consumed(kMagic);
  } else {
    truncate(0, "the file ends inside the opening magic");
  }
}

McapScanResult Scanner::run() {
  while (const auto message = next_message()) {
    if (visitor_.on_message) visitor_.on_message(*message);
  }
  return std::move(result_);
}

std::optional<McapMessageView> Scanner::read_record() {
  const std::uint64_t offset = file_.position();
  if (file_.remaining() == 0) {
    truncate(offset, "the file ends without a Footer");
    return std::nullopt;
  }
  if (file_.remaining() < kMcapRecordPrefixSize) {
    truncate(offset, "the file ends inside a record prefix");
    return std::nullopt;
  }
  const util::Crc32 crc_before_record = running_crc_;
  std::array<std::byte, kMcapRecordPrefixSize> prefix_bytes{};
  read(prefix_bytes);
  ByteCursor prefix(prefix_bytes, path_, offset, "record prefix");
  const auto [opcode, length] = parse_record_prefix(prefix);
  if (opcode == 0) {
    // 0x00 is no valid opcode; after a crash a file system can leave the unwritten tail of a
    // file zero-filled, so this is where the recording stopped.
    truncate(offset, "zero bytes where a record should start");
    return std::nullopt;
  }
  if (length > file_.remaining()) {
    truncate(offset, "the " + std::string(record_name(opcode)) + " record (" + opcode_text(opcode) +
                         ") needs " + std::to_string(length) + " bytes, the file has " +
                         std::to_string(file_.remaining()));
    return std::nullopt;
  }
  if (!header_seen_ && opcode != static_cast<std::uint8_t>(McapOpcode::kHeader)) {
    throw McapFormatError(path_.string() + ": expected a Header record at offset " +
                          std::to_string(offset) + ", found " + opcode_text(opcode));
  }
  const util::Crc32 crc_after_prefix = running_crc_;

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
                              std::to_string(offset) + stored_and_computed(stored, computed));
      }
      data_end_seen_ = true;
      // The summary section, and its CRC, start right after DataEnd.
      summary_section_start_ = file_.position();
      running_crc_.reset();
      return std::nullopt;
    }
    case McapOpcode::kStatistics:
    case McapOpcode::kChunkIndex:
    case McapOpcode::kSummaryOffset: {
      ByteCursor cursor(read_content(length), path_, offset, record_name(opcode));
      add_summary_record(summary_, opcode, cursor);
      return std::nullopt;
    }
    default:
      break;
  }
  // MessageIndex, attachments, metadata and their indexes carry nothing a replay needs, and
  // the spec requires readers to skip opcodes they do not know.
  skip(length);
  return std::nullopt;
}

void Scanner::read_footer(std::uint64_t offset, std::uint64_t length,
                          const util::Crc32& crc_after_prefix) {
  const auto content = read_content(length);
  ByteCursor cursor(content, path_, offset, "Footer");
  // summary_offset_start is not needed by a scan.
  const FooterFields footer = parse_footer(cursor);
  if (footer.summary_start != 0 && data_end_seen_ &&
      footer.summary_start != summary_section_start_) {
    cursor.fail("summary_start " + std::to_string(footer.summary_start) +
                " is not where the data section ends (" + std::to_string(summary_section_start_) +
                ")");
  }
  if (options_.verify_crcs && footer.summary_crc != 0 && footer.summary_start != 0 &&
      data_end_seen_) {
    util::Crc32 summary_crc = crc_after_prefix;
    summary_crc.update(content.first(kFooterCrcCoveredSize - kMcapRecordPrefixSize));
    if (summary_crc.value() != footer.summary_crc) {
      throw_summary_crc_mismatch(path_, offset, footer.summary_crc, summary_crc.value());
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
  if (footer.summary_start != 0) result_.summary = std::move(summary_);
  finished_ = true;
}

void Scanner::open_chunk(ByteCursor& cursor, std::uint64_t chunk_offset,
                         std::uint64_t chunk_length) {
  const ChunkFields fields = parse_chunk_fields(cursor);
  CurrentChunk chunk;
  chunk.info.offset = chunk_offset;
  chunk.info.length = chunk_length;
  chunk.info.message_start_time_ns = fields.message_start_time_ns;
  chunk.info.message_end_time_ns = fields.message_end_time_ns;
  chunk.info.uncompressed_size = fields.uncompressed_size;
  chunk.records_offset = chunk_offset + kMcapRecordPrefixSize + cursor.position();
  chunk.records = cursor.bytes(fields.records_size);
  if (!fields.compression.empty()) {
    throw McapFormatError(path_.string() + ": " + chunk_text(chunk_offset) +
                          " uses compression \"" + fields.compression +
                          "\"; this reader supports only uncompressed chunks (compression \"\")");
  }
  if (chunk.records.size() != chunk.info.uncompressed_size) {
    cursor.fail("uncompressed_size " + std::to_string(chunk.info.uncompressed_size) +
                " differs from the records size " + std::to_string(chunk.records.size()));
  }
  // Checked before the first of its messages is handed out, so none from a corrupt chunk is.
  if (options_.verify_crcs && fields.uncompressed_crc != 0) {
    const std::uint32_t computed = util::crc32(chunk.records);
    if (computed != fields.uncompressed_crc) {
      throw McapFormatError(path_.string() + ": chunk CRC mismatch in the " +
                            chunk_text(chunk_offset) +
                            stored_and_computed(fields.uncompressed_crc, computed));
    }
  }
  chunk_ = chunk;
}

std::optional<McapMessageView> Scanner::next_in_chunk() {
  CurrentChunk& chunk = *chunk_;
  while (chunk.position < chunk.records.size()) {
    const std::uint64_t record_offset = chunk.records_offset + chunk.position;
    ByteCursor prefix(chunk.records.subspan(chunk.position), path_, record_offset, "chunked");
    const RecordPrefix framing = parse_record_prefix(prefix);
    const std::uint8_t opcode = framing.opcode;
    const auto content = prefix.bytes(framing.content_length);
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

void Scanner::add_schema(McapSchema schema, const ByteCursor& cursor) {
  if (schema.id == 0) return;  // the spec: invalid, to be ignored by readers
  if (keep_definition(std::move(schema), result_.schemas, schema_positions_, cursor, "schema") &&
      visitor_.on_schema) {
    visitor_.on_schema(result_.schemas.back());
  }
}

void Scanner::add_channel(McapChannel channel, const ByteCursor& cursor) {
  if (channel.schema_id != 0 && !schema_positions_.contains(channel.schema_id)) {
    cursor.fail("channel " + std::to_string(channel.id) + " refers to schema " +
                std::to_string(channel.schema_id) + ", which has no Schema record before it");
  }
  if (keep_definition(std::move(channel), result_.channels, channel_positions_, cursor,
                      "channel") &&
      visitor_.on_channel) {
    visitor_.on_channel(result_.channels.back());
  }
}

McapMessageView Scanner::accept(const McapMessageView& message, const ByteCursor& cursor) {
  if (!channel_positions_.contains(message.channel_id)) {
    cursor.fail("the message is on channel " + std::to_string(message.channel_id) +
                ", which has no Channel record before it");
  }
  ++result_.message_count;
  return message;
}

void Scanner::truncate(std::uint64_t offset, std::string reason) {
  result_.truncated_at = offset;
  result_.truncation_reason = std::move(reason);
  finished_ = true;
}

void Scanner::read(std::span<std::byte> out) {
  file_.read(out);
  consumed(out);
}

void Scanner::consumed(std::span<const std::byte> bytes) {
  if (options_.verify_crcs) running_crc_.update(bytes);
}

std::span<const std::byte> Scanner::read_content(std::uint64_t length) {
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

void Scanner::skip(std::uint64_t length) {
  if (!options_.verify_crcs) return file_.seek(file_.position() + length);
  // The skipped bytes still count for the data section and summary CRCs.
  file_.read_into(running_crc_, length);
}

// ----- Summary -----------------------------------------------------------------------------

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
  const auto [opcode, length] = parse_record_prefix(footer);
  if (opcode != static_cast<std::uint8_t>(McapOpcode::kFooter) || length != kFooterContentSize) {
    footer.fail("expected a Footer record of " + std::to_string(kFooterContentSize) +
                " bytes before the closing magic, found " + opcode_text(opcode) + " of " +
                std::to_string(length) + " bytes");
  }
  const FooterFields fields = parse_footer(footer);
  if (fields.summary_start == 0) return std::nullopt;
  if (fields.summary_start < kMcapMagicSize + kMcapRecordPrefixSize ||
      fields.summary_start > footer_offset) {
    footer.fail("summary_start " + std::to_string(fields.summary_start) + " is outside the file");
  }

  if (options.verify_crcs && fields.summary_crc != 0) {
    // Checked before parsing, so that a damaged summary is reported as such and not as the
    // malformed record the damage may have made.
    file.seek(fields.summary_start);
    util::Crc32 crc;
    file.read_into(crc, footer_offset - fields.summary_start);
    crc.update(std::span(tail).first(kFooterCrcCoveredSize));
    if (crc.value() != fields.summary_crc) {
      throw_summary_crc_mismatch(path, footer_offset, fields.summary_crc, crc.value());
    }
  }

  McapSummary summary;
  file.seek(fields.summary_start);
  while (file.position() < footer_offset) {
    const std::uint64_t record_offset = file.position();
    const std::uint64_t left = footer_offset - record_offset;
    std::array<std::byte, kMcapRecordPrefixSize> prefix_bytes{};
    const auto prefix_size =
        static_cast<std::size_t>(std::min<std::uint64_t>(left, prefix_bytes.size()));
    const std::span<std::byte> prefix_read = std::span(prefix_bytes).first(prefix_size);
    file.read(prefix_read);
    ByteCursor prefix(prefix_read, path, record_offset, "summary");
    const RecordPrefix framing = parse_record_prefix(prefix);
    if (framing.content_length > left - kMcapRecordPrefixSize) {
      prefix.fail("a field runs past the end of the record");
    }
    buffer.resize(static_cast<std::size_t>(framing.content_length));
    file.read(buffer);
    ByteCursor record(buffer, path, record_offset, record_name(framing.opcode));
    if (framing.opcode == static_cast<std::uint8_t>(McapOpcode::kSchema)) {
      summary.schemas.push_back(parse_schema(record));
    } else if (framing.opcode == static_cast<std::uint8_t>(McapOpcode::kChannel)) {
      summary.channels.push_back(parse_channel(record));
    } else {
      add_summary_record(summary, framing.opcode, record);  // anything else is skipped
    }
  }
  return summary;
}

}  // namespace ptg::record::detail
