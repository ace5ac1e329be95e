#include "components/record/core/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "components/record/core/mcap_codec.hpp"

namespace ptg::record {

using detail::checked_u32_length;
using detail::put_u16;
using detail::put_u32;
using detail::put_u64;

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : path_(path),
      options_(std::move(options)),
      file_(detail::open_exclusive_for_writing(path, options_.overwrite)) {
  emit(detail::kMagic);
  emit(detail::header_record(options_.profile, options_.library));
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
  emit(detail::schema_record(schema));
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
  emit(detail::channel_record(state.channel));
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
  detail::put_message_record(
      chunk_records_,
      McapMessageView{channel_id, channel.next_sequence, log_time_ns, publish_time_ns, payload});
  chunk_times_.include(log_time_ns);
  chunk_message_index_[channel_id].push_back(IndexEntry{log_time_ns, offset_in_chunk});

  file_times_.include(log_time_ns);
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

  detail::ChunkFields fields;
  fields.message_start_time_ns = chunk_times_.start_ns;
  fields.message_end_time_ns = chunk_times_.end_ns;
  fields.uncompressed_size = chunk_records_.size();
  fields.uncompressed_crc = util::crc32(chunk_records_);
  fields.records_size = chunk_records_.size();
  // Header and records written separately so that a large chunk is never copied.
  emit(detail::chunk_record_head(fields));
  emit(chunk_records_);

  McapChunkIndex index;
  index.message_start_time_ns = chunk_times_.start_ns;
  index.message_end_time_ns = chunk_times_.end_ns;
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
    // MessageIndex: channel_id, then (log_time, offset) pairs of uint64 as a byte-length array.
    std::vector<std::byte> content;
    content.reserve(2 + 4 + entries.size() * 16);
    put_u16(content, channel_id);
    put_u32(content, checked_u32_length(entries.size() * 16, "message index"));
    for (const IndexEntry& entry : entries) {
      put_u64(content, entry.log_time_ns);
      put_u64(content, entry.offset);
    }
    index.message_index_offsets.emplace(channel_id, file_offset_);
    emit(detail::framed_record(McapOpcode::kMessageIndex, content));
  }
  index.message_index_length = file_offset_ - message_index_start;
  chunk_indexes_.push_back(std::move(index));

  chunk_records_.clear();
  // One oversized message must not pin its buffer for the rest of the recording.
  if (chunk_records_.capacity() > 2 * options_.chunk_size_bytes + (std::size_t{1} << 16U)) {
    chunk_records_.shrink_to_fit();
  }
  chunk_message_index_.clear();
  chunk_times_ = {};
  // A crash from here on loses at most the next chunk.
  flush_file();
}

void McapWriter::write_summary_and_footer() {
  close_chunk();

  // Its CRC covers every byte from the file start up to DataEnd.
  emit(detail::data_end_record(running_crc_.value()));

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
    for (const McapSchema& schema : schemas_) emit(detail::schema_record(schema));
  });
  write_group(McapOpcode::kChannel, [&] {
    for (const ChannelState& state : channels_) emit(detail::channel_record(state.channel));
  });
  write_group(McapOpcode::kStatistics, [&] {
    McapStatistics statistics;
    statistics.message_count = message_count_;
    statistics.schema_count = static_cast<std::uint16_t>(schemas_.size());
    statistics.channel_count = static_cast<std::uint32_t>(channels_.size());
    statistics.attachment_count = 0;  // the writer writes no attachments
    statistics.metadata_count = 0;    // nor metadata records
    statistics.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
    statistics.message_start_time_ns = file_times_.start_ns;
    statistics.message_end_time_ns = file_times_.end_ns;
    for (const ChannelState& state : channels_) {
      statistics.channel_message_counts.emplace(state.channel.id, state.message_count);
    }
    emit(detail::statistics_record(statistics));
  });
  write_group(McapOpcode::kChunkIndex, [&] {
    for (const McapChunkIndex& index : chunk_indexes_) emit(detail::chunk_index_record(index));
  });

  const std::uint64_t summary_offset_start = file_offset_;
  for (const McapSummaryOffset& group : groups) emit(detail::summary_offset_record(group));

  emit(detail::footer_record_head(summary_start, summary_offset_start));
  // The summary CRC covers the summary section and the footer up to summary_offset_start.
  std::vector<std::byte> footer_crc;
  put_u32(footer_crc, running_crc_.value());
  emit(footer_crc);
  emit(detail::kMagic);
  flush_file();
}

void McapWriter::emit(std::span<const std::byte> bytes) {
  if (bytes.empty()) return;
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), file_.get());
  if (written != bytes.size()) {
    state_ = State::kFailed;
    throw std::runtime_error(path_.string() + ": write failed at offset " +
                             std::to_string(file_offset_ + written) + ": " +
                             detail::system_error_text(errno));
  }
  running_crc_.update(bytes);
  file_offset_ += written;
}

void McapWriter::flush_file() {
  if (std::fflush(file_.get()) != 0) {
    state_ = State::kFailed;
    throw std::runtime_error(path_.string() +
                             ": flush failed: " + detail::system_error_text(errno));
  }
}

}  // namespace ptg::record
