// The MCAP writer and readers of components/record/core: round trips, CRC checks, recordings
// cut at every byte, files that are not MCAP, records the reader must skip, and the pull-based
// cursor a player replays with.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "components/record/core/mcap.hpp"
#include "components/util/core/crc32.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg::record {
namespace {

namespace fs = std::filesystem;
using util::Crc32;
using util::crc32;

using Bytes = std::vector<std::byte>;

// Each test's own folder, removed afterwards.
class TempDir : public testing::TempDir {
 public:
  TempDir() : testing::TempDir("ptg_record_core_") {}
};

Bytes bytes_of(std::string_view text) {
  Bytes bytes;
  std::transform(text.begin(), text.end(), std::back_inserter(bytes),
                 [](char c) { return static_cast<std::byte>(c); });
  return bytes;
}

// Deterministic, position-dependent content, so a misplaced byte is noticed.
Bytes pattern(std::size_t size, std::uint32_t seed) {
  Bytes bytes(size);
  std::uint32_t state = seed * 2654435761U + 1U;
  for (std::byte& b : bytes) {
    state = state * 1664525U + 1013904223U;
    b = static_cast<std::byte>(state >> 24U);
  }
  return bytes;
}

Bytes read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return bytes_of(text);
}

void write_file(const fs::path& path, std::span<const std::byte> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),  // NOLINT: ofstream takes char
            static_cast<std::streamsize>(bytes.size()));
}

std::uint64_t read_le(std::span<const std::byte> bytes, std::size_t offset, std::size_t width) {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < width; ++i) {
    value |= static_cast<std::uint64_t>(bytes[offset + i]) << (8 * i);
  }
  return value;
}

std::uint8_t opcode_at(std::span<const std::byte> file, std::uint64_t offset) {
  return static_cast<std::uint8_t>(file[static_cast<std::size_t>(offset)]);
}

// Hand-built records, for files the writer would never produce.
class RecordBuilder {
 public:
  RecordBuilder& u8(std::uint8_t v) { return uint(v, 1); }
  RecordBuilder& u16(std::uint16_t v) { return uint(v, 2); }
  RecordBuilder& u32(std::uint32_t v) { return uint(v, 4); }
  RecordBuilder& u64(std::uint64_t v) { return uint(v, 8); }
  RecordBuilder& raw(std::span<const std::byte> b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }
  RecordBuilder& str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    return raw(bytes_of(s));
  }
  [[nodiscard]] const Bytes& bytes() const { return bytes_; }
  // This builder's bytes as the content of a record with `opcode`.
  [[nodiscard]] Bytes record(std::uint8_t opcode) const {
    RecordBuilder framed;
    framed.u8(opcode).u64(bytes_.size()).raw(bytes_);
    return framed.bytes_;
  }

 private:
  RecordBuilder& uint(std::uint64_t v, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) bytes_.push_back(static_cast<std::byte>(v >> (8 * i)));
    return *this;
  }
  Bytes bytes_;
};

const Bytes kMagic = {std::byte{0x89}, std::byte{'M'},  std::byte{'C'},  std::byte{'A'},
                      std::byte{'P'},  std::byte{0x30}, std::byte{'\r'}, std::byte{'\n'}};

void append(Bytes& out, const Bytes& more) {
  out.insert(out.end(), more.begin(), more.end());
}

Bytes message_record(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, std::string_view payload) {
  return RecordBuilder{}
      .u16(channel)
      .u32(sequence)
      .u64(log_time)
      .u64(publish_time)
      .raw(bytes_of(payload))
      .record(0x05);
}

Bytes chunk_record(const Bytes& records, std::string_view compression, std::uint32_t crc) {
  return RecordBuilder{}
      .u64(0)
      .u64(0)
      .u64(records.size())
      .u32(crc)
      .str(compression)
      .u64(records.size())
      .raw(records)
      .record(0x06);
}

// magic, Header, then `data` records, DataEnd (with the real CRC), a Footer with no summary.
Bytes hand_written_file(const std::vector<Bytes>& data) {
  Bytes file = kMagic;
  append(file, RecordBuilder{}.str("x-test").str("hand").record(0x01));
  for (const Bytes& record : data) append(file, record);
  append(file, RecordBuilder{}.u32(crc32(file)).record(0x0F));
  append(file, RecordBuilder{}.u64(0).u64(0).u32(0).record(0x02));
  append(file, kMagic);
  return file;
}

std::string error_of(const fs::path& path, McapReadOptions options = {}) {
  try {
    static_cast<void>(McapReader(options).read_all(path));
  } catch (const McapFormatError& error) {
    return error.what();
  }
  return "(no error)";
}

McapWriterOptions chunked(std::size_t chunk_size_bytes) {
  McapWriterOptions options;
  options.chunk_size_bytes = chunk_size_bytes;
  return options;
}

// What the writer was asked to write, to compare with what the reader returns.
struct Recording {
  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::vector<McapMessage> messages;
  std::map<std::uint16_t, std::uint32_t> next_sequence;

  void write(McapWriter& writer, std::uint16_t channel, std::uint64_t log_time,
             std::uint64_t publish_time, Bytes payload) {
    writer.write(channel, log_time, publish_time, payload);
    messages.push_back(
        McapMessage{channel, next_sequence[channel]++, log_time, publish_time, std::move(payload)});
  }
};

// A small recording in many chunks: two schemas, three channels, 40 messages of 0..60 bytes.
Recording write_small_recording(const fs::path& path, std::size_t chunk_size_bytes) {
  Recording r;
  McapWriter writer(path, chunked(chunk_size_bytes));
  const Bytes track_schema = bytes_of("uint32 id\nfloat32 x\nfloat32 y\n");
  r.schemas.push_back({writer.add_schema("ptg/Track", "ros2msg", track_schema), "ptg/Track",
                       "ros2msg", track_schema});
  r.schemas.push_back({writer.add_schema("ptg/Count", "jsonschema", bytes_of("{}")), "ptg/Count",
                       "jsonschema", bytes_of("{}")});
  r.channels.push_back({writer.add_channel(1, "/tracks", "cdr"), 1, "/tracks", "cdr", {}});
  const std::map<std::string, std::string> metadata = {{"qos", "reliable"}, {"unit", "people"}};
  r.channels.push_back(
      {writer.add_channel(2, "/count", "json", metadata), 2, "/count", "json", metadata});
  for (std::uint64_t i = 0; i < 40; ++i) {
    if (i == 20) {
      // A channel added mid-recording, without a schema.
      r.channels.push_back({writer.add_channel(0, "/log", "text"), 0, "/log", "text", {}});
    }
    const auto channel = static_cast<std::uint16_t>(i < 20 ? 1 + (i % 2) : 1 + (i % 3));
    r.write(writer, channel, 1000 + i * 10, 900 + i * 10, pattern((i * 7) % 61, i));
  }
  writer.close();
  return r;
}

