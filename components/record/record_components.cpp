// The recorder and the player. The recorder: any topics of the graph into one MCAP file, each
// message as its CDR bytes (what DDS carries) with the catalog's OMG IDL as schema, so that
// standard robotics viewers open it. It runs on the host that produces the data: images are written
// where they are made.
#include <cctype>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "components/record/ports.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/plain.h"
#include "idl/fastdds/sensors.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/schema.hpp"
#include "idl/msgs/serialize.hpp"
#include "idl/reflect.hpp"

namespace ptg::component {
namespace {

// The recorder's input and the player's output for message type T: one per catalog topic type,
// named after the type (record::port_name), the name made once per type.
template <class T>
std::string_view port_name_of() {
  static const std::string name = record::port_name(port_type_name<T>());
  return name;
}
template <class T>
In<T> recorded_input() {
  return In<T>{port_name_of<T>()};
}
template <class T>
Out<T> played_output() {
  return Out<T>{port_name_of<T>()};
}

struct RecorderParams {
  std::string file;
  bool overwrite = false;
  bool numbered = false;
  std::int64_t chunk_kib = 1024;
  double flush_s = 1.0;
};

const ParamTable<RecorderParams>& recorder_params() {
  using P = RecorderParams;
  static const auto table =
      ParamTable<P>()
          .required("file", &P::file, "", "the .mcap file to write (its folder is created)")
          .writes_file()
          .flag("overwrite", &P::overwrite, "replace an existing file (default: refuse to start)")
          .flag("numbered", &P::numbered,
                "keep an existing file and write the first free FILE.N.mcap (N = 1, 2, ...)")
          .param("chunk_kib", &P::chunk_kib, "KiB", {16, 1048576},
                 "chunk size: a crash loses at most the open chunk")
          .param("flush_s", &P::flush_s, "s", {0.01, 3600},
                 "the open chunk is written out at least this often, whatever its size");
  return table;
}

class Recorder final : public Component {
 public:
  explicit Recorder(Setup& setup) : Recorder(setup, recorder_params().from(setup.params())) {}
  Recorder(Setup& setup, const RecorderParams& p)
      : file_(chosen_file(p)),
        writer_(std::make_unique<record::McapWriter>(
            file_, record::McapWriterOptions{static_cast<std::size_t>(p.chunk_kib) * 1024, "",
                                             "ptgraph", p.overwrite})) {
    flush_ns_ = static_cast<std::int64_t>(p.flush_s * 1e9);
    register_all(setup, static_cast<msgs::reflect::TopicTypes*>(nullptr));
  }

  void stop(Context& ctx) override {
    writer_->close();
    ctx.log(LogLevel::kInfo, "recorded " + std::to_string(writer_->messages_written()) +
                                 " messages on " + std::to_string(channels_) + " topics to " +
                                 file_.string() + " (" +
                                 std::to_string(writer_->bytes_written() / 1000000) + " MB)" +
                                 (failed_ > 0 ? ", " + std::to_string(failed_) + " lost" : ""));
  }

 private:
  // The file to write, its folder made. Numbered: the first of FILE, STEM.1.EXT, STEM.2.EXT, ...
  // that does not exist, so that a host restarted by its supervisor keeps what it recorded.
  static std::filesystem::path chosen_file(const RecorderParams& p) {
    if (p.overwrite && p.numbered) {
      throw std::invalid_argument(
          "params overwrite and numbered exclude each other: replace the file, or keep it and "
          "write the next number");
    }
    std::filesystem::path file(p.file);
    std::error_code ec;
    if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path(), ec);
    if (!p.numbered) return file;
    auto candidate = file;
    for (int n = 1; std::filesystem::exists(candidate, ec); ++n) {
      candidate = file;
      candidate.replace_filename(file.stem().string() + "." + std::to_string(n) +
                                 file.extension().string());
    }
    return candidate;
  }

  template <class... T>
  void register_all(Setup& setup, std::tuple<T...>* /*types*/) {
    (register_port<T>(setup), ...);
  }

