// The people detectors, which run on the host of their camera and send only
// Detections in the world frame. The algorithms are components/detector/core.
#include <cstring>
#include <deque>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "components/api/component.hpp"
#include "components/api/refusals.hpp"
#include "components/api/registry.hpp"
#include "components/detector/core/ground_based.hpp"
#include "components/detector/core/ground_plane.hpp"
#include "components/detector/core/topview_heads.hpp"
#include "components/detector/core/user_segmentation.hpp"
#include "components/detector/hog_classifier.hpp"
#include "components/util/core/voxel_grid.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"

namespace ptg::component {
namespace {

// Header + camera name + up to 16 detections of 3 points and 4 floats.
constexpr double kDetectionsBytes = traffic::kHeaderBytes + 16 * 96;

void set(msg::Vector3& v, const Eigen::Vector3d& p) {
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
}

// "x0 y0 z0 x1 y1 z1; ..." in the detections' frame.
std::vector<Eigen::AlignedBox3d> parse_boxes(const std::string& text) {
  std::vector<Eigen::AlignedBox3d> boxes;
  std::istringstream all(text);
  std::string one;
  while (std::getline(all, one, ';')) {
    if (one.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream in(one);
    Eigen::Vector3d a, b;
    if (!(in >> a.x() >> a.y() >> a.z() >> b.x() >> b.y() >> b.z()) || !(in >> std::ws).eof()) {
      throw std::invalid_argument(
          "param exclude: expected boxes 'x0 y0 z0 x1 y1 z1' (m, in "
          "the detections' frame) separated by ';', got '" +
          one + "'");
    }
    boxes.emplace_back(a.cwiseMin(b), a.cwiseMax(b));
  }
  return boxes;
}

// The world's floor (z = 0) seen from the camera: n = R^T e_z, d = the camera's height.
detection::GroundPlane floor_of(const Eigen::Isometry3d& world_T_camera) {
  return {world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ(),
          world_T_camera.translation().z()};
}

// A camera frame's people as Detections in `frame` (world_T_camera: the pose at the stamp).
msg::Detections detections_message(TimeNs stamp, const std::string& frame,
                                   const std::string& camera,
                                   const std::vector<detection::PersonDetection>& people,
                                   const Eigen::Isometry3d& world_T_camera) {
  msg::Detections out;
  out.header().stamp_ns(stamp);
  msgs::set_frame_id(out, frame);
  out.camera(camera.substr(0, msgs::kMaxNameLength));
  std::uint32_t index = 0;
  for (const auto& p : people) {
    msg::Detection d;
    d.index(index++);
    set(d.centroid(), world_T_camera * p.centroid);
    set(d.bottom(), world_T_camera * p.bottom);
    set(d.top(), world_T_camera * p.top);
    d.height_m(static_cast<float>(p.height_m));
    d.width_m(static_cast<float>(p.width_m));
    d.confidence(static_cast<float>(p.confidence));
    d.distance_m(static_cast<float>(p.distance_m));
    out.items().push_back(d);
  }
  return out;
}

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

// A core's config, refused with its first problem.
template <class Config>
const Config& checked(const Config& c) {
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

constexpr In<msg::PointCloud> kCloud{"cloud"};
constexpr Out<msg::Detections> kDetections{"detections"};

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

// The params every depth-image detector has, first in its table.
struct DepthDetectorParams {
  std::string frame = "world";
  std::string camera;
};

template <class P>
ParamTable<P> with_depth_detector_params() {
  return ParamTable<P>()
      .text(
          "frame", [](P & p) -> auto& { return p.depth.frame; }, {}, "frame of the detections")
      .text(
          "camera", [](P & p) -> auto& { return p.depth.camera; }, {},
          "camera name in the detections; default: NAME");
}

constexpr In<msg::DepthImage> kDepth{"depth"};
constexpr In<msg::CameraInfo> kCameraInfo{"camera_info"};

// What the depth-image detectors share: the latest CameraInfo, a DepthImage in metres, the
// camera's pose at the frame's stamp and the world's floor seen from the camera; refusals
// (wrong encoding, size mismatch, no intrinsics, no pose) counted and logged every 5 s at most.
class DepthDetector : public Component {
 protected:
  DepthDetector(Setup& setup, const DepthDetectorParams& p)
      : frame_(p.frame), camera_(p.camera.empty() ? setup.name() : p.camera) {
    setup.on(kCameraInfo, [this](const msg::CameraInfo& info, Context&) {
      intrinsics_ = {info.k()[0], info.k()[4], info.k()[2], info.k()[5]};
      info_size_ = {info.width(), info.height()};
    });
    setup.on(kDepth, [this](const msg::DepthImage& d, Context& ctx) { on_depth(d, ctx); });
  }

  // The frame in metres with its intrinsics (camera frame), and the camera's pose at its stamp.
  virtual void frame(const detection::DepthFrame& depth, const Eigen::Isometry3d& world_T_camera,
                     const msg::DepthImage& image, Context& ctx) = 0;

  msg::Detections detections_message(const msg::DepthImage& image,
                                     const std::vector<detection::PersonDetection>& people,
                                     const Eigen::Isometry3d& world_T_camera) const {
    return component::detections_message(image.header().stamp_ns(), frame_, camera_, people,
                                         world_T_camera);
  }

  void refuse(Context& ctx, const std::string& why) {
    refusals_.add(ctx, "depth frame refused: " + why);
  }

  std::uint64_t refused() const { return refusals_.count(); }
  std::string frame_;
  std::string camera_;

 private:
  void on_depth(const msg::DepthImage& d, Context& ctx) {
    const auto width = static_cast<int>(d.width());
    const auto height = static_cast<int>(d.height());
    const std::string encoding = d.encoding().to_string();
    const std::size_t n = static_cast<std::size_t>(d.width()) * d.height();
    const std::size_t bytes = encoding == "16UC1" ? 2 : encoding == "32FC1" ? 4 : 0;
    if (bytes == 0) return refuse(ctx, "encoding '" + encoding + "', expected 16UC1 or 32FC1");
    if (n == 0 || d.step() < d.width() * bytes ||
        d.data().size() != static_cast<std::size_t>(d.step()) * d.height()) {
      return refuse(ctx, std::to_string(d.width()) + "x" + std::to_string(d.height()) +
                             " pixels, step " + std::to_string(d.step()) + " but " +
                             std::to_string(d.data().size()) + " bytes");
    }
    if (!intrinsics_.valid()) return refuse(ctx, "no camera_info yet (its intrinsics are needed)");
    if (info_size_.first != d.width() || info_size_.second != d.height()) {
      return refuse(ctx, "camera_info is " + std::to_string(info_size_.first) + "x" +
                             std::to_string(info_size_.second) + ", the depth " +
                             std::to_string(d.width()) + "x" + std::to_string(d.height()));
    }
    const auto found = ctx.transform(frame_, std::string(msgs::frame_id(d)), d.header().stamp_ns());
    if (const auto* error = std::get_if<TransformError>(&found)) {
      return refuse(ctx, "no pose for its camera '" + std::string(msgs::frame_id(d)) + "' in '" +
                             frame_ + "': " + error->message);
    }
    frame_in_.width = width;
    frame_in_.height = height;
    frame_in_.fx = intrinsics_.fx;
    frame_in_.fy = intrinsics_.fy;
    frame_in_.cx = intrinsics_.cx;
    frame_in_.cy = intrinsics_.cy;
    auto& metres = frame_in_.metres;
    metres.resize(n);
    const float scale = d.depth_scale() > 0 ? d.depth_scale() : 0.001F;
    for (int v = 0; v < height; ++v) {
      const auto* row = d.data().data() + static_cast<std::size_t>(v) * d.step();
      for (std::size_t u = 0; u < static_cast<std::size_t>(width); ++u) {
        float m = 0;
        if (bytes == 2) {
          const auto raw = static_cast<std::uint16_t>(row[2 * u] | (row[2 * u + 1] << 8));
          m = raw == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(raw) * scale;
        } else {
          std::memcpy(&m, row + 4 * u, 4);
        }
        metres[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + u] = m;
      }
    }
    frame(frame_in_, std::get<Eigen::Isometry3d>(found), d, ctx);
  }

  detection::Intrinsics intrinsics_;
  std::pair<std::uint32_t, std::uint32_t> info_size_{0, 0};
  detection::DepthFrame frame_in_;  // reused: no allocation per frame once grown
  Refusals refusals_;
};

// detector.topview_heads's params: the depth detectors', the core's config, the exclusions.
struct TopviewParams {
  DepthDetectorParams depth;
  detection::TopviewConfig core;
  // The core's min_area_px is a double; the param is an int (whole pixels), copied over.
  std::int64_t min_area_px = static_cast<std::int64_t>(detection::TopviewConfig{}.min_area_px);
  std::string exclude;
};

const ParamTable<TopviewParams>& topview_params() {
  using P = TopviewParams;
  static const auto table =
      with_depth_detector_params<P>()
          .param(
              "h_m", [](P & p) -> auto& { return p.core.h_m; }, "m", {0.02, 0.5}, "h-maxima height")
          .param(
              "min_height_m", [](P & p) -> auto& { return p.core.min_height_m; }, "m", {0.3, 2.5},
              "height threshold above the floor")
          .param(
              "max_height_m", [](P & p) -> auto& { return p.core.max_height_m; }, "m", {0.5, 3.0},
              "tallest head above the floor")
          .param("min_area_px", &P::min_area_px, "px", {1, 100000},
                 "smallest head region at 320x240")
          .param(
              "min_aspect", [](P & p) -> auto& { return p.core.min_aspect; }, "", {0.01, 1},
              "short / long axis of a head region")
          .param(
              "max_width_m", [](P & p) -> auto& { return p.core.max_width_m; }, "m", {0.1, 5},
              "widest head region (not a counter)")
          .text("exclude", &P::exclude, {},
                "structure that is never a head, boxes 'x0 y0 z0 x1 y1 z1; ...' (m, frame): a "
                "door frame")
          .then([](P& p) { p.core.min_area_px = static_cast<double>(p.min_area_px); });
  return table;
}

// detector.topview_heads: heads under a ceiling camera, in the world frame.
class TopviewHeads final : public DepthDetector {
 public:
  explicit TopviewHeads(Setup& setup)
      : TopviewHeads(setup, topview_params().from(setup.params())) {}
  TopviewHeads(Setup& setup, const TopviewParams& p)
      : DepthDetector(setup, p.depth),
        config_(checked(p.core)),
        exclusions_(parse_boxes(p.exclude)) {}

  void stop(Context& ctx) override {
    if (!detector_) return;
    const auto& s = detector_->stats();
    ctx.log(LogLevel::kInfo, std::to_string(s.frames) + " frames, " + std::to_string(s.detections) +
                                 " heads; refused: " + std::to_string(refused()) +
                                 " frames, regions by area " + std::to_string(s.rejected_area) +
                                 ", aspect " + std::to_string(s.rejected_aspect) + ", width " +
                                 std::to_string(s.rejected_width));
  }

 private:
  void frame(const detection::DepthFrame& depth, const Eigen::Isometry3d& world_T_camera,
             const msg::DepthImage& image, Context& ctx) override {
    if (!detector_) detector_.emplace(config_, floor_of(world_T_camera));
    if (!exclusions_.empty()) detector_->set_exclusions(world_T_camera, exclusions_);
    detector_->detect(depth, people_);
    ctx.emit(kDetections, detections_message(image, people_, world_T_camera));
  }

  detection::TopviewConfig config_;
  std::vector<Eigen::AlignedBox3d> exclusions_;
  std::optional<detection::TopviewHeadDetector> detector_;  // from the first pose
  std::vector<detection::PersonDetection> people_;
};

Contract depth_detector_ports(Contract c, const char* what) {
  return c.input(kDepth, "16UC1 (depth_scale m per unit, 0 = none) or 32FC1 m")
      .optional_input(kCameraInfo, "the depth's intrinsics (needed)")
      .output(kDetections, traffic::per_input_message(kDetectionsBytes, std::string(kDepth.name)),
              what);
}

Contract topview_heads() {
  return depth_detector_ports(
             Contract("detector.topview_heads",
                      "heads seen from a ceiling depth camera, for doorway counting (seed 003)"),
             "heads in the world frame, one message per frame")
      .params(topview_params())
      .implementation<TopviewHeads>();
}

// detector.users's params: the depth detectors', the core's config, the clouds' voxel grid.
struct UsersParams {
  DepthDetectorParams depth;
  detection::UserConfig core;
  double cloud_voxel_m = 0.05;
};

const ParamTable<UsersParams>& users_params() {
  using P = UsersParams;
  static const auto table =
      with_depth_detector_params<P>()
          .param(
              "erosion_px", [](P & p) -> auto& { return p.core.erosion_size; }, "px", {0, 10},
              "rectangular erosion kernel")
          .param(
              "outlier_k", [](P & p) -> auto& { return p.core.sor_k; }, "", {1, 500},
              "statistical outlier removal neighbours")
          .param(
              "outlier_alpha", [](P & p) -> auto& { return p.core.sor_alpha; }, "", {0.1, 10},
              "standard deviations kept")
          .param(
              "outlier_window", [](P & p) -> auto& { return p.core.sor_window; }, "samples",
              {1, 32}, "neighbours searched this many samples each way on the image grid")
          .param(
              "voxel_m", [](P & p) -> auto& { return p.core.voxel_m; }, "m", {0.005, 0.2},
              "one sample per voxel_m on the image grid before the outlier removal")
          .param(
              "min_height_m", [](P & p) -> auto& { return p.core.min_user_height_m; }, "m",
              {0.3, 2.5}, "shortest user")
          .param("cloud_voxel_m", &P::cloud_voxel_m, "m", {0.005, 0.5},
                 "voxel grid of the clouds sent");
  return table;
}

constexpr Out<msg::HumanClouds> kUserClouds{"users"};

// detector.users: each user's floor position and downsampled cloud, in the world frame.
class Users final : public DepthDetector {
 public:
  explicit Users(Setup& setup) : Users(setup, users_params().from(setup.params())) {}
  Users(Setup& setup, const UsersParams& p)
      : DepthDetector(setup, p.depth),
        config_(checked(p.core)),
        cloud_voxel_(static_cast<float>(p.cloud_voxel_m)),
        clouds_read_(!setup.output_topic(kUserClouds.name).empty()) {}

  void stop(Context& ctx) override {
    if (!segmenter_) return;
    const auto& s = segmenter_->stats();
    ctx.log(LogLevel::kInfo, std::to_string(s.frames) + " frames, " + std::to_string(s.users) +
                                 " users; refused: " + std::to_string(refused()) +
                                 " frames; outliers removed " + std::to_string(s.outliers_removed));
  }

 private:
  void frame(const detection::DepthFrame& depth, const Eigen::Isometry3d& world_T_camera,
             const msg::DepthImage& image, Context& ctx) override {
    if (!segmenter_) segmenter_.emplace(config_, floor_of(world_T_camera));
    segmenter_->segment(depth, result_);
    ctx.emit(kDetections, detections_message(image, result_.detections, world_T_camera));
    if (!clouds_read_) return;
    msg::HumanClouds clouds;
    clouds.header().stamp_ns(image.header().stamp_ns());
    msgs::set_frame_id(clouds, frame_);
    const Eigen::Isometry3f to_world = world_T_camera.cast<float>();
    for (std::size_t i = 0; i < result_.clouds.size() && i < kMaxClouds; ++i) {
      std::vector<Eigen::Vector3f> world;
      world.reserve(result_.clouds[i].size());
      for (const auto& p : result_.clouds[i]) world.push_back(to_world * p);
      // The LAN carries each user downsampled to cloud_voxel_m, at most 8192 points.
      auto sparse = geometry::voxel_grid(world, cloud_voxel_).points;
      if (sparse.size() > kMaxPoints) sparse.resize(kMaxPoints);
      msg::HumanCloud c;
      c.person_id(static_cast<std::uint32_t>(i + 1));  // per frame; fusion.users gives ids
      c.voxel_m(cloud_voxel_);
      set(c.centroid(), world_T_camera * result_.detections[i].bottom);
      for (const auto& p : sparse) {
        c.points().x().push_back(p.x());
        c.points().y().push_back(p.y());
        c.points().z().push_back(p.z());
      }
      clouds.items().push_back(std::move(c));
    }
    ctx.emit(kUserClouds, std::move(clouds));
  }

  static constexpr std::size_t kMaxClouds = 16;    // HumanClouds' bound
  static constexpr std::size_t kMaxPoints = 8192;  // BoundedPoints' bound
  detection::UserConfig config_;
  float cloud_voxel_;
  bool clouds_read_;
  std::optional<detection::UserSegmenter> segmenter_;  // from the first pose
  detection::UserFrameResult result_;
};

Contract users() {
  return depth_detector_ports(
             Contract(
                 "detector.users",
                 "per-user clouds by background subtraction, centroid on the floor (seed 001)"),
             "users' floor positions in the world frame")
      .output(
          kUserClouds,
          [](const Params& params, const InputTraffic& inputs) {
            // A person's visible surface is about 1.0 m^2: one point per cloud_voxel_m^2, 12
            // bytes each, for up to 4 people.
            const double v = users_params().from(params).cloud_voxel_m;
            const double points = std::min(8192.0, 1.0 / (v * v));
            return Traffic{traffic::kHeaderBytes + 4 * points * 12,
                           traffic::input_rate(inputs, std::string(kDepth.name))};
          },
          "each user's downsampled cloud in the world frame")
      .params(users_params())
      .implementation<Users>();
}

}  // namespace

PTG_REGISTER_COMPONENT(ground_based)
PTG_REGISTER_COMPONENT(topview_heads)
PTG_REGISTER_COMPONENT(users)

}  // namespace ptg::component
