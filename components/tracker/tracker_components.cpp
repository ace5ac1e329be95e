// tracker.people (seeds 003, 004), on the master: every detector's Detections in, Tracks out at
// a fixed rate whatever the number of cameras. The algorithm is components/tracker/core.
#include <cmath>
#include <iomanip>
#include <sstream>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/tracker/core/tracker.hpp"
#include "idl/fastdds/perception.h"

namespace ptg::component {
namespace {

constexpr TimeNs kReportEveryNs = 5'000'000'000;

// The component's params: the core's config, and what the adapter itself uses.
struct PeopleTrackerParams {
  tracking::TrackerConfig core;
  double rate_hz = 30.0;
  std::string frame = "world";
};

const ParamTable<PeopleTrackerParams>& tracker_params() {
  using P = PeopleTrackerParams;
  static const auto table =
      ParamTable<P>()
          .param("rate_hz", &P::rate_hz, "Hz", {1, 200}, "output rate")
          .text("frame", &P::frame, {}, "frame the tracks are in (z up, floor z = 0)")
          .choice(
              "association", [](P & p) -> auto& { return p.core.association; },
              {{"hungarian", tracking::Association::kHungarian},
               {"greedy", tracking::Association::kGreedy}},
              "global assignment, or seed 003's greedy method")
          .param(
              "gate_chi2", [](P & p) -> auto& { return p.core.gate_chi2; }, "", {0.1, 100},
              "Mahalanobis gate (chi-square, 2 dof: 9.21 = 99%)")
          .param(
              "gate_m", [](P & p) -> auto& { return p.core.gate_m; }, "m", {0.1, 5},
              "distance gate, plus v_max x time unseen")
          .param(
              "v_max", [](P & p) -> auto& { return p.core.v_max_mps; }, "m/s", {0, 10},
              "fastest a person walks (seed 003 eq. 2.12)")
          .param(
              "accel_density", [](P & p) -> auto& { return p.core.noise.accel_density; }, "m^2/s^3",
              {1e-4, 100}, "process noise q (white acceleration); `pteval em` estimates it")
          .param(
              "r_xx", [](P & p) -> auto& { return p.core.noise.measurement_cov(0, 0); }, "m^2",
              {1e-6, 10}, "measurement noise variance along x")
          .param(
              "r_yy", [](P & p) -> auto& { return p.core.noise.measurement_cov(1, 1); }, "m^2",
              {1e-6, 10}, "measurement noise variance along y")
          .param(
              "r_xy", [](P & p) -> auto& { return p.core.noise.measurement_cov(0, 1); }, "m^2",
              {-10, 10}, "measurement noise covariance x-y")
          .param(
              "min_confidence", [](P & p) -> auto& { return p.core.min_new_confidence; }, "",
              {-1e9, 1e9}, "detections below never start a track")
          .param(
              "confirm_hits", [](P & p) -> auto& { return p.core.confirm_hits; }, "", {1, 100},
              "detections before a track is confirmed")
          .param(
              "confirm_gap_s", [](P & p) -> auto& { return p.core.confirm_gap_s; }, "s", {0.01, 10},
              "detections in a row are at most this far apart (above a detector's frame "
              "period)")
          .param(
              "lost_after_s", [](P & p) -> auto& { return p.core.lost_after_s; }, "s", {0.01, 60},
              "no confirm_hits detections in a row for this long: lost")
          .param(
              "delete_after_s", [](P & p) -> auto& { return p.core.delete_after_s; }, "s",
              {0.01, 600}, "no confirm_hits detections in a row for this long: deleted")
          .param(
              "duplicate_radius_m", [](P & p) -> auto& { return p.core.duplicate_radius_m; }, "m",
              {0, 2},
              "no second track this close to one (camera borders); closer for 0.5 s: merged")
          .param(
              "reorder_window_s", [](P & p) -> auto& { return p.core.reorder_window_s; }, "s",
              {0, 5}, "how late a camera's message may arrive and still be fused in stamp order")
          .param(
              "max_tracks", [](P & p) -> auto& { return p.core.max_tracks; }, "", {1, 1024},
              "tracks kept at most")
          .then([](P& p) {
            p.core.noise.measurement_cov(1, 0) = p.core.noise.measurement_cov(0, 1);
          });
  return table;
}

constexpr In<msg::Detections> kDetections{"detections"};
constexpr Out<msg::Tracks> kTracks{"tracks"};

msg::TrackState to_msg(tracking::TrackState s) {
  switch (s) {
    case tracking::TrackState::kTentative:
      return msg::TrackState::TRACK_TENTATIVE;
    case tracking::TrackState::kConfirmed:
      return msg::TrackState::TRACK_CONFIRMED;
    case tracking::TrackState::kLost:
      return msg::TrackState::TRACK_LOST;
  }
  return msg::TrackState::TRACK_LOST;
}

class PeopleTracker final : public Component {
 public:
  explicit PeopleTracker(Setup& setup)
      : PeopleTracker(setup, tracker_params().from(setup.params())) {}
  PeopleTracker(Setup& setup, const PeopleTrackerParams& p) : tracker_(p.core), frame_(p.frame) {
    setup.on(kDetections, [this](const msg::Detections& d, Context& ctx) { on_input(d, ctx); });
    setup.every(period_of(p.rate_hz),
                [this](TimeNs at, Context& ctx) { emit(tracker_.advance(at), ctx); });
  }
  void stop(Context& ctx) override {
    emit(tracker_.flush(), ctx);
    report(ctx, true);
  }