// ----- CRC-32 ------------------------------------------------------------------------------

TEST(Crc32, MatchesTheZlibCheckValue) {
  EXPECT_EQ(crc32(bytes_of("123456789")), 0xCBF43926U);
  EXPECT_EQ(crc32({}), 0U);
  EXPECT_EQ(crc32(bytes_of("The quick brown fox jumps over the lazy dog")), 0x414FA339U);
}

TEST(Crc32, PiecesGiveTheSameValueAsOneBuffer) {
  const Bytes data = pattern(1000, 7);
  for (const std::size_t split : {0, 1, 3, 4, 5, 500, 999, 1000}) {
    Crc32 crc;
    crc.update(std::span(data).first(split));
    crc.update(std::span(data).subspan(split));
    EXPECT_EQ(crc.value(), crc32(data)) << "split at " << split;
  }
}

// ----- Writer and reader -------------------------------------------------------------------

TEST(Mcap, RoundTripKeepsSchemasChannelsMessagesAndOrder) {
  const TempDir dir;
  const fs::path path = dir.file("round_trip.mcap");
  Recording r;
  std::uint64_t bytes_at_close = 0;
  {
    McapWriter writer(path);  // default 1 MiB chunks
    const Bytes idl = bytes_of("module ptg { struct Track { long id; }; };");
    r.schemas.push_back(
        {writer.add_schema("ptg::Track", "omgidl", idl), "ptg::Track", "omgidl", idl});
    r.schemas.push_back({writer.add_schema("raw", "", {}), "raw", "", {}});
    r.channels.push_back({writer.add_channel(1, "/tracks", "cdr", {{"source", "tof"}}),
                          1,
                          "/tracks",
                          "cdr",
                          {{"source", "tof"}}});
    r.channels.push_back({writer.add_channel(2, "/blobs", "x-raw"), 2, "/blobs", "x-raw", {}});
    r.channels.push_back({writer.add_channel(0, "/notes", "text"), 0, "/notes", "text", {}});

    r.write(writer, 1, 10, 5, pattern(100, 1));
    r.write(writer, 3, 11, 11, {});                                 // empty payload
    r.write(writer, 2, 12, 12, pattern(std::size_t{2} << 20U, 2));  // 2 MiB: closes its chunk
    // Log times out of order stay in file (write) order.
    r.write(writer, 1, 9, 9, pattern(10, 3));
    r.write(writer, 1, 30, 29, pattern(1, 4));
    for (std::uint64_t i = 0; i < 3000; ++i) {  // ~1.2 MiB more: a chunk boundary of its own
      r.write(writer, static_cast<std::uint16_t>(1 + i % 3), 100 + i, 100 + i,
              pattern(400, static_cast<std::uint32_t>(i)));
    }
    r.write(writer, 2, 0xFFFFFFFFFFFFFFF0ULL, 0xFFFFFFFFFFFFFFF1ULL, pattern(3, 5));
    EXPECT_EQ(writer.messages_written(), r.messages.size());
    writer.close();
    bytes_at_close = writer.bytes_written();
    EXPECT_GE(writer.chunks_written(), 3U);
  }

  const McapContents contents = McapReader().read_all(path);
  EXPECT_FALSE(contents.truncated()) << contents.truncation_reason;
  EXPECT_EQ(contents.profile, "");
  EXPECT_EQ(contents.library, "ptgraph");
  EXPECT_EQ(contents.schemas, r.schemas);
  EXPECT_EQ(contents.channels, r.channels);
  ASSERT_EQ(contents.messages.size(), r.messages.size());
  for (std::size_t i = 0; i < r.messages.size(); ++i) {
    ASSERT_EQ(contents.messages[i], r.messages[i]) << "message " << i;
  }
  EXPECT_EQ(contents.messages[2].payload.size(), std::size_t{2} << 20U);
  EXPECT_EQ(contents.message_count, r.messages.size());
  EXPECT_GE(contents.chunks.size(), 3U);
  EXPECT_EQ(bytes_at_close, fs::file_size(path));

  // Sequences count per channel from 0.
  std::map<std::uint16_t, std::uint32_t> expected_sequence;
  for (const McapMessage& m : contents.messages) {
    EXPECT_EQ(m.sequence, expected_sequence[m.channel_id]++);
  }
}

TEST(Mcap, SmallChunksSplitMessagesAcrossManyChunks) {
  const TempDir dir;
  const fs::path path = dir.file("small_chunks.mcap");
  const Recording r = write_small_recording(path, 128);
  const McapContents contents = McapReader().read_all(path);
  EXPECT_FALSE(contents.truncated());
  EXPECT_EQ(contents.messages, r.messages);
  EXPECT_EQ(contents.channels, r.channels);
  EXPECT_GT(contents.chunks.size(), 5U);
  std::uint64_t in_chunks = 0;
  for (const McapChunkInfo& chunk : contents.chunks) {
    EXPECT_GT(chunk.message_count, 0U);
    EXPECT_LE(chunk.message_start_time_ns, chunk.message_end_time_ns);
    in_chunks += chunk.message_count;
  }
  EXPECT_EQ(in_chunks, r.messages.size());
}

