// counter.flow (seed 003 section 2.4.4): tracks in, an event per complete trajectory from zone A
// to zone B or back, and running totals. Every event is appended to an event log and synced
// before it is sent, and the log is replayed at start: a restart or a power cut loses no
// counted event. The algorithm is components/counter/core.
#include <filesystem>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/counter/core/event_log.hpp"
#include "components/counter/core/flow_counter.hpp"
#include "components/counter/zones_file.hpp"
#include "idl/fastdds/perception.h"

namespace ptg::component {
namespace {

// The component's params: the core's, and the files and rate the adapter uses.
struct FlowParams {
  counting::FlowCounterParams core;
  std::string zones;
  std::string event_log;
  double rate_hz = 1.0;
};

const ParamTable<FlowParams>& flow_params() {
  static const auto table =
      ParamTable<FlowParams>()
          .required("zones", &FlowParams::zones, "",
                    "zones file: polygons A (exterior) and B (interior) on the floor")
          .reads_file()
          .text("event_log", &FlowParams::event_log, {},
                "append-only event log, replayed at start; empty: NAME.flow.log in the working "
                "directory")
          .writes_file()
          .param(
              "absent_s", [](FlowParams & p) -> auto& { return p.core.absent_s; }, "s", {0.01, 60},
              "a track unseen this long is complete")
          .param("rate_hz", &FlowParams::rate_hz, "Hz", {0.1, 100}, "rate of FlowCount");
  return table;
}

constexpr In<msg::Tracks> kTracks{"tracks"};
constexpr Out<msg::FlowEvent> kEvents{"events"};
constexpr Out<msg::FlowCount> kCount{"count"};

std::filesystem::path log_path(const Setup& setup, const FlowParams& p) {
  return p.event_log.empty() ? std::filesystem::path(setup.name() + ".flow.log")
                             : std::filesystem::path(p.event_log);
}

class FlowCounter final : public Component {
 public:
  explicit FlowCounter(Setup& setup) : FlowCounter(setup, flow_params().from(setup.params())) {}
  FlowCounter(Setup& setup, const FlowParams& p)
      : opened_(counting::EventLog::open(log_path(setup, p))),
        counter_(counting::load_zones_or_throw(p.zones), p.core,
                 counting::totals_of(opened_.events)) {
    setup.on(kTracks, [this](const msg::Tracks& t, Context& ctx) { on_tracks(t, ctx); });
    setup.every(period_of(p.rate_hz), [this](TimeNs at, Context& ctx) { emit_count(at, ctx); });
  }

  void start(Context& ctx) override {
    const auto& t = counter_.totals();
    ctx.log(LogLevel::kInfo, opened_.log.path().string() + ": " +
                                 std::to_string(opened_.events.size()) + " events restored (" +
                                 std::to_string(t.a_to_b) + " A->B, " + std::to_string(t.b_to_a) +
                                 " B->A)");
    if (opened_.torn_lines > 0) {
      ctx.log(LogLevel::kWarning, opened_.log.path().string() + ": a torn last line (" +
                                      std::to_string(opened_.truncated_bytes) +
                                      " bytes, never reported) was cut off");
    }
    opened_.events.clear();
  }

  void stop(Context& ctx) override {
    send(counter_.finish(last_stamp_), ctx);
    const auto& s = counter_.stats();
    ctx.log(s.backwards_messages + s.nan_points + s.dropped_points > 0 ? LogLevel::kWarning
                                                                       : LogLevel::kInfo,
            std::to_string(s.completed_tracks) + " trajectories, " +
                std::to_string(counter_.totals().a_to_b) + " A->B, " +
                std::to_string(counter_.totals().b_to_a) + " B->A; ignored: " +
                std::to_string(s.backwards_messages) + " messages older than the last, " +
                std::to_string(s.nan_points) + " NaN positions, " +
                std::to_string(s.dropped_points) + " points past the open-track cap, " +
                std::to_string(s.clock_resets) + " clock resets");
  }

 private:
  void on_tracks(const msg::Tracks& tracks, Context& ctx) {
    std::vector<counting::TrackPoint> points;
    points.reserve(tracks.items().size());
    for (const auto& t : tracks.items()) {
      // A lost track is a person no camera sees any more: for the counter they are gone (seed
      // 003's complete trajectory), not coasting on through the other zone.
      if (t.state() == msg::TrackState::TRACK_LOST) continue;
      points.push_back({t.id(), t.position().x(), t.position().y(),
                        t.state() == msg::TrackState::TRACK_CONFIRMED});
    }
    last_stamp_ = std::max(last_stamp_, tracks.header().stamp_ns());
    send(counter_.update(tracks.header().stamp_ns(), points), ctx);
  }

  // Persisted first: an event that was sent is an event on disk.
  void send(const std::vector<counting::FlowEvent>& events, Context& ctx) {
    if (events.empty()) return;
    opened_.log.append_all(events);
    for (const auto& e : events) {
      msg::FlowEvent m;
      m.header().stamp_ns(e.stamp_ns);
      msgs::set_frame_id(m, "world");
      m.track_id(e.track_id);
      m.direction(e.direction == counting::Direction::kAToB ? msg::FlowDirection::FLOW_A_TO_B
                                                            : msg::FlowDirection::FLOW_B_TO_A);
      m.entered_ns(e.entered_ns);
      m.exited_ns(e.exited_ns);
      ctx.emit(kEvents, std::move(m));
    }
  }

  void emit_count(TimeNs at, Context& ctx) {
    msg::FlowCount c;
    c.header().stamp_ns(at);
    msgs::set_frame_id(c, "world");
    c.a_to_b(counter_.totals().a_to_b);
    c.b_to_a(counter_.totals().b_to_a);
    c.net(counter_.totals().net());
    ctx.emit(kCount, std::move(c));
  }

  counting::OpenedEventLog opened_;  // before counter_, which starts from its events
  counting::FlowCounter counter_;
  TimeNs last_stamp_ = 0;
};

Contract flow() {
  return Contract("counter.flow", "entrances and exits between floor zones A and B (seed 003)")
      .input(kTracks, "from tracker.people")
      .output(kEvents, traffic::fixed(160, 1),
              "one per complete trajectory that starts in one zone and ends in the other")
      .output(kCount, traffic::at_param_rate(160, "rate_hz"),
              "running totals, restored from the event log at start")
      .params(flow_params())
      .implementation<FlowCounter>();
}

}  // namespace

PTG_REGISTER_COMPONENT(flow)

}  // namespace ptg::component
