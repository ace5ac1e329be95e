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

detection::GroundBasedConfig config_from(const Params& p) {
  detection::GroundBasedConfig c;
  c.voxel_m = p.number("voxel_m");
  c.sampling_factor = static_cast<int>(p.integer("sampling_factor"));
  c.min_height_m = p.number("min_height_m");
  c.max_height_m = p.number("max_height_m");
  c.min_width_m = p.number("min_width_m");
  c.max_width_m = p.number("max_width_m");
  c.heads_min_distance_m = p.number("heads_min_distance_m");
  c.refit_ground = p.flag("refit_ground");
  c.min_confidence = p.number("min_confidence");
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

// detector.ground_based: one organized cloud in, the people on it out in the world frame,
// transformed with the camera pose at the cloud's own stamp.
class GroundBasedPeople final : public Component {
 public:
  explicit GroundBasedPeople(Setup& setup)
      : config_(config_from(setup.params())),
        ground_mode_(setup.params().text("ground")),
        latest_pose_(setup.params().text("pose_at") == "latest"),
        pose_wait_ns_(
            static_cast<TimeNs>(std::llround(setup.params().number("pose_wait_s") * 1e9))),
        frame_(setup.params().text("frame")),
        camera_(setup.params().text("camera").empty() ? setup.name()
                                                      : setup.params().text("camera")) {
    if (ground_mode_ == "plane") {
      ground_ = parse_plane(setup.params().text("ground_plane"));
      detector_.emplace(config_, *ground_);
    }
    if (const auto& file = setup.params().text("classifier"); !file.empty()) {
      classifier_.emplace(file);
    }
    exclusions_ = parse_boxes(setup.params().text("exclude"));
    setup.on<msg::PointCloud>("cloud",
                              [this](const msg::PointCloud& c, Context& ctx) { on_cloud(c, ctx); });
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
          stored && ground_mode_ == "calibration") {
        const auto& c = *stored;
        plane = {Eigen::Vector3d(c[0], c[1], c[2]).normalized(), c[3]};
        ctx.log(LogLevel::kInfo, "ground from the calibration's ground_planes for '" +
                                     camera_frame + "': camera " + std::to_string(plane.d) +
                                     " m above it (the pose says " +
                                     std::to_string(floor_of(world_T_camera).d) + " m)");
      } else if (ground_mode_ == "auto") {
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
        ctx.emit("detections", detections_message(p.stamp, frame_, camera_, p.people,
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
  std::string ground_mode_;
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
  const detection::GroundBasedConfig d;
  return Contract("detector.ground_based",
                  "people on a ground plane from an organized cloud (seed 004, OpenPTrack)")
      .input("cloud", "PointCloud", "organized cloud in the camera frame (colour for the HOG)")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "cloud"),
              "people in the world frame, one message per cloud")
      .param("voxel_m", d.voxel_m, "m", {0.01, 0.5}, "voxel grid size")
      .param("sampling_factor", std::int64_t{d.sampling_factor}, "", {1, 16},
             "use every n-th row and column of the cloud")
      .param("min_height_m", d.min_height_m, "m", {0.3, 2.5}, "shortest person")
      .param("max_height_m", d.max_height_m, "m", {0.5, 3.0}, "tallest person")
      .param("min_width_m", d.min_width_m, "m", {0.01, 2}, "narrowest person (voxel count)")
      .param("max_width_m", d.max_width_m, "m", {0.1, 20}, "widest cluster (voxel count)")
      .param("heads_min_distance_m", d.heads_min_distance_m, "m", {0.05, 2},
             "two heads closer than this on the floor are one person")
      .param("ground", std::string("calibration"), {"calibration", "plane", "auto"},
             "calibration: the camera frame's plane in the calibration's ground_planes (ptfloor "
             "--calibration), else the world's floor (z = 0) through the camera's pose; plane: "
             "ground_plane; auto: the lowest plane of the first cloud near the calibration's up "
             "(RANSAC)")
      .param("ground_plane", std::string(), {},
             "'a b c d': a x + b y + c z + d = 0 in the camera frame (PCL's convention)")
      .param("refit_ground", d.refit_ground, "refit the plane to each cloud's floor points")
      .param("classifier", std::string(), {},
             "HOG + SVM file (PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml); empty: no "
             "HOG, confidence 1")
      .param("min_confidence", d.min_confidence, "", {-10, 10},
             "with a classifier: people at or below are dropped")
      .param("exclude", std::string(), {},
             "boxes never holding people, 'x0 y0 z0 x1 y1 z1; ...' (m, frame): equipment, a "
             "robot arm")
      .param("frame", std::string("world"), {}, "frame of the detections")
      .param("camera", std::string(), {}, "camera name in the detections; default: NAME")
      .param("pose_at", std::string("stamp"), {"stamp", "latest"},
             "the camera pose used: at the cloud's stamp (interpolated), or the latest one known "
             "(only to show the drag of a moving camera, seed 004 figures 26-28)")
      .param("pose_wait_s", 0.3, "s", {0, 10},
             "a cloud newer than its camera's newest pose waits this long for the pose at its "
             "stamp (a camera on the robot); then the newest pose is held or the cloud refused")
      .implementation<GroundBasedPeople>();
}

// What the depth-image detectors share: the latest CameraInfo, a DepthImage in metres, the
// camera's pose at the frame's stamp and the world's floor seen from the camera; refusals
// (wrong encoding, size mismatch, no intrinsics, no pose) counted and logged every 5 s at most.
class DepthDetector : public Component {
 protected:
  explicit DepthDetector(Setup& setup)
      : frame_(setup.params().text("frame")),
        camera_(setup.params().text("camera").empty() ? setup.name()
                                                      : setup.params().text("camera")) {
    setup.on<msg::CameraInfo>("camera_info", [this](const msg::CameraInfo& info, Context&) {
      intrinsics_ = {info.k()[0], info.k()[4], info.k()[2], info.k()[5]};
      info_size_ = {info.width(), info.height()};
    });
    setup.on<msg::DepthImage>("depth",
                              [this](const msg::DepthImage& d, Context& ctx) { on_depth(d, ctx); });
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

detection::TopviewConfig topview_config_from(const Params& p) {
  detection::TopviewConfig c;
  c.h_m = p.number("h_m");
  c.min_height_m = p.number("min_height_m");
  c.max_height_m = p.number("max_height_m");
  c.min_area_px = static_cast<double>(p.integer("min_area_px"));
  c.min_aspect = p.number("min_aspect");
  c.max_width_m = p.number("max_width_m");
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

// detector.topview_heads: heads under a ceiling camera, in the world frame.
class TopviewHeads final : public DepthDetector {
 public:
  explicit TopviewHeads(Setup& setup)
      : DepthDetector(setup),
        config_(topview_config_from(setup.params())),
        exclusions_(parse_boxes(setup.params().text("exclude"))) {}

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
    ctx.emit("detections", detections_message(image, people_, world_T_camera));
  }

  detection::TopviewConfig config_;
  std::vector<Eigen::AlignedBox3d> exclusions_;
  std::optional<detection::TopviewHeadDetector> detector_;  // from the first pose
  std::vector<detection::PersonDetection> people_;
};

Contract depth_detector_ports(Contract c, const char* what) {
  return c.input("depth", "DepthImage", "16UC1 (depth_scale m per unit, 0 = none) or 32FC1 m")
      .optional_input("camera_info", "CameraInfo", "the depth's intrinsics (needed)")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "depth"),
              what)
      .param("frame", std::string("world"), {}, "frame of the detections")
      .param("camera", std::string(), {}, "camera name in the detections; default: NAME");
}

Contract topview_heads() {
  const detection::TopviewConfig d;
  return depth_detector_ports(
             Contract("detector.topview_heads",
                      "heads seen from a ceiling depth camera, for doorway counting (seed 003)"),
             "heads in the world frame, one message per frame")
      .param("h_m", d.h_m, "m", {0.02, 0.5}, "h-maxima height")
      .param("min_height_m", d.min_height_m, "m", {0.3, 2.5}, "height threshold above the floor")
      .param("max_height_m", d.max_height_m, "m", {0.5, 3.0}, "tallest head above the floor")
      .param("min_area_px", std::int64_t{150}, "px", {1, 100000}, "smallest head region at 320x240")
      .param("min_aspect", d.min_aspect, "", {0.01, 1}, "short / long axis of a head region")
      .param("max_width_m", d.max_width_m, "m", {0.1, 5}, "widest head region (not a counter)")
      .param("exclude", std::string(), {},
             "structure that is never a head, boxes 'x0 y0 z0 x1 y1 z1; ...' (m, frame): a "
             "door frame")
      .implementation<TopviewHeads>();
}

detection::UserConfig users_config_from(const Params& p) {
  detection::UserConfig c;
  c.erosion_size = static_cast<int>(p.integer("erosion_px"));
  c.sor_k = static_cast<int>(p.integer("outlier_k"));
  c.sor_alpha = p.number("outlier_alpha");
  c.voxel_m = p.number("voxel_m");
  c.min_user_height_m = p.number("min_height_m");
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

// detector.users: each user's floor position and downsampled cloud, in the world frame.
class Users final : public DepthDetector {
 public:
  explicit Users(Setup& setup)
      : DepthDetector(setup),
        config_(users_config_from(setup.params())),
        cloud_voxel_(static_cast<float>(setup.params().number("cloud_voxel_m"))),
        clouds_read_(!setup.output_topic("users").empty()) {}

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
    ctx.emit("detections", detections_message(image, result_.detections, world_T_camera));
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
    ctx.emit("users", std::move(clouds));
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
  const detection::UserConfig d;
  return depth_detector_ports(
             Contract(
                 "detector.users",
                 "per-user clouds by background subtraction, centroid on the floor (seed 001)"),
             "users' floor positions in the world frame")
      .output(
          "users", "HumanClouds",
          [](const Params& p, const InputRates& rates) {
            // A person's visible surface is about 1.0 m^2: one point per cloud_voxel_m^2, 12
            // bytes each, for up to 4 people.
            const double v = p.number("cloud_voxel_m");
            const double points = std::min(8192.0, 1.0 / (v * v));
            return Traffic{traffic::kHeaderBytes + 4 * points * 12,
                           traffic::input_rate(rates, "depth")};
          },
          "each user's downsampled cloud in the world frame")
      .param("erosion_px", std::int64_t{d.erosion_size}, "px", {0, 10},
             "rectangular erosion kernel")
      .param("outlier_k", std::int64_t{d.sor_k}, "", {1, 500},
             "statistical outlier removal neighbours")
      .param("outlier_alpha", d.sor_alpha, "", {0.1, 10}, "standard deviations kept")
      .param("voxel_m", d.voxel_m, "m", {0.005, 0.2}, "voxel grid before the outlier removal")
      .param("min_height_m", d.min_user_height_m, "m", {0.3, 2.5}, "shortest user")
      .param("cloud_voxel_m", 0.05, "m", {0.005, 0.5}, "voxel grid of the clouds sent")
      .implementation<Users>();
}

}  // namespace

PTG_REGISTER_COMPONENT(ground_based)
PTG_REGISTER_COMPONENT(topview_heads)
PTG_REGISTER_COMPONENT(users)

}  // namespace ptg::component