TEST(Mcap, SummaryHasStatisticsChunkIndexesAndSummaryOffsets) {
  const TempDir dir;
  const fs::path path = dir.file("summary.mcap");
  const Recording r = write_small_recording(path, 256);
  const McapContents contents = McapReader().read_all(path);
  ASSERT_TRUE(contents.summary.has_value());
  const McapSummary& summary = *contents.summary;

  ASSERT_TRUE(summary.statistics.has_value());
  const McapStatistics& stats = *summary.statistics;
  EXPECT_EQ(stats.message_count, r.messages.size());
  EXPECT_EQ(stats.schema_count, 2U);
  EXPECT_EQ(stats.channel_count, 3U);
  EXPECT_EQ(stats.chunk_count, contents.chunks.size());
  EXPECT_EQ(stats.message_start_time_ns, 1000U);
  EXPECT_EQ(stats.message_end_time_ns, 1390U);
  std::map<std::uint16_t, std::uint64_t> per_channel;
  for (const McapMessage& m : r.messages) ++per_channel[m.channel_id];
  EXPECT_EQ(stats.channel_message_counts, per_channel);

  EXPECT_EQ(summary.schemas, r.schemas);
  EXPECT_EQ(summary.channels, r.channels);

  // One chunk index per chunk, pointing at the chunk and its message indexes.
  const Bytes file = read_file(path);
  ASSERT_EQ(summary.chunk_indexes.size(), contents.chunks.size());
  for (std::size_t i = 0; i < contents.chunks.size(); ++i) {
    const McapChunkIndex& index = summary.chunk_indexes[i];
    const McapChunkInfo& chunk = contents.chunks[i];
    EXPECT_EQ(index.chunk_start_offset, chunk.offset);
    EXPECT_EQ(index.chunk_length, chunk.length);
    EXPECT_EQ(index.message_start_time_ns, chunk.message_start_time_ns);
    EXPECT_EQ(index.message_end_time_ns, chunk.message_end_time_ns);
    EXPECT_EQ(index.compression, "");
    EXPECT_EQ(index.uncompressed_size, chunk.uncompressed_size);
    EXPECT_EQ(opcode_at(file, index.chunk_start_offset), 0x06);
    ASSERT_FALSE(index.message_index_offsets.empty());
    std::uint64_t indexed_messages = 0;
    for (const auto& [channel_id, offset] : index.message_index_offsets) {
      EXPECT_EQ(opcode_at(file, offset), 0x07);
      EXPECT_EQ(read_le(file, offset + 9, 2), channel_id);
      indexed_messages += read_le(file, offset + 11, 4) / 16;
    }
    EXPECT_EQ(indexed_messages, chunk.message_count);
    // The message indexes follow the chunk directly.
    EXPECT_EQ(index.message_index_offsets.begin()->second, chunk.offset + chunk.length);
  }

  // Each summary offset covers exactly a run of records with its opcode.
  ASSERT_EQ(summary.summary_offsets.size(), 4U);  // schemas, channels, statistics, chunk indexes
  for (const McapSummaryOffset& group : summary.summary_offsets) {
    std::uint64_t offset = group.group_start;
    while (offset < group.group_start + group.group_length) {
      EXPECT_EQ(opcode_at(file, offset), static_cast<std::uint8_t>(group.group_opcode));
      offset += 9 + read_le(file, offset + 1, 8);
    }
    EXPECT_EQ(offset, group.group_start + group.group_length);
  }

  // The footer-first reader finds the same summary without scanning the data.
  const std::optional<McapSummary> direct = McapReader().read_summary(path);
  ASSERT_TRUE(direct.has_value());
  EXPECT_EQ(direct->statistics, summary.statistics);
  EXPECT_EQ(direct->chunk_indexes, summary.chunk_indexes);
  EXPECT_EQ(direct->channels, summary.channels);
  EXPECT_EQ(direct->schemas, summary.schemas);
}

TEST(Mcap, AnEmptyRecordingIsValid) {
  const TempDir dir;
  const fs::path path = dir.file("empty.mcap");
  { const McapWriter writer(path); }  // the destructor finishes the file
  const McapContents contents = McapReader().read_all(path);
  EXPECT_FALSE(contents.truncated());
  EXPECT_TRUE(contents.messages.empty());
  EXPECT_TRUE(contents.chunks.empty());
  ASSERT_TRUE(contents.summary.has_value());
  ASSERT_TRUE(contents.summary->statistics.has_value());
  EXPECT_EQ(contents.summary->statistics->message_count, 0U);
  EXPECT_EQ(contents.summary->statistics->message_start_time_ns, 0U);
}

TEST(Mcap, StreamingScanVisitsEveryMessageChunkByChunk) {
  const TempDir dir;
  const fs::path path = dir.file("stream.mcap");
  const Recording r = write_small_recording(path, 200);
  std::vector<std::string> events;
  std::size_t message_index = 0;
  McapVisitor visitor;
  visitor.on_schema = [&](const McapSchema& s) { events.push_back("schema " + s.name); };
  visitor.on_channel = [&](const McapChannel& c) { events.push_back("channel " + c.topic); };
  visitor.on_message = [&](const McapMessageView& m) {
    ASSERT_LT(message_index, r.messages.size());
    const McapMessage& expected = r.messages[message_index++];
    EXPECT_EQ(m.channel_id, expected.channel_id);
    EXPECT_EQ(m.log_time_ns, expected.log_time_ns);
    EXPECT_TRUE(std::equal(m.payload.begin(), m.payload.end(), expected.payload.begin(),
                           expected.payload.end()));
  };
  std::uint64_t messages_at_chunks = 0;
  visitor.on_chunk = [&](const McapChunkInfo& chunk) {
    messages_at_chunks += chunk.message_count;
    EXPECT_EQ(messages_at_chunks, message_index);  // after the chunk's own messages
    events.push_back("chunk");
  };
  const McapScanResult result = McapReader().scan(path, visitor);
  EXPECT_EQ(message_index, r.messages.size());
  EXPECT_EQ(result.message_count, r.messages.size());
  ASSERT_GE(events.size(), 4U);
  EXPECT_EQ(events[0], "schema ptg/Track");
  EXPECT_EQ(events[1], "schema ptg/Count");
  EXPECT_EQ(events[2], "channel /tracks");
  EXPECT_EQ(events[3], "channel /count");
  EXPECT_EQ(std::count(events.begin(), events.end(), "chunk"),
            static_cast<std::ptrdiff_t>(result.chunks.size()));
  // /log was added after 20 messages: it is reported between chunks, before its messages.
  const auto log = std::find(events.begin(), events.end(), "channel /log");
  ASSERT_NE(log, events.end());
  EXPECT_GT(std::count(events.begin(), log, "chunk"), 0);
}

// ----- Writer validation -------------------------------------------------------------------

TEST(McapWriter, RejectsUnknownIdsAndUseAfterClose) {
  const TempDir dir;
  const fs::path path = dir.file("validation.mcap");
  McapWriter writer(path);
  const std::uint16_t schema = writer.add_schema("s", "jsonschema", bytes_of("{}"));
  const std::uint16_t channel = writer.add_channel(schema, "/a", "json");
  EXPECT_THROW(writer.add_channel(7, "/b", "json"), std::invalid_argument);
  const Bytes payload = bytes_of("{}");
  EXPECT_THROW(writer.write(0, 1, 1, payload), std::invalid_argument);
  EXPECT_THROW(writer.write(channel + 1, 1, 1, payload), std::invalid_argument);
  writer.write(channel, 1, 1, payload);
  writer.close();
  EXPECT_FALSE(writer.is_open());
  EXPECT_THROW(writer.write(channel, 2, 2, payload), std::logic_error);
  EXPECT_THROW(writer.add_schema("t", "", {}), std::logic_error);
  EXPECT_THROW(writer.flush(), std::logic_error);
  EXPECT_NO_THROW(writer.close());  // a second close does nothing
  EXPECT_EQ(McapReader().read_all(path).messages.size(), 1U);
}

