// The depth-image people detectors (top-view heads, per-user segmentation), which run on the
// host of their camera and send only Detections (and user clouds) in the world frame. The
// algorithms are components/detector/core; detector.ground_based is ground_based_components.cpp.
#include <cstring>
#include <deque>
#include <limits>
#include <optional>
#include <stdexcept>

#include "components/api/component.hpp"
#include "components/api/refusals.hpp"
#include "components/api/registry.hpp"
#include "components/detector/adapter_support.hpp"
#include "components/detector/core/ground_based.hpp"  // detection::Intrinsics
#include "components/detector/core/ground_plane.hpp"
#include "components/detector/core/topview_heads.hpp"
#include "components/detector/core/user_segmentation.hpp"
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
using detector_support::set;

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

PTG_REGISTER_COMPONENT(topview_heads)
PTG_REGISTER_COMPONENT(users)

}  // namespace ptg::component
