// detector.ground_based's adapter: an organized cloud in, the people on its ground plane out
// as Detections in the world frame. The algorithm is components/detector/core/ground_based.
#include <deque>
#include <limits>
#include <optional>
#include <stdexcept>

#include "components/api/component.hpp"
#include "components/api/refusals.hpp"
#include "components/api/registry.hpp"
#include "components/detector/adapter_support.hpp"
#include "components/detector/core/ground_based.hpp"
#include "components/detector/core/ground_plane.hpp"
#include "components/detector/hog_classifier.hpp"
#include "components/util/core/voxel_grid.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"

namespace ptg::component {
namespace {

using detector_support::checked;
using detector_support::detections_message;
using detector_support::floor_of;
using detector_support::kDetections;
using detector_support::kDetectionsBytes;
using detector_support::parse_boxes;

// Where detector.ground_based takes its floor from.
enum class GroundMode { kCalibration, kPlane, kAuto };
// Which camera pose its detections are transformed with.
enum class PoseAt { kStamp, kLatest };

// detector.ground_based's params: the core's config, and what the adapter itself uses.
struct GroundBasedParams {
  detection::GroundBasedConfig core;
  GroundMode ground = GroundMode::kCalibration;
  std::string ground_plane;
  std::string classifier;
  std::string exclude;
  std::string frame = "world";
  std::string camera;
  PoseAt pose_at = PoseAt::kStamp;
  double pose_wait_s = 0.3;
};

const ParamTable<GroundBasedParams>& ground_based_params() {
  using P = GroundBasedParams;
  static const auto table =
      ParamTable<P>()
          .param(
              "voxel_m", [](P & p) -> auto& { return p.core.voxel_m; }, "m", {0.01, 0.5},
              "voxel grid size")
          .param(
              "sampling_factor", [](P & p) -> auto& { return p.core.sampling_factor; }, "", {1, 16},
              "use every n-th row and column of the cloud")
          .param(
              "min_height_m", [](P & p) -> auto& { return p.core.min_height_m; }, "m", {0.3, 2.5},
              "shortest person")
          .param(
              "max_height_m", [](P & p) -> auto& { return p.core.max_height_m; }, "m", {0.5, 3.0},
              "tallest person")
          .param(
              "min_width_m", [](P & p) -> auto& { return p.core.min_width_m; }, "m", {0.01, 2},
              "narrowest person (voxel count)")
          .param(
              "max_width_m", [](P & p) -> auto& { return p.core.max_width_m; }, "m", {0.1, 20},
              "widest cluster (voxel count)")
          .param(
              "heads_min_distance_m", [](P & p) -> auto& { return p.core.heads_min_distance_m; },
              "m", {0.05, 2}, "two heads closer than this on the floor are one person")
          .choice("ground", &P::ground,
                  {{"calibration", GroundMode::kCalibration},
                   {"plane", GroundMode::kPlane},
                   {"auto", GroundMode::kAuto}},
                  "calibration: the camera frame's plane in the calibration's ground_planes "
                  "(ptfloor --calibration), else the world's floor (z = 0) through the camera's "
                  "pose; plane: ground_plane; auto: the lowest plane of the first cloud near the "
                  "calibration's up (RANSAC)")
          .text("ground_plane", &P::ground_plane, {},
                "'a b c d': a x + b y + c z + d = 0 in the camera frame (PCL's convention)")
          .flag(
              "refit_ground", [](P & p) -> auto& { return p.core.refit_ground; },
              "refit the plane to each cloud's floor points")
          .text("classifier", &P::classifier, {},
                "HOG + SVM file (PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml); empty: "
                "no HOG, confidence 1")
          .reads_file()
          .param(
              "min_confidence", [](P & p) -> auto& { return p.core.min_confidence; }, "", {-10, 10},
              "with a classifier: people at or below are dropped")
          .text("exclude", &P::exclude, {},
                "boxes never holding people, 'x0 y0 z0 x1 y1 z1; ...' (m, frame): equipment, a "
                "robot arm")
          .text("frame", &P::frame, {}, "frame of the detections")
          .text("camera", &P::camera, {}, "camera name in the detections; default: NAME")
          .choice("pose_at", &P::pose_at, {{"stamp", PoseAt::kStamp}, {"latest", PoseAt::kLatest}},
                  "the camera pose used: at the cloud's stamp (interpolated), or the latest one "
                  "known (only to show the drag of a moving camera, seed 004 figures 26-28)")
          .param("pose_wait_s", &P::pose_wait_s, "s", {0, 10},
                 "a cloud newer than its camera's newest pose waits this long for the pose at "
                 "its stamp (a camera on the robot); then the newest pose is held or the cloud "
                 "refused");
  return table;
}

constexpr In<msg::PointCloud> kCloud{"cloud"};

// detector.ground_based: one organized cloud in, the people on it out in the world frame,
// transformed with the camera pose at the cloud's own stamp.
class GroundBasedPeople final : public Component {
 public:
  explicit GroundBasedPeople(Setup& setup)
      : GroundBasedPeople(setup, ground_based_params().from(setup.params())) {}
  GroundBasedPeople(Setup& setup, const GroundBasedParams& p)
      : config_(checked(p.core)),
        ground_mode_(p.ground),
        latest_pose_(p.pose_at == PoseAt::kLatest),
        pose_wait_ns_(static_cast<TimeNs>(std::llround(p.pose_wait_s * 1e9))),
        frame_(p.frame),
        camera_(p.camera.empty() ? setup.name() : p.camera) {
    if (ground_mode_ == GroundMode::kPlane) {
      ground_ = parse_plane(p.ground_plane);
      detector_.emplace(config_, *ground_);
    }
    if (!p.classifier.empty()) classifier_.emplace(p.classifier);
    exclusions_ = parse_boxes(p.exclude);
    setup.on(kCloud, [this](const msg::PointCloud& c, Context& ctx) { on_cloud(c, ctx); });
    // Detections waiting for their camera's pose (a camera on the robot) go out as it arrives.
    setup.every(std::chrono::milliseconds(10), [this](TimeNs, Context& ctx) { flush(ctx); });
  }