TEST(McapWriter, NamesThePathAndTheSystemErrorWhenItCannotOpen) {
  const TempDir dir;
  const fs::path path = dir.file("no_such_dir") / "x.mcap";
  try {
    const McapWriter writer(path);
    FAIL() << "opened " << path;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("No such file or directory"), std::string::npos)
        << error.what();
  }
}

// A second writer of a path being written is refused, in this process or another, before it
// touches the file: the first writer's data stays whole. Once the first closes, the path is free.
TEST(McapWriter, ASecondWriterOfThePathIsRefusedNamingTheHolder) {
  const TempDir dir;
  const fs::path path = dir.file("one.mcap");
  std::optional<McapWriter> first(std::in_place, path);
  const std::uint16_t channel = first->add_channel(0, "/a", "text");
  first->write(channel, 1, 1, bytes_of("kept"));
  first->flush();
  const auto written = fs::file_size(path);
  try {
    const McapWriter second(path);
    FAIL() << "a second writer opened " << path;
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what())
                  .find(path.string() + " is being written by another recorder (pid " +
                        std::to_string(getpid()) + ", this process"),
              0U)
        << error.what();
  }
  EXPECT_EQ(fs::file_size(path), written) << "the refused writer truncated the file";

  // Another process: a child holds the second path open for writing until told to stop.
  const fs::path other = dir.file("two.mcap");
  std::array<int, 2> ready{};
  std::array<int, 2> stop{};
  ASSERT_EQ(pipe(ready.data()), 0);
  ASSERT_EQ(pipe(stop.data()), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    {
      const McapWriter holder(other);
      char c = 1;
      static_cast<void>(write(ready[1], &c, 1));
      static_cast<void>(read(stop[0], &c, 1));
    }
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  try {
    const McapWriter second(other);
    ADD_FAILURE() << "a second writer opened " << other;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("(pid " + std::to_string(child) + ": "),
              std::string::npos)
        << error.what();
  }
  static_cast<void>(write(stop[1], &c, 1));
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  for (const int fd : {ready[0], ready[1], stop[0], stop[1]}) close(fd);

  first.reset();
  EXPECT_EQ(McapReader().read_all(path).messages.size(), 1U);
  EXPECT_NO_THROW(McapWriter{path}) << "the path stays locked after its writer closed";
  EXPECT_NO_THROW(McapWriter{other}) << "the path stays locked after its writer's process ended";
}

TEST(McapWriter, WithoutOverwriteAnExistingFileIsRefusedUntouched) {
  const TempDir dir;
  const fs::path path = dir.file("old.mcap");
  {
    McapWriter writer(path);
    writer.write(writer.add_channel(0, "/a", "text"), 1, 1, bytes_of("old"));
  }
  const auto size = fs::file_size(path);
  McapWriterOptions keep;
  keep.overwrite = false;
  EXPECT_THROW((McapWriter{path, keep}), std::runtime_error);
  EXPECT_EQ(fs::file_size(path), size);
  EXPECT_EQ(McapReader().read_all(path).messages.size(), 1U);
}

TEST(McapWriter, FlushMakesEveryMessageReadableBeforeClose) {
  const TempDir dir;
  const fs::path path = dir.file("flush.mcap");
  McapWriter writer(path);
  const std::uint16_t channel = writer.add_channel(0, "/a", "text");
  writer.write(channel, 5, 5, bytes_of("one"));
  writer.write(channel, 6, 6, bytes_of("two"));
  EXPECT_GT(writer.open_chunk_bytes(), 0U);
  {
    const McapContents before = McapReader().read_all(path);  // what a crash now would leave
    EXPECT_TRUE(before.truncated());
    EXPECT_TRUE(before.messages.empty());
    EXPECT_EQ(before.channels.size(), 1U);  // channels are flushed when added
  }
  writer.flush();
  EXPECT_EQ(writer.open_chunk_bytes(), 0U);
  const McapContents after = McapReader().read_all(path);
  EXPECT_TRUE(after.truncated());
  ASSERT_EQ(after.messages.size(), 2U);
  EXPECT_EQ(after.messages[1].payload, bytes_of("two"));
  EXPECT_EQ(after.truncated_at, writer.bytes_written());
}

// ----- Corruption, truncation, foreign files -----------------------------------------------

TEST(McapReader, DetectsAFlippedByteInAChunk) {
  const TempDir dir;
  const fs::path path = dir.file("crc.mcap");
  const Recording r = write_small_recording(path, 128);
  const McapContents clean = McapReader().read_all(path);
  ASSERT_GE(clean.chunks.size(), 3U);
  const McapChunkInfo chunk = clean.chunks[2];

  Bytes file = read_file(path);
  file[static_cast<std::size_t>(chunk.offset + chunk.length - 1)] ^= std::byte{0x01};
  write_file(path, file);

  const std::string error = error_of(path);
  EXPECT_NE(error.find("chunk CRC mismatch"), std::string::npos) << error;
  EXPECT_NE(error.find("offset " + std::to_string(chunk.offset)), std::string::npos) << error;
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;

  // Without verification the flipped byte comes through.
  const McapContents unchecked = McapReader(McapReadOptions{.verify_crcs = false}).read_all(path);
  EXPECT_EQ(unchecked.messages.size(), r.messages.size());
  EXPECT_NE(unchecked.messages, r.messages);
}

TEST(McapReader, DetectsDataSectionAndSummaryCorruption) {
  const TempDir dir;
  const fs::path path = dir.file("sections.mcap");
  static_cast<void>(write_small_recording(path, 128));
  const Bytes clean = read_file(path);
  const McapContents contents = McapReader().read_all(path);
  ASSERT_TRUE(contents.summary.has_value());

  // The Header has no CRC of its own; the data section CRC in DataEnd covers it.
  Bytes header_flipped = clean;
  header_flipped[8 + 9 + 4 + 4] ^= std::byte{0x20};  // first letter of the library name
  write_file(path, header_flipped);
  EXPECT_NE(error_of(path).find("data section CRC mismatch"), std::string::npos) << error_of(path);

  // A flipped message count in Statistics is caught by the summary CRC, in both readers.
  const auto statistics = std::find_if(
      contents.summary->summary_offsets.begin(), contents.summary->summary_offsets.end(),
      [](const McapSummaryOffset& g) { return g.group_opcode == McapOpcode::kStatistics; });
  ASSERT_NE(statistics, contents.summary->summary_offsets.end());
  Bytes stats_flipped = clean;
  stats_flipped[static_cast<std::size_t>(statistics->group_start) + 9] ^= std::byte{0x01};
  write_file(path, stats_flipped);
  EXPECT_NE(error_of(path).find("summary CRC mismatch"), std::string::npos) << error_of(path);
  EXPECT_THROW(static_cast<void>(McapReader().read_summary(path)), McapFormatError);
}

