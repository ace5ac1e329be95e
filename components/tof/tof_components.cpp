// tof.propagator (seed 000), on the ToF camera's host: every ToF frame in, its human segmentation
// out, propagated from human clouds that arrive 1 to 10 s late (fusion.users or sim.truth). The
// algorithm is components/tof/core; this adapter checks messages, looks up the camera's pose at
// each frame's stamp and converts.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "components/api/component.hpp"
#include "components/api/refusals.hpp"
#include "components/api/registry.hpp"
#include "components/tof/core/propagator.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"

namespace ptg::component {
namespace {

// The component's params: the core's config, and the frame the adapter looks poses up in.
struct PropagatorParams {
  tof::PropagatorConfig core;
  std::string world_frame = "world";
};

// The flow methods under the names the core gives them.
std::vector<std::pair<std::string, tof::FlowMethod>> flow_methods() {
  std::vector<std::pair<std::string, tof::FlowMethod>> named;
  for (const auto m :
       {tof::FlowMethod::kTvl1, tof::FlowMethod::kDis, tof::FlowMethod::kFarneback}) {
    named.emplace_back(tof::flow_method_name(m), m);
  }
  return named;
}

const ParamTable<PropagatorParams>& propagator_params() {
  using P = PropagatorParams;
  static const auto table =
      ParamTable<P>()
          .param(
              "max_delay_s", [](P & p) -> auto& { return p.core.max_delay_s; }, "s", {0.1, 30},
              "ring buffer length: older ground truth is refused")
          .param(
              "max_frames", [](P & p) -> auto& { return p.core.max_frames; }, "", {2, 10000},
              "at most this many buffered frames (150 KiB each at 160x120)")
          .choice(
              "flow", [](P & p) -> auto& { return p.core.flow; }, flow_methods(),
              "optical flow: tvl1 as seed 000 (2 warps, 3 levels: a 160x120 frame in 8-35 ms "
              "here), dis (~2 ms), farneback (~3 ms)")
          .param(
              "distance_m", [](P & p) -> auto& { return p.core.distance_m; }, "m", {0.005, 0.5},
              "ground-truth correspondence threshold")
          .param(
              "match_tolerance_s", [](P & p) -> auto& { return p.core.match_tolerance_s; }, "s",
              {0.001, 1}, "a ground truth farther from every buffered frame is refused")
          .param(
              "flood_step_m", [](P & p) -> auto& { return p.core.flood_step_m; }, "m", {0, 1},
              "flood fill joins neighbours whose depth differs by less")
          .param(
              "probability_threshold", [](P & p) -> auto& { return p.core.probability_threshold; },
              "", {0.01, 1}, "binarisation of the propagated map")
          .param(
              "max_ground_truth_hz", [](P & p) -> auto& { return p.core.max_ground_truth_hz; },
              "Hz", {0, 1000},
              "ground truth applied at most this often (each costs a pass over the delay); 0: all")
          .param(
              "refine_interval_s", [](P & p) -> auto& { return p.core.refine_interval_s; }, "s",
              {0, 10},
              "the forward propagation refines the map this often (buffered time); 0: never, "
              "as seed 000")
          .param(
              "target_radius_m", [](P & p) -> auto& { return p.core.target_radius_m; }, "m",
              {0.05, 3}, "a target's regions farther from its main one are outliers")
          .param(
              "entry_prediction_s", [](P & p) -> auto& { return p.core.entry_prediction_s; }, "s",
              {0, 10},
              "a person no pixel carries is predicted on at constant velocity for this long after "
              "the ground truth, and seeded from the foreground inside the predicted box; 0: "
              "never, as seed 000")
          .param(
              "entry_margin_m", [](P & p) -> auto& { return p.core.entry_margin_m; }, "m", {0, 2},
              "the predicted box grows by this, plus a quarter of the distance predicted")
          .param(
              "background_history", [](P & p) -> auto& { return p.core.background.history; },
              "updates", {2, 100000}, "the background model's memory, in ground truths")
          .text("world_frame", &P::world_frame, {},
                "frame the camera poses are looked up in; ground truth in another is transformed");
  return table;
}

const tof::PropagatorConfig& checked(const tof::PropagatorConfig& c) {
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

constexpr In<msg::ToFFrame> kFrame{"frame"};
constexpr In<msg::HumanClouds> kGroundTruth{"ground_truth"};
constexpr Out<msg::HumanSegmentation> kSegmentation{"segmentation"};

class ToFPropagator final : public Component {
 public:
  explicit ToFPropagator(Setup& setup)
      : ToFPropagator(setup, propagator_params().from(setup.params())) {}
  ToFPropagator(Setup& setup, const PropagatorParams& p)
      : propagator_(checked(p.core)), frame_(p.world_frame) {
    setup.on(kFrame, [this](const msg::ToFFrame& f, Context& ctx) { on_frame(f, ctx); });
    setup.on(kGroundTruth, [this](const msg::HumanClouds& g, Context& ctx) { on_truth(g, ctx); });
  }

  void stop(Context& ctx) override {
    const auto& s = propagator_.stats();
    ctx.log(LogLevel::kInfo,
            std::to_string(s.frames) + " frames, " + std::to_string(s.ground_truth_applied) +
                " of " + std::to_string(s.ground_truths) + " ground truths applied (" +
                std::to_string(s.ground_truth_thinned) + " thinned to max_ground_truth_hz, " +
                std::to_string(s.propagated_frames) + " forward propagations, " +
                std::to_string(s.entries_predicted) + " frames seeded by a predicted person); " +
                "refused: " + std::to_string(frame_refusals_.count()) + " frames, " +
                std::to_string(s.ground_truth_too_old) + " ground truths older than the buffer, " +
                std::to_string(s.ground_truth_future) + " from the future, " +
                std::to_string(s.ground_truth_unmatched + truth_refusals_.count()) +
                " unmatched or malformed; " + std::to_string(s.invalid_pixels) + " NaN and " +
                std::to_string(s.saturated_pixels) + " saturated pixels; buffer " +
                std::to_string(propagator_.buffered_frames()) + " frames, " +
                std::to_string(propagator_.buffer_bytes() >> 20U) + " MiB");
  }

 private:
  void on_frame(const msg::ToFFrame& f, Context& ctx) {
    const std::size_t n = static_cast<std::size_t>(f.width()) * f.height();
    const auto& p = f.points();
    if (n == 0 || f.depth().size() != n || f.amplitude().size() != n || p.x().size() != n ||
        p.y().size() != n || p.z().size() != n) {
      frame_refusals_.add(ctx, "ToF frame refused: " + std::to_string(f.width()) + "x" +
                                   std::to_string(f.height()) + " but " +
                                   std::to_string(f.depth().size()) + " depths, " +
                                   std::to_string(f.amplitude().size()) + " amplitudes, " +
                                   std::to_string(p.z().size()) + " points");
      return;
    }
    const std::string camera(msgs::frame_id(f));
    const auto stamp = f.header().stamp_ns();
    const auto pose = ctx.transform(frame_, camera, stamp);
    if (const auto* error = std::get_if<TransformError>(&pose)) {
      frame_refusals_.add(ctx, "ToF frame refused: no pose for its camera '" + camera + "' in '" +
                                   frame_ + "' (calibration): " + error->message);
      return;
    }
    if (camera_.empty()) camera_ = camera;
    if (camera != camera_) {
      frame_refusals_.add(ctx, "ToF frame from '" + camera +
                                   "' refused: this propagator follows '" + camera_ + "'");
      return;
    }
    tof::ToFInput in;
    in.stamp_ns = stamp;
    in.width = static_cast<int>(f.width());
    in.height = static_cast<int>(f.height());
    in.depth = f.depth();
    in.amplitude = f.amplitude();
    in.x = p.x();
    in.y = p.y();
    in.z = p.z();
    in.world_T_camera = std::get<Eigen::Isometry3d>(pose).cast<float>();
    const auto out_of_order = propagator_.stats().frames_out_of_order;
    auto s = propagator_.on_frame(in);
    if (!s) {
      frame_refusals_.add(ctx, propagator_.stats().frames_out_of_order > out_of_order
                                   ? "ToF frame refused: stamp " + std::to_string(stamp) +
                                         " ns is not after the newest frame's"
                                   : "ToF frame refused");
      return;
    }
    ctx.emit(kSegmentation, message(std::move(*s), camera));
  }

  // Takes the segmentation: its mask and probabilities move into the message.
  static std::shared_ptr<msg::HumanSegmentation> message(tof::Segmentation&& s,
                                                         const std::string& camera) {
    auto m = std::make_shared<msg::HumanSegmentation>();
    m->header().stamp_ns(s.stamp_ns);
    msgs::set_frame_id(*m, camera);
    m->width(static_cast<std::uint32_t>(s.width));
    m->height(static_cast<std::uint32_t>(s.height));
    m->mask() = std::move(s.mask);
    m->probability() = std::move(s.probability);
    auto& sel = m->selected();
    sel.x().reserve(s.points.size());
    sel.y().reserve(s.points.size());
    sel.z().reserve(s.points.size());
    for (const auto& q : s.points) {
      sel.x().push_back(q.x());
      sel.y().push_back(q.y());
      sel.z().push_back(q.z());
    }
    for (const auto& r : s.regions) {
      msg::SegmentedTarget t;
      t.target_id(r.target_id);
      t.centroid().x(r.centroid.x());
      t.centroid().y(r.centroid.y());
      t.centroid().z(r.centroid.z());
      t.size().x(r.size.x());
      t.size().y(r.size.y());
      t.size().z(r.size.z());
      t.pixel_count(r.pixel_count);
      m->targets().push_back(t);
    }
    // No ground truth yet: age 0 and stamp 0 say "nothing to rest on".
    m->ground_truth_stamp_ns(s.ground_truth_stamp_ns.value_or(0));
    m->ground_truth_age_ns(s.ground_truth_stamp_ns ? s.stamp_ns - *s.ground_truth_stamp_ns : 0);
    return m;
  }

  void on_truth(const msg::HumanClouds& g, Context& ctx) {
    const auto stamp = g.header().stamp_ns();
    const std::string frame(msgs::frame_id(g));
    Eigen::Isometry3f world_T_truth = Eigen::Isometry3f::Identity();
    if (frame != frame_) {
      const auto pose = ctx.transform(frame_, frame, stamp);
      if (const auto* error = std::get_if<TransformError>(&pose)) {
        truth_refusals_.add(ctx,
                            "ground truth in frame '" + frame + "' refused: " + error->message);
        return;
      }
      world_T_truth = std::get<Eigen::Isometry3d>(pose).cast<float>();
    }
    std::vector<tof::GroundTruthPerson> people;
    for (const auto& c : g.items()) {
      const auto& pts = c.points();
      if (pts.x().size() != pts.y().size() || pts.x().size() != pts.z().size()) {
        truth_refusals_.add(ctx, "a ground-truth cloud of person " + std::to_string(c.person_id()) +
                                     " has unequal x, y, z sizes: dropped");
        continue;
      }
      tof::GroundTruthPerson person;
      person.id = c.person_id();
      person.points.reserve(pts.x().size());
      for (std::size_t i = 0; i < pts.x().size(); ++i) {
        person.points.push_back(world_T_truth *
                                Eigen::Vector3f(pts.x()[i], pts.y()[i], pts.z()[i]));
      }
      people.push_back(std::move(person));
    }
    const auto result = propagator_.on_ground_truth(stamp, people);
    using R = tof::GroundTruthResult;
    if (result == R::kOlderThanBuffer) {
      truth_log_.add(ctx, "ground truth of " + std::to_string(stamp) +
                              " ns is older than the ring buffer (oldest frame " +
                              std::to_string(propagator_.oldest_stamp_ns()) +
                              " ns): ignored; raise max_delay_s if the delay is real");
    } else if (result == R::kFromTheFuture) {
      truth_log_.add(ctx, "ground truth " +
                              std::to_string(propagator_.stats().last_ground_truth_skew_s) +
                              " s newer than the newest ToF frame: the clocks disagree (skew)");
    } else if (result == R::kNoMatch) {
      truth_log_.add(ctx, "ground truth of " + std::to_string(stamp) +
                              " ns falls in a gap between ToF frames: ignored");
    }
  }

  tof::Propagator propagator_;
  std::string frame_;
  std::string camera_;
  Refusals frame_refusals_;
  Refusals truth_refusals_;
  Refusals truth_log_;  // ground truths the buffer cannot use (counted by the core)
};

Contract propagator() {
  return Contract("tof.propagator",
                  "human segmentation at ToF speed, propagated from late ground truth (seed 000)")
      .input(kFrame, "ToF frames, up to 160 fps")
      .input(kGroundTruth, "human clouds 1 to 10 s late")
      // One per ToF frame: 160x120 mask + probabilities + a quarter of the points selected.
      .output(kSegmentation,
              traffic::per_input_message(
                  traffic::kHeaderBytes + 160.0 * 120.0 * 2 + 160.0 * 120.0 / 4 * 12,
                  std::string(kFrame.name)),
              "human mask, probabilities and points for every ToF frame (the camera's frame)")
      .params(propagator_params())
      .implementation<ToFPropagator>();
}

}  // namespace

PTG_REGISTER_COMPONENT(propagator)

}  // namespace ptg::component