  void stop(Context& ctx) override {
    if (!detector_) return;
    flush(ctx, true);  // what still waits for its pose goes now, with the pose held, or is counted
    const auto& s = detector_->stats();
    ctx.log(LogLevel::kInfo, std::to_string(s.frames) + " clouds, " + std::to_string(people_) +
                                 " people; refused: " + std::to_string(refusals_.count()) +
                                 " clouds (size, calibration), " + std::to_string(s.rejected_size) +
                                 " clusters by size, " + std::to_string(s.rejected_height) +
                                 " by height, " + std::to_string(s.rejected_confidence) +
                                 " by confidence; " + std::to_string(waited_) +
                                 " waited for their camera's pose, " + std::to_string(late_poses_) +
                                 " past pose_wait_s");
  }

 private:
  static detection::GroundPlane parse_plane(const std::string& text) {
    std::istringstream in(text);
    Eigen::Vector4d c;
    if (!(in >> c[0] >> c[1] >> c[2] >> c[3]) || !(in >> std::ws).eof() ||
        c.head<3>().norm() < 1e-6) {
      throw std::invalid_argument(
          "param ground_plane: expected four numbers 'a b c d' (a x + b y + "
          "c z + d = 0 in the camera frame), got '" +
          text + "'");
    }
    const double norm = c.head<3>().norm();
    detection::GroundPlane plane{c.head<3>() / norm, c[3] / norm};
    // PCL's files give the normal either way: the camera is above its floor.
    if (plane.d < 0) plane = {-plane.normal, -plane.d};
    return plane;
  }

  // The floor among the cloud's planes (RANSAC, seed 004's automatic mode): the lowest plane
  // whose normal is within 45 degrees of `up` (camera frame).
  static std::optional<detection::PlaneCandidate> estimate_ground(const msg::PointCloud& cloud,
                                                                  const Eigen::Vector3d& up) {
    const auto& pts = cloud.points();
    std::vector<Eigen::Vector3f> points;
    points.reserve(pts.x().size());
    for (std::size_t i = 0; i < pts.x().size(); ++i) {
      points.emplace_back(pts.x()[i], pts.y()[i], pts.z()[i]);
    }
    const auto planes = detection::find_planes(points, {});
    detection::GroundChoice choice;
    choice.up_hint = up;
    const auto chosen = detection::choose_ground(planes, choice);
    if (!chosen) return std::nullopt;
    return planes[*chosen];
  }