TEST(McapReader, EveryPrefixOfARecordingGivesTheMessagesOfItsCompleteChunks) {
  const TempDir dir;
  const fs::path full_path = dir.file("full.mcap");
  const fs::path cut_path = dir.file("cut.mcap");
  const Recording r = write_small_recording(full_path, 150);
  const Bytes full = read_file(full_path);
  const McapContents complete = McapReader().read_all(full_path);
  ASSERT_GT(complete.chunks.size(), 4U);

  for (std::size_t length = 0; length <= full.size(); ++length) {
    SCOPED_TRACE("prefix of " + std::to_string(length) + " of " + std::to_string(full.size()));
    write_file(cut_path, std::span(full).first(length));
    const McapContents cut = McapReader().read_all(cut_path);  // must not throw

    std::uint64_t expected_messages = 0;
    std::uint64_t end_of_last_chunk = 0;
    std::size_t expected_chunks = 0;
    for (const McapChunkInfo& chunk : complete.chunks) {
      if (chunk.offset + chunk.length > length) break;
      expected_messages += chunk.message_count;
      end_of_last_chunk = chunk.offset + chunk.length;
      ++expected_chunks;
    }
    ASSERT_EQ(cut.messages.size(), expected_messages);
    ASSERT_TRUE(std::equal(cut.messages.begin(), cut.messages.end(), r.messages.begin()));
    ASSERT_EQ(cut.chunks.size(), expected_chunks);
    ASSERT_LE(cut.schemas.size(), r.schemas.size());
    ASSERT_TRUE(std::equal(cut.schemas.begin(), cut.schemas.end(), r.schemas.begin()));
    ASSERT_TRUE(std::equal(cut.channels.begin(), cut.channels.end(), r.channels.begin()));
    if (length == full.size()) {
      EXPECT_FALSE(cut.truncated());
      EXPECT_TRUE(cut.summary.has_value());
    } else {
      ASSERT_TRUE(cut.truncated());
      ASSERT_LE(*cut.truncated_at, length);
      ASSERT_GE(*cut.truncated_at, end_of_last_chunk);
      ASSERT_FALSE(cut.truncation_reason.empty());
      ASSERT_FALSE(cut.summary.has_value());
      ASSERT_FALSE(McapReader().read_summary(cut_path).has_value());
    }
  }
}

TEST(McapReader, AZeroFilledTailEndsTheRecordingLikeATruncation) {
  const TempDir dir;
  const fs::path path = dir.file("zero_tail.mcap");
  const Recording r = write_small_recording(path, 150);
  const McapContents complete = McapReader().read_all(path);
  const McapChunkInfo& third = complete.chunks[2];
  Bytes file = read_file(path);
  file.resize(static_cast<std::size_t>(third.offset + third.length));
  file.resize(file.size() + 4096, std::byte{0});  // what a crashed file system may leave
  write_file(path, file);
  const McapContents cut = McapReader().read_all(path);
  ASSERT_TRUE(cut.truncated());
  EXPECT_EQ(cut.chunks.size(), 3U);
  EXPECT_EQ(*cut.truncated_at, third.offset + third.length);
  const auto expected =
      complete.chunks[0].message_count + complete.chunks[1].message_count + third.message_count;
  EXPECT_EQ(cut.messages.size(), expected);
}

TEST(McapReader, ACutThroughALargeChunkKeepsTheChunksBeforeIt) {
  const TempDir dir;
  const fs::path path = dir.file("large_cut.mcap");
  {
    McapWriter writer(path, chunked(1024));
    const std::uint16_t channel = writer.add_channel(0, "/big", "x-raw");
    writer.write(channel, 1, 1, pattern(2000, 1));
    writer.write(channel, 2, 2, pattern(std::size_t{2} << 20U, 2));
    writer.write(channel, 3, 3, pattern(10, 3));
  }
  Bytes file = read_file(path);
  file.resize(file.size() / 2);  // inside the 2 MiB chunk
  write_file(path, file);
  const McapContents cut = McapReader().read_all(path);
  ASSERT_TRUE(cut.truncated());
  ASSERT_EQ(cut.messages.size(), 1U);
  EXPECT_EQ(cut.messages[0].payload, pattern(2000, 1));
  EXPECT_NE(cut.truncation_reason.find("Chunk"), std::string::npos) << cut.truncation_reason;
}

TEST(McapReader, RejectsAFileThatIsNotMcap) {
  const TempDir dir;
  const fs::path path = dir.file("not.mcap");
  write_file(path, bytes_of("just some text, not a recording\n"));
  EXPECT_EQ(error_of(path), path.string() + ": not an MCAP file (bad magic)");
  EXPECT_THROW(static_cast<void>(McapReader().read_summary(path)), McapFormatError);
  write_file(path, bytes_of("\x89MCX"));  // shorter than the magic, and different
  EXPECT_EQ(error_of(path), path.string() + ": not an MCAP file (bad magic)");
}