  template <class T>
  void register_port(Setup& setup) {
    const std::string type(port_type_name<T>());
    const auto port = recorded_input<T>();
    const auto topic = setup.input_topic(port.name);
    if (topic.empty()) return;
    const auto& schema = msgs::catalog_idl_schema();
    const auto schema_id =
        writer_->add_schema(msgs::schema_name(type), "omgidl",
                            std::as_bytes(std::span<const char>(schema.data(), schema.size())));
    const auto channel = writer_->add_channel(
        schema_id, topic, "cdr", {{"ptgraph.type", type}, {"ptgraph.recorder", setup.name()}});
    ++channels_;
    setup.on(port, [this, channel](const T& m, Context& ctx) {
      try {
        const auto bytes = msgs::serialize(m);
        const auto now = ctx.now_ns();
        writer_->write(channel, static_cast<std::uint64_t>(now),
                       static_cast<std::uint64_t>(m.header().stamp_ns()), bytes);
        // Light topics fill a chunk slowly: it is written out at least every flush_s, so that a
        // crash loses no more than that.
        if (now - last_flush_ns_ >= flush_ns_) {
          writer_->flush();
          last_flush_ns_ = now;
        }
      } catch (const std::exception& e) {
        // A full disk must not stop the graph: counted, and said once.
        if (failed_++ == 0) ctx.log(LogLevel::kError, "cannot record: " + std::string(e.what()));
      }
    });
  }

  std::filesystem::path file_;
  std::unique_ptr<record::McapWriter> writer_;
  std::size_t channels_ = 0;
  std::uint64_t failed_ = 0;
  std::int64_t flush_ns_ = 1'000'000'000;
  std::int64_t last_flush_ns_ = 0;
};

template <class... T>
void add_inputs(Contract& c, std::tuple<T...>* /*types*/) {
  (c.optional_input(recorded_input<T>(), "recorded as its topic"), ...);
}

Contract sink_record() {
  Contract c("sink.record", "records topics into an MCAP file (CDR payloads, OMG IDL schemas)");
  add_inputs(c, static_cast<msgs::reflect::TopicTypes*>(nullptr));
  return c.params(recorder_params()).implementation<Recorder>();
}

struct PlayerParams {
  std::string file;
  std::string topics;
  double speed = 1.0;
  bool loop = false;
  bool restamp = true;
  double rate_hz = 500.0;
};

const ParamTable<PlayerParams>& player_params() {
  using P = PlayerParams;
  static const auto table =
      ParamTable<P>()
          .required("file", &P::file, "", "the .mcap file to play")
          .reads_file()
          .text("topics", &P::topics, {},
                "recorded topics to play, comma-separated; empty: every topic with a connected "
                "output of its type")
          .param("speed", &P::speed, "", {0.01, 100}, "playback speed against the graph clock")
          .flag("loop", &P::loop, "start over at the end")
          .flag("restamp", &P::restamp,
                "shift stamps so that the first message is stamped now (false: as recorded)")
          .param("rate_hz", &P::rate_hz, "Hz", {1, 10000}, "how often due messages are sent");
  return table;
}

// The player: a recording's messages on the graph's topics, at the pace they were recorded
// (or `speed` times faster, on the graph clock), each on the output of its type.
class Player final : public Component {
 public:
  explicit Player(Setup& setup) : Player(setup, player_params().from(setup.params())) {}
  Player(Setup& setup, const PlayerParams& p)
      : cursor_(p.file), speed_(p.speed), loop_(p.loop), restamp_(p.restamp) {
    const auto& wanted = p.topics;
    for (std::size_t at = 0; at < wanted.size();) {
      const auto comma = std::min(wanted.find(',', at), wanted.size());
      if (comma > at) topics_.insert(wanted.substr(at, comma - at));
      at = comma + 1;
    }
    collect_outputs(setup, static_cast<msgs::reflect::TopicTypes*>(nullptr));
    setup.every(period_of(p.rate_hz), [this](TimeNs at, Context& ctx) { tick(at, ctx); });
  }

 private:
  // How stamps map onto the graph clock: the recording's start onto the playback's, at `speed`.
  struct Restamp {
    bool enabled = true;
    std::int64_t graph_start = 0;
    std::int64_t log_start = 0;
    double speed = 1;
    std::int64_t operator()(std::int64_t stamp) const {
      if (!enabled) return stamp;
      return graph_start +
             static_cast<std::int64_t>(static_cast<double>(stamp - log_start) / speed);
    }
  };
  using Emitter = std::function<void(std::span<const std::byte>, const Restamp&, Context&)>;

  template <class... T>
  void collect_outputs(Setup& setup, std::tuple<T...>* /*types*/) {
    (add_output<T>(setup), ...);
  }
  template <class T>
  void add_output(Setup& setup) {
    const std::string type(port_type_name<T>());
    const auto port = played_output<T>();
    if (setup.output_topic(port.name).empty()) return;
    emitters_[msgs::schema_name(type)] = {
        std::string(port.name),
        [port](std::span<const std::byte> bytes, const Restamp& restamp, Context& ctx) {
          auto m = std::make_shared<T>();
          msgs::deserialize(bytes, *m);
          m->header().stamp_ns(restamp(m->header().stamp_ns()));
          // As recorded: source and sequence stay the writer's.
          ctx.emit_shared(port, Shared<T>(std::move(m)));
        }};
  }

