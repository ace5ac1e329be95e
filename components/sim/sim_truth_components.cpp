// The simulator's truth (sim.truth: people, the robot, its odometry and frames, as the
// scenario has them) and truth turned into detections (sim.detections, the core's noise model).
// The cameras are in sim_components.cpp; the algorithms in components/sim/core.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/geometry.hpp"

namespace ptg::component {
namespace {

constexpr double kHeader = traffic::kHeaderBytes;
constexpr double kNsPerS = 1e9;

void set(msg::Vector3& v, double x, double y, double z) {
  v.x(x);
  v.y(y);
  v.z(z);
}
void set(msg::Pose3D& p, const Eigen::Isometry3d& pose) {
  msgs::set_pose(p, pose);
}

struct SimTruthParams {
  double rate_hz = 30.0;
  double robot_frames_delay_s = 0.0;
  double delay_s = 1.0;
  double voxel_m = 0.05;
  std::int64_t max_people = 8;
  std::string scenario;
};

const ParamTable<SimTruthParams>& sim_truth_params() {
  using P = SimTruthParams;
  static const auto table =
      ParamTable<P>()
          .param("rate_hz", &P::rate_hz, "Hz", {1, 200}, "output rate")
          .param("robot_frames_delay_s", &P::robot_frames_delay_s, "s", {0, 10},
                 "how late robot_frames comes (a slow registration)")
          .param("delay_s", &P::delay_s, "s", {0, 10}, "delay of human_clouds")
          .param("voxel_m", &P::voxel_m, "m", {0.01, 0.5}, "point spacing of human_clouds")
          .param("max_people", &P::max_people, "", {1, 16}, "people in the scenario, for sizing")
          .required("scenario", &P::scenario, "", "scenario file (configs/scenarios/)")
          .reads_file();
  return table;
}

constexpr Out<msg::GroundTruth> kTruth{"truth"};
constexpr Out<msg::HumanClouds> kHumanClouds{"human_clouds"};
constexpr Out<msg::Odometry> kOdometry{"odometry"};
constexpr Out<msg::Transforms> kRobotFrames{"robot_frames"};

class SimTruth final : public Component {
 public:
  explicit SimTruth(Setup& setup) : SimTruth(setup, sim_truth_params().from(setup.params())) {}
  SimTruth(Setup& setup, const SimTruthParams& p)
      : motion_(sim::load_scenario_or_throw(p.scenario)),
        origin_ns_(setup.run_origin_ns()),
        delay_ns_(static_cast<std::int64_t>(std::llround(p.delay_s * kNsPerS))),
        voxel_m_(p.voxel_m),
        clouds_read_(!setup.output_topic(kHumanClouds.name).empty()),
        frames_read_(!setup.output_topic(kRobotFrames.name).empty()),
        frames_delay_ns_(
            static_cast<std::int64_t>(std::llround(p.robot_frames_delay_s * kNsPerS))) {
    setup.every(period_of(p.rate_hz), [this](TimeNs at, Context& ctx) { tick(at, ctx); });
    const auto& robot = motion_.scenario().robot;
    if (robot && robot->odometry.enabled) {
      setup.every(period_of(robot->odometry.rate_hz),
                  [this](TimeNs at, Context& ctx) { odometry(at, ctx); });
    }
  }

 private:
  double scenario_time(std::int64_t stamp) const {
    return static_cast<double>(stamp - origin_ns_) / kNsPerS;
  }