TEST(McapReader, NamesThePathOfAMissingFile) {
  const TempDir dir;
  const fs::path path = dir.file("missing.mcap");
  try {
    static_cast<void>(McapReader().read_all(path));
    FAIL() << "read " << path;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

TEST(McapReader, SkipsUnknownOpcodesInsideAndOutsideChunks) {
  const TempDir dir;
  const fs::path path = dir.file("extensions.mcap");
  Bytes chunk_records = RecordBuilder{}.str("inside a chunk").record(0x80);
  append(chunk_records, message_record(9, 2, 200, 200, "chunked"));
  append(chunk_records, RecordBuilder{}.record(0xFE));  // an empty extension record
  const std::vector<Bytes> records = {
      RecordBuilder{}.str("application extension").u64(42).record(0x80),
      RecordBuilder{}.u16(4).str("S").str("jsonschema").str("{}").record(0x03),
      RecordBuilder{}.u16(9).u16(4).str("/ext").str("json").u32(0).record(0x04),
      RecordBuilder{}.record(0xFF),
      message_record(9, 1, 100, 100, "outside"),
      // An attachment: known to the spec, of no use to a replay, skipped.
      RecordBuilder{}
          .u64(1)
          .u64(1)
          .str("a.txt")
          .str("text/plain")
          .u64(3)
          .raw(bytes_of("abc"))
          .u32(0)
          .record(0x09),
      // A record type from a future spec version, whose content looks like a record prefix.
      RecordBuilder{}.u8(0x05).u64(3).record(0x7A),
      chunk_record(chunk_records, "", crc32(chunk_records)),
  };
  write_file(path, hand_written_file(records));

  const McapContents contents = McapReader().read_all(path);
  EXPECT_FALSE(contents.truncated()) << contents.truncation_reason;
  EXPECT_EQ(contents.profile, "x-test");
  EXPECT_EQ(contents.library, "hand");
  EXPECT_FALSE(contents.summary.has_value());  // the footer says there is none
  ASSERT_EQ(contents.schemas.size(), 1U);
  EXPECT_EQ(contents.schemas[0].id, 4U);
  ASSERT_EQ(contents.channels.size(), 1U);
  EXPECT_EQ(contents.channels[0].topic, "/ext");
  ASSERT_EQ(contents.messages.size(), 2U);
  EXPECT_EQ(contents.messages[0], (McapMessage{9, 1, 100, 100, bytes_of("outside")}));
  EXPECT_EQ(contents.messages[1], (McapMessage{9, 2, 200, 200, bytes_of("chunked")}));
  EXPECT_EQ(contents.chunks.size(), 1U);
}

TEST(McapReader, RejectsAMessageOnAChannelNotDefinedBeforeIt) {
  const TempDir dir;
  const fs::path path = dir.file("unknown_channel.mcap");
  const Bytes chunk_records = message_record(3, 0, 1, 1, "orphan");
  const std::vector<Bytes> records = {
      RecordBuilder{}.u16(1).u16(0).str("/a").str("json").u32(0).record(0x04),
      chunk_record(chunk_records, "", crc32(chunk_records)),
  };
  write_file(path, hand_written_file(records));
  const std::string error = error_of(path);
  EXPECT_NE(error.find("channel 3"), std::string::npos) << error;
  EXPECT_NE(error.find("Message record at offset"), std::string::npos) << error;
}

TEST(McapReader, RefusesCompressedChunksNamingTheCompression) {
  const TempDir dir;
  const fs::path path = dir.file("zstd.mcap");
  const std::vector<Bytes> records = {
      RecordBuilder{}.u16(1).u16(0).str("/a").str("json").u32(0).record(0x04),
      chunk_record(bytes_of("not really zstd"), "zstd", 0),
  };
  write_file(path, hand_written_file(records));
  const std::string error = error_of(path);
  EXPECT_NE(error.find("\"zstd\""), std::string::npos) << error;
  EXPECT_NE(error.find("uncompressed"), std::string::npos) << error;
}

TEST(McapReader, RejectsConflictingChannelDefinitions) {
  const TempDir dir;
  const fs::path path = dir.file("conflict.mcap");
  const std::vector<Bytes> records = {
      RecordBuilder{}.u16(1).u16(0).str("/a").str("json").u32(0).record(0x04),
      RecordBuilder{}.u16(1).u16(0).str("/b").str("json").u32(0).record(0x04),
  };
  write_file(path, hand_written_file(records));
  EXPECT_NE(error_of(path).find("defined differently"), std::string::npos) << error_of(path);
}

// ----- Cursor ------------------------------------------------------------------------------

// Every message the cursor hands out until next() returns nullopt.
std::vector<McapMessage> play(McapCursor& cursor) {
  std::vector<McapMessage> messages;
  while (std::optional<McapMessage> message = cursor.next()) {
    messages.push_back(std::move(*message));
  }
  return messages;
}

// The messages before next() throws, and what it threw ("(no error)" when it reached the end).
std::pair<std::vector<McapMessage>, std::string> play_to_error(McapCursor& cursor) {
  std::vector<McapMessage> messages;
  try {
    while (std::optional<McapMessage> message = cursor.next()) {
      messages.push_back(std::move(*message));
    }
  } catch (const McapFormatError& error) {
    return {std::move(messages), error.what()};
  }
  return {std::move(messages), "(no error)"};
}

template <typename Record>
std::map<std::uint16_t, Record> by_id(const std::vector<Record>& records) {
  std::map<std::uint16_t, Record> map;
  for (const Record& record : records) map.emplace(record.id, record);
  return map;
}

// A message the cursor returned has its channel, and the channel's schema, in the cursor.
::testing::AssertionResult definitions_known(const McapCursor& cursor, const McapMessage& message) {
  const auto channel = cursor.channels().find(message.channel_id);
  if (channel == cursor.channels().end()) {
    return ::testing::AssertionFailure() << "channel " << message.channel_id << " unknown";
  }
  if (channel->second.schema_id != 0 && !cursor.schemas().contains(channel->second.schema_id)) {
    return ::testing::AssertionFailure() << "schema " << channel->second.schema_id << " unknown";
  }
  return ::testing::AssertionSuccess();
}

TEST(McapCursor, YieldsTheMessagesOfReadAllInFileOrder) {
  const TempDir dir;
  const fs::path path = dir.file("cursor.mcap");
  const Recording r = write_small_recording(path, 128);
  const McapContents contents = McapReader().read_all(path);
  ASSERT_GT(contents.chunks.size(), 5U);
  ASSERT_EQ(contents.channels.size(), 3U);

  McapCursor cursor(path);
  std::vector<McapMessage> messages;
  while (std::optional<McapMessage> message = cursor.next()) {
    ASSERT_TRUE(definitions_known(cursor, *message)) << "message " << messages.size();
    messages.push_back(std::move(*message));
  }
  EXPECT_EQ(messages, contents.messages);  // same order, same bytes
  EXPECT_EQ(messages, r.messages);
  EXPECT_FALSE(cursor.truncated());
  EXPECT_EQ(cursor.truncated_at(), std::nullopt);
  EXPECT_EQ(cursor.truncation_reason(), "");
  EXPECT_EQ(cursor.schemas(), by_id(contents.schemas));
  EXPECT_EQ(cursor.channels(), by_id(contents.channels));
  // The end stays the end.
  EXPECT_EQ(cursor.next(), std::nullopt);
  EXPECT_EQ(cursor.next(), std::nullopt);

  // Messages outside chunks, payloads of megabytes and an empty one come through too.
  const fs::path mixed_path = dir.file("mixed.mcap");
  const std::vector<Bytes> records = {
      RecordBuilder{}.u16(1).u16(0).str("/loose").str("text").u32(0).record(0x04),
      message_record(1, 0, 5, 5, "outside a chunk"),
      message_record(1, 1, 6, 6, ""),
  };
  write_file(mixed_path, hand_written_file(records));
  McapCursor mixed(mixed_path);
  EXPECT_EQ(play(mixed), McapReader().read_all(mixed_path).messages);
}

TEST(McapCursor, MovesWithoutLosingItsPlace) {
  const TempDir dir;
  const fs::path path = dir.file("move.mcap");
  const Recording r = write_small_recording(path, 128);
  McapCursor first(path);
  ASSERT_EQ(first.next(), r.messages[0]);
  McapCursor second = std::move(first);
  EXPECT_EQ(second.next(), r.messages[1]);
  first = std::move(second);  // a moved-from cursor can be assigned to
  EXPECT_EQ(first.next(), r.messages[2]);
}

TEST(McapCursor, RewindReplaysTheSameSequence) {
  const TempDir dir;
  const fs::path path = dir.file("rewind.mcap");
  const Recording r = write_small_recording(path, 128);
  McapCursor cursor(path);
  const std::vector<McapMessage> first = play(cursor);
  ASSERT_EQ(first, r.messages);

  cursor.rewind();  // at the end
  EXPECT_EQ(play(cursor), first);

  cursor.rewind();  // part-way through a chunk
  for (std::size_t i = 0; i < 7; ++i) ASSERT_EQ(cursor.next(), first[i]);
  cursor.rewind();
  EXPECT_EQ(play(cursor), first);
  EXPECT_EQ(cursor.channels(), by_id(r.channels));  // kept across passes, not doubled
  EXPECT_FALSE(cursor.truncated());
}

TEST(McapCursor, EveryPrefixGivesWhatReadAllGivesAndReportsTheTruncation) {
  const TempDir dir;
  const fs::path full_path = dir.file("full.mcap");
  const fs::path cut_path = dir.file("cut.mcap");
  static_cast<void>(write_small_recording(full_path, 150));
  const Bytes full = read_file(full_path);
  ASSERT_GT(McapReader().read_all(full_path).chunks.size(), 4U);

  for (std::size_t length = 0; length <= full.size(); ++length) {
    SCOPED_TRACE("prefix of " + std::to_string(length) + " of " + std::to_string(full.size()));
    write_file(cut_path, std::span(full).first(length));
    const McapContents expected = McapReader().read_all(cut_path);

    McapCursor cursor(cut_path);  // must not throw
    std::vector<McapMessage> messages;
    while (std::optional<McapMessage> message = cursor.next()) {
      ASSERT_TRUE(definitions_known(cursor, *message));
      messages.push_back(std::move(*message));
    }
    ASSERT_EQ(messages, expected.messages);
    ASSERT_EQ(cursor.truncated(), expected.truncated());
    ASSERT_EQ(cursor.truncated_at(), expected.truncated_at);
    ASSERT_EQ(cursor.truncation_reason(), expected.truncation_reason);
    ASSERT_EQ(cursor.summary().has_value(), length == full.size());
    ASSERT_EQ(cursor.next(), std::nullopt);
    if (length % 61 == 0) {  // a sample, to keep the test fast: a cut file rewinds as well
      cursor.rewind();
      ASSERT_EQ(play(cursor), expected.messages);
      ASSERT_EQ(cursor.truncated_at(), expected.truncated_at);
    }
  }
}

TEST(McapCursor, HoldsOneChunkAtATimeForFiftyMessagesOfOneMib) {
  constexpr std::size_t kMib = std::size_t{1} << 20U;
  constexpr std::size_t kMessages = 50;
  const TempDir dir;
  const fs::path path = dir.file("large.mcap");
  // Each chunk a little larger than the one before: the case where a growing std::vector would
  // come to reserve twice the largest chunk.
  const auto payload_size = [](std::size_t i) { return kMib + 16 * i; };
  {
    McapWriter writer(path, chunked(kMib));
    const std::uint16_t channel = writer.add_channel(0, "/camera", "x-raw");
    for (std::size_t i = 0; i < kMessages; ++i) {
      writer.write(channel, i, i, pattern(payload_size(i), static_cast<std::uint32_t>(i)));
    }
    writer.close();
    ASSERT_EQ(writer.chunks_written(), kMessages);  // each message fills its chunk
  }

  McapCursor cursor(path);
  ASSERT_TRUE(cursor.summary().has_value());
  std::uint64_t largest_chunk = 0;
  for (const McapChunkIndex& index : cursor.summary()->chunk_indexes) {
    largest_chunk = std::max(largest_chunk, index.chunk_length);
  }
  std::size_t count = 0;
  while (const std::optional<McapMessage> message = cursor.next()) {
    ASSERT_EQ(message->log_time_ns, count);
    ASSERT_EQ(message->payload, pattern(payload_size(count), static_cast<std::uint32_t>(count)));
    ++count;
  }
  EXPECT_EQ(count, kMessages);
  EXPECT_FALSE(cursor.truncated());
  // The buffer measured is the chunk's: at least one message, never more than one chunk (and
  // so far below the 50 MiB of the file, and below the brief's bound of two chunks).
  EXPECT_GE(cursor.largest_buffer_bytes(), kMib);
  EXPECT_LE(cursor.largest_buffer_bytes(), largest_chunk);
  EXPECT_LE(cursor.largest_buffer_bytes(), 2 * kMib);

  cursor.rewind();
  for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(cursor.next().has_value());
  EXPECT_LE(cursor.largest_buffer_bytes(), largest_chunk);
}

TEST(McapCursor, KnowsSchemasAndChannelsBeforeTheFirstMessageFromTheSummary) {
  const TempDir dir;
  const fs::path path = dir.file("summary.mcap");
  const Recording r = write_small_recording(path, 128);
  const McapCursor cursor(path);
  // /log was added after 20 messages, yet is listed before the first.
  EXPECT_EQ(cursor.schemas(), by_id(r.schemas));
  EXPECT_EQ(cursor.channels(), by_id(r.channels));
  ASSERT_TRUE(cursor.summary().has_value());
  ASSERT_TRUE(cursor.summary()->statistics.has_value());
  EXPECT_EQ(cursor.summary()->statistics->message_count, r.messages.size());
  EXPECT_FALSE(cursor.truncated());

  // A recording cut by a crash has no summary: its definitions are learned as they are passed.
  const fs::path cut_path = dir.file("cut.mcap");
  const Bytes full = read_file(path);
  write_file(cut_path, std::span(full).first(full.size() / 2));
  McapCursor cut(cut_path);
  EXPECT_FALSE(cut.summary().has_value());
  EXPECT_TRUE(cut.channels().empty());  // at open the cursor has read only the magic
  EXPECT_EQ(cut.next(), r.messages[0]);
  // /tracks and /count precede the first chunk; /log comes after message 20.
  EXPECT_EQ(cut.channels().size(), 2U);
  EXPECT_EQ(cut.schemas(), by_id(r.schemas));
}

TEST(McapCursor, LearnsDefinitionsInsideChunksAndSkipsUnknownOpcodes) {
  const TempDir dir;
  const fs::path path = dir.file("inside.mcap");
  Bytes chunk_records = RecordBuilder{}.u16(4).str("S").str("jsonschema").str("{}").record(0x03);
  append(chunk_records, RecordBuilder{}.str("inside a chunk").record(0x80));
  append(chunk_records, RecordBuilder{}.u16(9).u16(4).str("/in").str("json").u32(0).record(0x04));
  append(chunk_records, message_record(9, 0, 200, 200, "first"));
  append(chunk_records,
         RecordBuilder{}.u16(10).u16(0).str("/late").str("text").u32(0).record(0x04));
  append(chunk_records, message_record(10, 0, 201, 201, "second"));
  const std::vector<Bytes> records = {
      RecordBuilder{}.str("application extension").u64(42).record(0x80),
      RecordBuilder{}.u8(0x05).u64(3).record(0x7A),  // a future opcode whose content looks framed
      chunk_record(chunk_records, "", crc32(chunk_records)),
      RecordBuilder{}.record(0xFF),
  };
  write_file(path, hand_written_file(records));
  const McapContents contents = McapReader().read_all(path);
  ASSERT_EQ(contents.messages.size(), 2U);

  McapCursor cursor(path);
  EXPECT_TRUE(cursor.channels().empty());  // no summary: nothing is known before the chunk
  EXPECT_TRUE(cursor.schemas().empty());
  const std::optional<McapMessage> first = cursor.next();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, contents.messages[0]);
  EXPECT_EQ(cursor.schemas(), by_id(contents.schemas));
  ASSERT_EQ(cursor.channels().size(), 1U);  // /late is defined after the first message
  EXPECT_EQ(cursor.channels().at(9).topic, "/in");
  EXPECT_EQ(cursor.next(), contents.messages[1]);
  EXPECT_EQ(cursor.channels(), by_id(contents.channels));
  EXPECT_EQ(cursor.next(), std::nullopt);
  EXPECT_FALSE(cursor.truncated());
}

TEST(McapCursor, ReportsTheErrorsReadAllReports) {
  const TempDir dir;

  const fs::path missing = dir.file("missing.mcap");
  try {
    const McapCursor cursor(missing);
    FAIL() << "opened " << missing;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos) << error.what();
  }

  const fs::path foreign = dir.file("not.mcap");
  write_file(foreign, bytes_of("just some text, not a recording\n"));
  try {
    const McapCursor cursor(foreign);
    FAIL() << "opened " << foreign;
  } catch (const McapFormatError& error) {
    EXPECT_EQ(error.what(), error_of(foreign));
  }

  // A message on a channel not defined before it.
  const fs::path orphan = dir.file("orphan.mcap");
  const Bytes orphan_records = message_record(3, 0, 1, 1, "orphan");
  write_file(orphan, hand_written_file({
                         RecordBuilder{}.u16(1).u16(0).str("/a").str("json").u32(0).record(0x04),
                         chunk_record(orphan_records, "", crc32(orphan_records)),
                     }));
  McapCursor orphan_cursor(orphan);
  EXPECT_EQ(play_to_error(orphan_cursor).second, error_of(orphan));

  // A flipped byte in the third chunk: the messages before it, then the error, which stays.
  const fs::path flipped = dir.file("flipped.mcap");
  const Recording r = write_small_recording(flipped, 128);
  const McapContents clean = McapReader().read_all(flipped);
  const McapChunkInfo third = clean.chunks[2];
  Bytes file = read_file(flipped);
  file[static_cast<std::size_t>(third.offset + third.length - 1)] ^= std::byte{0x01};
  write_file(flipped, file);
  const std::string expected_error = error_of(flipped);
  ASSERT_NE(expected_error.find("chunk CRC mismatch"), std::string::npos) << expected_error;
  const std::vector<McapMessage> before(
      r.messages.begin(),
      r.messages.begin() + static_cast<std::ptrdiff_t>(clean.chunks[0].message_count +
                                                       clean.chunks[1].message_count));
  McapCursor cursor(flipped);
  const auto [messages, error] = play_to_error(cursor);
  EXPECT_EQ(messages, before);  // none from the corrupt chunk
  EXPECT_EQ(error, expected_error);
  EXPECT_THROW(static_cast<void>(cursor.next()), McapFormatError);  // not skipped past
  cursor.rewind();
  EXPECT_EQ(play_to_error(cursor), std::make_pair(before, expected_error));
  // Without verification it plays through, like read_all.
  McapCursor unchecked(flipped, McapReadOptions{.verify_crcs = false});
  EXPECT_EQ(play(unchecked).size(), r.messages.size());

  // A damaged summary is not used up front, and is reported where read_all reports it: at the
  // Footer, after every message.
  const fs::path damaged = dir.file("damaged_summary.mcap");
  static_cast<void>(write_small_recording(damaged, 128));
  const McapContents intact = McapReader().read_all(damaged);
  Bytes damaged_file = read_file(damaged);
  ASSERT_TRUE(intact.summary.has_value());
  const auto statistics = std::find_if(
      intact.summary->summary_offsets.begin(), intact.summary->summary_offsets.end(),
      [](const McapSummaryOffset& g) { return g.group_opcode == McapOpcode::kStatistics; });
  ASSERT_NE(statistics, intact.summary->summary_offsets.end());
  damaged_file[static_cast<std::size_t>(statistics->group_start) + 9] ^= std::byte{0x01};
  write_file(damaged, damaged_file);
  McapCursor damaged_cursor(damaged);
  EXPECT_FALSE(damaged_cursor.summary().has_value());
  EXPECT_TRUE(damaged_cursor.channels().empty());
  const auto [damaged_messages, damaged_error] = play_to_error(damaged_cursor);
  EXPECT_EQ(damaged_messages, intact.messages);
  EXPECT_EQ(damaged_error, error_of(damaged));
  EXPECT_NE(damaged_error.find("summary CRC mismatch"), std::string::npos) << damaged_error;
}

}  // namespace
}  // namespace ptg::record