  void on_cloud(const msg::PointCloud& cloud, Context& ctx) {
    const auto& pts = cloud.points();
    const std::size_t n = static_cast<std::size_t>(cloud.width()) * cloud.height();
    if (n == 0 || pts.x().size() != n || pts.y().size() != n || pts.z().size() != n ||
        (!cloud.rgb().empty() && cloud.rgb().size() != 3 * n)) {
      refusals_.add(ctx, "cloud refused: " + std::to_string(cloud.width()) + "x" +
                             std::to_string(cloud.height()) + " points but " +
                             std::to_string(pts.x().size()) + " x, " +
                             std::to_string(pts.z().size()) + " z values and " +
                             std::to_string(cloud.rgb().size()) + " colour bytes");
      return;
    }
    const std::string camera_frame(msgs::frame_id(cloud));
    const auto stamp = cloud.header().stamp_ns();
    // A moving camera's pose at this stamp may not be known yet: the people are found now, with
    // the latest pose for the floor and the exclusions, and sent once the pose at the stamp is.
    const auto newest = ctx.newest_transform_ns(frame_, camera_frame);
    const bool wait = !latest_pose_ && newest && *newest < stamp;
    const auto found =
        ctx.transform(frame_, camera_frame, latest_pose_ || wait ? kLatestTransform : stamp);
    if (const auto* error = std::get_if<TransformError>(&found)) {
      refusals_.add(ctx, "cloud dropped, no pose for its camera '" + camera_frame + "' in '" +
                             frame_ + "': " + error->message);
      return;
    }
    const auto& world_T_camera = std::get<Eigen::Isometry3d>(found);
    if (!detector_) {
      auto plane = floor_of(world_T_camera);
      if (const auto stored = ctx.stored_ground_plane(camera_frame);
          stored && ground_mode_ == GroundMode::kCalibration) {
        const auto& c = *stored;
        plane = {Eigen::Vector3d(c[0], c[1], c[2]).normalized(), c[3]};
        ctx.log(LogLevel::kInfo, "ground from the calibration's ground_planes for '" +
                                     camera_frame + "': camera " + std::to_string(plane.d) +
                                     " m above it (the pose says " +
                                     std::to_string(floor_of(world_T_camera).d) + " m)");
      } else if (ground_mode_ == GroundMode::kAuto) {
        const auto estimated = estimate_ground(cloud, plane.normal);
        if (!estimated) {
          refusals_.add(ctx,
                        "cloud dropped: ground auto found no plane within 45 degrees of the "
                        "calibration's up among this cloud's points (tried again on the next)");
          return;
        }
        ctx.log(LogLevel::kInfo,
                "ground estimated: camera " + std::to_string(estimated->camera_height_m) +
                    " m above it, tilted " + std::to_string(estimated->tilt_deg) +
                    " degrees (the calibration says " + std::to_string(plane.d) + " m)");
        plane = estimated->plane;
      }
      detector_.emplace(config_, plane);
    }
    if (!exclusions_.empty()) detector_->set_exclusions(world_T_camera, exclusions_);
    const detection::CloudView view{static_cast<int>(cloud.width()),
                                    static_cast<int>(cloud.height()),
                                    pts.x().data(),
                                    pts.y().data(),
                                    pts.z().data(),
                                    cloud.rgb().empty() ? nullptr : cloud.rgb().data()};
    detection::WindowClassifier score;
    if (classifier_ && view.rgb != nullptr) {
      if (!intrinsics_.valid() || intrinsics_size_ != n) {
        intrinsics_ = detection::intrinsics_from_cloud(view);
        intrinsics_size_ = n;
      }
      classifier_->set_image(view.width, view.height, view.rgb);
      score = [this](const detection::PersonWindow& w) { return classifier_->evaluate(w); };
    }
    auto people = detector_->detect(view, intrinsics_, score);
    people_ += people.size();
    waited_ += wait ? 1 : 0;
    pending_.push_back({stamp, camera_frame, std::move(people)});
    flush(ctx);
  }

  // Sends the waiting detections, in order, whose camera pose at their stamp is known (or that
  // waited pose_wait_s: then the pose the buffer holds, or a refusal).
  void flush(Context& ctx, bool stopping = false) {
    while (!pending_.empty()) {
      const auto& p = pending_.front();
      const TimeNs at = latest_pose_ ? kLatestTransform : p.stamp;
      if (!latest_pose_) {
        const auto newest = ctx.newest_transform_ns(frame_, p.camera_frame);
        if (!newest || *newest < p.stamp) {
          if (!stopping && ctx.now_ns() - p.stamp < pose_wait_ns_) return;
          ++late_poses_;
        }
      }
      const auto found = ctx.transform(frame_, p.camera_frame, at);
      if (const auto* error = std::get_if<TransformError>(&found)) {
        refusals_.add(ctx, "detections dropped, no pose for camera '" + p.camera_frame +
                               "' at their stamp after " +
                               std::to_string(static_cast<double>(pose_wait_ns_) / 1e9) +
                               " s: " + error->message);
      } else {
        ctx.emit(kDetections, detections_message(p.stamp, frame_, camera_, p.people,
                                                 std::get<Eigen::Isometry3d>(found)));
      }
      pending_.pop_front();
    }
  }

  struct Pending {
    TimeNs stamp;
    std::string camera_frame;
    std::vector<detection::PersonDetection> people;
  };

  detection::GroundBasedConfig config_;
  GroundMode ground_mode_;
  bool latest_pose_;
  TimeNs pose_wait_ns_;
  std::deque<Pending> pending_;
  std::uint64_t waited_ = 0;
  std::uint64_t late_poses_ = 0;
  std::string frame_;
  std::string camera_;
  std::optional<detection::GroundPlane> ground_;
  std::optional<detection::GroundBasedDetector> detector_;  // from the first pose, or the param
  std::optional<detection::HogClassifier> classifier_;
  std::vector<Eigen::AlignedBox3d> exclusions_;
  detection::Intrinsics intrinsics_;
  std::size_t intrinsics_size_ = 0;
  Refusals refusals_;
  std::uint64_t people_ = 0;
};

Contract ground_based() {
  return Contract("detector.ground_based",
                  "people on a ground plane from an organized cloud (seed 004, OpenPTrack)")
      .input(kCloud, "organized cloud in the camera frame (colour for the HOG)")
      .output(kDetections, traffic::per_input_message(kDetectionsBytes, std::string(kCloud.name)),
              "people in the world frame, one message per cloud")
      .params(ground_based_params())
      .implementation<GroundBasedPeople>();
}

}  // namespace

PTG_REGISTER_COMPONENT(ground_based)

}  // namespace ptg::component