  void tick(TimeNs at, Context& ctx) {
    const double t = scenario_time(at);
    if (t < 0) return;
    msg::GroundTruth truth;
    truth.header().stamp_ns(at);
    msgs::set_frame_id(truth, "world");
    for (const auto& p : motion_.people(t)) {
      if (!p.present) continue;
      msg::PersonTruth pt;
      pt.id(p.id);
      set(pt.position(), p.xy.x(), p.xy.y(), 0);
      set(pt.velocity(), p.velocity.x(), p.velocity.y(), 0);
      pt.height_m(static_cast<float>(p.height_m));
      pt.yaw_rad(static_cast<float>(p.yaw_rad));
      truth.people().push_back(pt);
    }
    if (const auto robot = motion_.robot(t)) {
      truth.has_robot(true);
      set(truth.robot_pose(), robot->base);
    }
    ctx.emit(kTruth, std::move(truth));
    robot_frames(at, ctx);
    // The delayed clouds: what the scene looked like delay_s ago, stamped then. Surfaces cost
    // most of this component's time: only when someone reads them.
    const std::int64_t past = at - delay_ns_;
    const double tp = scenario_time(past);
    if (tp < 0 || !clouds_read_) return;
    msg::HumanClouds clouds;
    clouds.header().stamp_ns(past);
    msgs::set_frame_id(clouds, "world");
    for (const auto& p : motion_.people(tp)) {
      if (!p.present || clouds.items().size() >= 16) continue;
      msg::HumanCloud c;
      c.person_id(p.id);
      c.voxel_m(static_cast<float>(voxel_m_));
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      const auto points = sim::body_surface(p, voxel_m_, 8192);
      for (const auto& q : points) {
        c.points().x().push_back(q.x());
        c.points().y().push_back(q.y());
        c.points().z().push_back(q.z());
        sum += q.cast<double>();
      }
      if (!points.empty()) sum /= static_cast<double>(points.size());
      set(c.centroid(), sum.x(), sum.y(), sum.z());
      clouds.items().push_back(std::move(c));
    }
    ctx.emit(kHumanClouds, std::move(clouds));
  }

  // world -> robot_base from the truth, as a registration robot_frames_delay_s slow would give
  // it: a camera on the robot without the marker pipeline (tests, what-ifs).
  void robot_frames(TimeNs at, Context& ctx) {
    if (!frames_read_) return;
    const std::int64_t past = at - frames_delay_ns_;
    const double tp = scenario_time(past);
    const auto robot = tp < 0 ? std::nullopt : motion_.robot(tp);
    if (!robot) return;
    auto out = std::make_shared<msg::Transforms>();
    out->header().stamp_ns(past);
    msgs::set_frame_id(*out, "world");
    out->items().push_back(
        msgs::transform_message(past, "world", "robot_base", robot->base, false));
    ctx.emit(kRobotFrames, std::move(out));
  }

  void odometry(TimeNs at, Context& ctx) {
    const double t = scenario_time(at);
    if (t < 0) return;
    const auto pose = motion_.odometry(t);
    if (!pose) return;
    msg::Odometry odom;
    odom.header().stamp_ns(at);
    msgs::set_frame_id(odom, "odom");
    odom.child_frame_id("robot_base");
    set(odom.pose(), *pose);
    const auto robot = motion_.robot(t);
    set(odom.linear_velocity(), robot->velocity.norm(), 0, 0);
    // The true turn rate: nonzero only while the robot turns on the spot (a turn rate or a
    // spin); a heading that jumps at a corner has none.
    set(odom.angular_velocity(), 0, 0, robot->yaw_rate_rad_s);
    ctx.emit(kOdometry, std::move(odom));
  }