  // Which output a channel plays on, or nullptr to skip it; decided when first seen.
  const Emitter* route(std::uint16_t channel_id, Context& ctx) {
    if (const auto it = routes_.find(channel_id); it != routes_.end()) return it->second;
    const Emitter* emitter = nullptr;
    const auto& channel = cursor_.channels().at(channel_id);
    const auto schema = cursor_.schemas().find(channel.schema_id);
    if (!topics_.empty() && topics_.count(channel.topic) == 0) {
      // not selected
    } else if (schema == cursor_.schemas().end() || channel.message_encoding != "cdr") {
      ctx.log(LogLevel::kWarning,
              "skipping topic " + channel.topic + ": not a ptgraph CDR channel");
    } else if (const auto e = emitters_.find(schema->second.name); e == emitters_.end()) {
      ctx.log(LogLevel::kWarning, "skipping topic " + channel.topic + " (" + schema->second.name +
                                      "): no connected output of that type");
    } else if (const auto taken = port_topic_.find(e->second.first);
               taken != port_topic_.end() && taken->second != channel.topic) {
      throw std::runtime_error("topics " + taken->second + " and " + channel.topic +
                               " both play on output " + e->second.first +
                               ": choose one with the topics param (one player per topic)");
    } else {
      port_topic_[e->second.first] = channel.topic;
      emitter = &e->second.second;
      ctx.log(LogLevel::kInfo, "playing " + channel.topic + " on " + e->second.first);
    }
    routes_[channel_id] = emitter;
    return emitter;
  }

  void tick(TimeNs at, Context& ctx) {
    while (true) {
      if (!pending_) pending_ = cursor_.next();
      if (!pending_) {
        if (!loop_ || played_ == 0) {
          if (!finished_) {
            ctx.log(
                cursor_.truncated() ? LogLevel::kWarning : LogLevel::kInfo,
                "played " + std::to_string(played_) + " messages" +
                    (cursor_.truncated() ? "; the recording is cut: " + cursor_.truncation_reason()
                                         : std::string()) +
                    (malformed_ > 0 ? ", " + std::to_string(malformed_) + " malformed skipped"
                                    : ""));
          }
          finished_ = true;
          return;
        }
        cursor_.rewind();
        base_.reset();
        continue;
      }
      const auto log_time = static_cast<std::int64_t>(pending_->log_time_ns);
      if (!base_) base_ = std::pair{at, log_time};
      const auto due = base_->first + static_cast<std::int64_t>(
                                          static_cast<double>(log_time - base_->second) / speed_);
      if (due > at) return;
      if (const auto* emit = route(pending_->channel_id, ctx)) {
        try {
          (*emit)(pending_->payload, Restamp{restamp_, base_->first, base_->second, speed_}, ctx);
          ++played_;
        } catch (const msgs::MalformedMessage& e) {
          if (malformed_++ == 0)
            ctx.log(LogLevel::kError, std::string("malformed message skipped: ") + e.what());
        }
      }
      pending_.reset();
    }
  }

  record::McapCursor cursor_;
  double speed_;
  bool loop_;
  bool restamp_;
  std::set<std::string> topics_;
  std::map<std::string, std::pair<std::string, Emitter>> emitters_;  // schema name -> port, emit
  std::map<std::uint16_t, const Emitter*> routes_;
  std::map<std::string, std::string> port_topic_;
  std::optional<record::McapMessage> pending_;
  std::optional<std::pair<std::int64_t, std::int64_t>> base_;  // graph time, log time of the start
  std::uint64_t played_ = 0;
  std::uint64_t malformed_ = 0;
  bool finished_ = false;
};

template <class... T>
void add_outputs(Contract& c, std::tuple<T...>* /*types*/) {
  (c.output(
       played_output<T>(),
       [](const Params& params, const InputTraffic&) {
         return Traffic{1000, player_params().from(params).rate_hz};
       },
       "the recording's topic of this type"),
   ...);
}

Contract source_replay() {
  Contract c("source.replay",
             "plays an MCAP recording of sink.record back onto the graph's topics, in time");
  add_outputs(c, static_cast<msgs::reflect::TopicTypes*>(nullptr));
  return c.params(player_params()).implementation<Player>();
}

}  // namespace

PTG_REGISTER_COMPONENT(sink_record)
PTG_REGISTER_COMPONENT(source_replay)

}  // namespace ptg::component