 private:
  void on_input(const msg::Detections& d, Context& ctx) {
    tracking::DetectionBatch batch;
    batch.stamp_ns = d.header().stamp_ns();
    batch.source = std::string(msgs::source(d)) + "/" + d.camera().to_string();
    batch.sequence = d.header().seq();
    const std::string frame(msgs::frame_id(d));
    Eigen::Isometry3d to_world = Eigen::Isometry3d::Identity();
    if (frame != frame_) {
      const auto found = ctx.transform(frame_, frame, batch.stamp_ns);
      if (const auto* error = std::get_if<TransformError>(&found)) {
        ++unknown_frame_;
        warn(ctx, "detections from " + batch.source + " dropped: " + error->message);
        return;
      }
      to_world = std::get<Eigen::Isometry3d>(found);
    }
    for (const auto& det : d.items()) {
      const auto& c = det.centroid();
      batch.items.push_back(
          {to_world * Eigen::Vector3d(c.x(), c.y(), c.z()), det.height_m(), det.confidence()});
    }
    tracker_.add(std::move(batch), ctx.now_ns());
    report(ctx, false);
  }

  void emit(const tracking::MultiTargetTracker::Output& out, Context& ctx) {
    msg::Tracks tracks;
    tracks.header().stamp_ns(out.stamp_ns);
    msgs::set_frame_id(tracks, frame_);
    tracks.items().reserve(out.tracks.size());
    for (const auto& t : out.tracks) {
      msg::Track m;
      m.id(t.id);
      m.state(to_msg(t.state));
      m.position().x(t.position.x());
      m.position().y(t.position.y());
      m.position().z(t.centroid_z);
      m.velocity().x(t.velocity.x());
      m.velocity().y(t.velocity.y());
      m.position_covariance(
          {t.position_cov(0, 0), t.position_cov(0, 1), t.position_cov(1, 0), t.position_cov(1, 1)});
      m.height_m(static_cast<float>(t.height_m));
      m.confidence(static_cast<float>(t.confidence));
      m.age_s(t.age_s);
      m.since_update_s(t.since_update_s);
      tracks.items().push_back(m);
    }
    ctx.emit(kTracks, std::move(tracks));
  }

  // What was refused, at most every 5 s while it grows, and once at the end.
  void report(Context& ctx, bool final_report) {
    const auto& n = tracker_.counters();
    const std::uint64_t refused = n.late_messages + n.future_messages + n.duplicate_messages +
                                  n.overflow_messages + n.invalid_detections + n.flood_dropped +
                                  unknown_frame_;
    const TimeNs now = ctx.now_ns();
    if (!final_report && (refused == reported_ || now - reported_at_ < kReportEveryNs)) return;
    reported_ = refused;
    reported_at_ = now;
    std::ostringstream s;
    s << n.messages << " messages, " << n.detections << " detections, " << n.tracks_started
      << " tracks started, " << n.tracks_confirmed << " confirmed, " << n.merged_tracks
      << " merged; refused: " << n.late_messages << " late, " << n.future_messages
      << " from the future, " << n.duplicate_messages << " duplicate, " << unknown_frame_
      << " in an unknown frame, " << n.invalid_detections << " NaN detections, " << n.flood_dropped
      << " beyond the per-message cap; " << n.overflow_messages << " fused early (window full), "
      << n.clock_backwards << " clock steps back";
    // A camera whose detections wait for their pose (detector.ground_based on a moving camera,
    // pose_wait_s) arrives later than the default window: say what would keep them.
    if (n.late_messages > 0) {
      s << "; the late ones arrived up to " << std::fixed << std::setprecision(2) << n.latest_late_s
        << " s after their stamp, reorder_window_s is " << tracker_.config().reorder_window_s
        << " s: a window above " << n.latest_late_s << " s would fuse them";
    }
    ctx.log(refused == 0 ? LogLevel::kInfo : LogLevel::kWarning, s.str());
  }

  void warn(Context& ctx, const std::string& text) {
    if (ctx.now_ns() - warned_at_ < kReportEveryNs) return;
    warned_at_ = ctx.now_ns();
    ctx.log(LogLevel::kWarning, text);
  }

  tracking::MultiTargetTracker tracker_;
  std::string frame_;
  std::uint64_t unknown_frame_ = 0;
  std::uint64_t reported_ = 0;
  TimeNs reported_at_ = 0;
  TimeNs warned_at_ = 0;
};

Contract people() {
  return Contract("tracker.people", "multi-camera constant-velocity Kalman tracker on the floor")
      .input(kDetections, "from every detector; any frame the transforms know")
      .output(
          kTracks,
          [](const Params& params, const InputTraffic&) {
            const auto p = tracker_params().from(params);
            return Traffic{traffic::kHeaderBytes + 88.0 * static_cast<double>(p.core.max_tracks),
                           p.rate_hz};
          },
          "every track (tentative, confirmed, lost) at a fixed rate, stamped with the time it "
          "describes: the tick minus reorder_window_s")
      .params(tracker_params())
      .implementation<PeopleTracker>();
}

}  // namespace

PTG_REGISTER_COMPONENT(people)

}  // namespace ptg::component