  sim::Motion motion_;
  std::int64_t origin_ns_;
  std::int64_t delay_ns_;
  double voxel_m_;
  bool clouds_read_;
  bool frames_read_;
  std::int64_t frames_delay_ns_;
};

Contract sim_truth() {
  return Contract("sim.truth", "ground truth of a scenario: people, robot, delayed human clouds")
      .output(
          kTruth,
          [](const Params& params, const InputTraffic&) {
            const auto p = sim_truth_params().from(params);
            return Traffic{kHeader + 64.0 * static_cast<double>(p.max_people), p.rate_hz};
          },
          "positions, ids and velocities of the people present; the robot base pose")
      .output(
          kHumanClouds,
          [](const Params& params, const InputTraffic&) {
            const auto p = sim_truth_params().from(params);
            return Traffic{kHeader + static_cast<double>(p.max_people) * 2000 * 12, p.rate_hz};
          },
          "each person's surface, one point per voxel, stamped and posed delay_s ago (world)")
      .output(
          kOdometry,
          [](const Params& params, const InputTraffic&) {
            // An unreadable scenario plans as a robot with odometry at the default 50 Hz.
            files::Diagnostics problems;
            const auto s = sim::load_scenario(sim_truth_params().from(params).scenario, problems);
            if (problems.has_errors()) return Traffic{kHeader + 400, sim::Odometry{}.rate_hz};
            const bool has = s.robot && s.robot->odometry.enabled;
            return Traffic{kHeader + 400, has ? s.robot->odometry.rate_hz : 0.0};
          },
          "the robot's drifting wheel odometry (odom -> robot_base), when the scenario has it")
      .output(kRobotFrames, traffic::at_param_rate(traffic::kHeaderBytes + 180, "rate_hz"),
              "world -> robot_base from the truth, robot_frames_delay_s late (for frames.topics: "
              "a camera on the robot without marker fusion)")
      .params(sim_truth_params())
      .implementation<SimTruth>();
}

// sim.detections's params: the core's noise model, and where the camera that sees comes from.
struct SimDetectionsParams {
  sim::DetectionNoise noise;
  std::int64_t seed = 0;
  std::string scenario;
  std::string camera;
  double calibration_error_m = 0.0;
};

const ParamTable<SimDetectionsParams>& sim_detections_params() {
  using P = SimDetectionsParams;
  static const auto table =
      ParamTable<P>()
          .param(
              "noise_m", [](P & p) -> auto& { return p.noise.position_sigma_m; }, "m", {0, 1},
              "standard deviation of position noise")
          .param(
              "miss_rate", [](P & p) -> auto& { return p.noise.miss_rate; }, "", {0, 1},
              "probability that a person is not detected")
          .param(
              "false_positives", [](P & p) -> auto& { return p.noise.false_positives; }, "1/frame",
              {0, 10}, "mean false detections per frame")
          .param("seed", &P::seed, "", {0, 4294967295.0}, "noise seed")
          .text("scenario", &P::scenario, {}, "scenario file, for camera")
          .reads_file()
          .text("camera", &P::camera, {},
                "a camera of the scenario: only people it sees (frustum and range, no occlusion) "
                "are detected; empty: everyone")
          .param("calibration_error_m", &P::calibration_error_m, "m", {0, 1},
                 "with camera: every detection shifted this far (a camera's extrinsic error)");
  return table;
}

constexpr In<msg::GroundTruth> kDetectorTruth{"truth"};
constexpr Out<msg::Detections> kDetections{"detections"};

class SimDetections final : public Component {
 public:
  explicit SimDetections(Setup& setup)
      : SimDetections(setup, sim_detections_params().from(setup.params())) {}
  SimDetections(Setup& setup, const SimDetectionsParams& p)
      : seed_(static_cast<std::uint64_t>(p.seed)), noise_(p.noise) {
    if (!p.camera.empty()) {
      if (p.scenario.empty()) {
        throw std::invalid_argument("param camera '" + p.camera +
                                    "' needs param scenario, the file that places it");
      }
      const auto scenario = sim::load_scenario_or_throw(p.scenario);
      const sim::Camera* found = scenario.camera(p.camera);
      if (found == nullptr) {
        throw std::invalid_argument("camera '" + p.camera + "' is not in scenario " + p.scenario);
      }
      camera_ = *found;
      // A fixed calibration error: the whole camera's view shifted, direction from the seed.
      const double angle = static_cast<double>(seed_ % 360) * std::numbers::pi / 180.0;
      bias_ = p.calibration_error_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    setup.on(kDetectorTruth, [this](const msg::GroundTruth& t, Context& ctx) { on_truth(t, ctx); });
  }

 private:
  void on_truth(const msg::GroundTruth& truth, Context& ctx) {
    std::vector<sim::PersonState> people;
    Eigen::AlignedBox2d seen;
    for (const auto& p : truth.people()) {
      sim::PersonState s;
      s.id = p.id();
      s.present = true;
      s.xy = {p.position().x(), p.position().y()};
      s.height_m = p.height_m();
      people.push_back(s);
      seen.extend(s.xy);
    }
    // False detections near where people are (2 m around them), or in an 8 x 6 m room.
    noise_.region = seen.isEmpty() ? std::array<double, 4>{0, 0, 8, 6}
                                   : std::array<double, 4>{seen.min().x() - 2, seen.min().y() - 2,
                                                           seen.max().x() + 2, seen.max().y() + 2};
    msg::Detections out;
    out.header().stamp_ns(truth.header().stamp_ns());
    msgs::set_frame_id(out, "world");
    out.camera((camera_ ? camera_->name : ctx.name()).substr(0, msgs::kMaxNameLength));
    // A camera on the robot sees from where the robot is in this truth message.
    Eigen::Isometry3d world_T_camera = camera_ ? camera_->pose : Eigen::Isometry3d::Identity();
    if (camera_ && camera_->mount == sim::Mount::kRobot && truth.has_robot()) {
      const auto& rp = truth.robot_pose();
      const Eigen::Quaterniond q(rp.orientation().w(), rp.orientation().x(), rp.orientation().y(),
                                 rp.orientation().z());
      world_T_camera =
          Eigen::Translation3d(rp.position().x(), rp.position().y(), rp.position().z()) *
          q.normalized() * camera_->base_T_camera;
    }
    std::uint32_t index = 0;
    for (auto d : sim::simulate_detections(people, noise_, seed_, truth.header().seq())) {
      if (camera_ && !sim::camera_sees(*camera_, world_T_camera, d.centroid)) continue;
      d.centroid.head<2>() += bias_;
      ++(d.truth_id == 0 ? false_ : true_);
      msg::Detection det;
      det.index(index++);
      set(det.centroid(), d.centroid.x(), d.centroid.y(), d.centroid.z());
      set(det.bottom(), d.centroid.x(), d.centroid.y(), 0);
      set(det.top(), d.centroid.x(), d.centroid.y(), d.height_m);
      det.height_m(static_cast<float>(d.height_m));
      det.width_m(0.5F);
      det.confidence(static_cast<float>(d.confidence));
      out.items().push_back(det);
    }
    ctx.emit(kDetections, std::move(out));
  }

  void stop(Context& ctx) override {
    const double total = static_cast<double>(true_ + false_);
    ctx.log(LogLevel::kInfo,
            std::to_string(true_ + false_) + " detections sent, " + std::to_string(false_) +
                " of them false (" +
                std::to_string(total > 0 ? 100.0 * static_cast<double>(false_) / total : 0.0) +
                "%)");
  }

  std::uint64_t seed_;
  sim::DetectionNoise noise_;
  std::optional<sim::Camera> camera_;  // set: only what this camera sees
  Eigen::Vector2d bias_ = Eigen::Vector2d::Zero();
  std::uint64_t true_ = 0;
  std::uint64_t false_ = 0;
};

Contract sim_detections() {
  return Contract("sim.detections",
                  "ground truth turned into detections with noise, misses and false positives")
      .input(kDetectorTruth, "from sim.truth")
      .output(kDetections,
              traffic::per_input_message(kHeader + 8 * 96, std::string(kDetectorTruth.name)),
              "noisy detections in the world frame, one message per truth message")
      .params(sim_detections_params())
      .implementation<SimDetections>();
}

}  // namespace

PTG_REGISTER_COMPONENT(sim_truth)
PTG_REGISTER_COMPONENT(sim_detections)

}  // namespace ptg::component
