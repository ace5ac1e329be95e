// marker.tag_detector (next to each FullHD camera) and marker.fusion (on the master): the robot's
// AprilTag cube located in the world (seed 004). The algorithms are components/marker/
// core; these adapters check messages, look up camera poses at each image's stamp and convert.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "components/api/component.hpp"
#include "components/api/refusals.hpp"
#include "components/api/registry.hpp"
#include "components/marker/core/cube_fusion.hpp"
#include "components/marker/core/odometry_refinement.hpp"
#include "components/marker/core/tag_detector.hpp"
#include "components/marker/cube_model_file.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"
#include "idl/msgs/geometry.hpp"

namespace ptg::component {
namespace {

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "; ") + l;
  return out;
}

// marker.tag_detector's params: the core's config, and the camera name in the messages.
struct TagDetectorParams {
  // The cube's tags (configs/markers/) are 0.24 m: the component's default, not the core's
  // 0.08 m.
  marker::TagDetectorConfig core{.tag_size_m = 0.24};
  std::string camera;
};

const ParamTable<TagDetectorParams>& tag_detector_params() {
  using P = TagDetectorParams;
  static const auto table =
      ParamTable<P>()
          .param(
              "tag_size_m", [](P & p) -> auto& { return p.core.tag_size_m; }, "m", {0.01, 1},
              "black square edge (the cube model's tag_size_m)")
          .param(
              "decimate", [](P & p) -> auto& { return p.core.decimate; }, "", {1, 8},
              "quad decimation: 1, 1.5 or an integer")
          .param(
              "threads", [](P & p) -> auto& { return p.core.threads; }, "", {1, 16},
              "libapriltag worker threads")
          .param(
              "sigma", [](P & p) -> auto& { return p.core.sigma; }, "px", {0, 5},
              "Gaussian blur before segmentation (noisy images)")
          .param(
              "full_scan_every", [](P & p) -> auto& { return p.core.full_scan_every; }, "frames",
              {1, 1000},
              "full-frame search at least this often between region-of-interest searches")
          .param(
              "max_hamming", [](P & p) -> auto& { return p.core.max_hamming; }, "bits", {0, 2},
              "corrected bits accepted")
          .param(
              "min_decision_margin", [](P & p) -> auto& { return p.core.min_decision_margin; }, "",
              {0, 255}, "weaker decodes are rejected")
          .text("camera", &P::camera, {},
                "camera name in the messages; default: the frame id without _optical");
  return table;
}

const marker::TagDetectorConfig& checked(const marker::TagDetectorConfig& c) {
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + join(problems));
  }
  return c;
}

constexpr In<msg::Image> kImage{"image"};
constexpr In<msg::CameraInfo> kCameraInfo{"camera_info"};
constexpr Out<msg::TagDetections> kDetectedTags{"tags"};

msg::TagDetection tag_message(const marker::TagObservation& o, double tag_size_m) {
  msg::TagDetection t;
  t.id(o.id);
  t.family("tag36h11");
  t.hamming(o.hamming);
  t.decision_margin(o.decision_margin);
  for (std::size_t k = 0; k < 4; ++k) {
    t.corners_px()[2 * k] = static_cast<float>(o.corners_px[k].x());
    t.corners_px()[2 * k + 1] = static_cast<float>(o.corners_px[k].y());
  }
  t.tag_size_m(static_cast<float>(tag_size_m));
  msgs::set_pose(t.pose(), o.camera_T_tag);
  std::copy(o.covariance.begin(), o.covariance.end(), t.pose_covariance().begin());
  t.reprojection_error_px(static_cast<float>(o.reprojection_error_px));
  return t;
}

// marker.tag_detector: every image in, its tags out (an empty list too: "none seen" is news).
class TagDetectorComponent final : public Component {
 public:
  explicit TagDetectorComponent(Setup& setup)
      : TagDetectorComponent(setup, tag_detector_params().from(setup.params())) {}
  TagDetectorComponent(Setup& setup, const TagDetectorParams& p)
      : config_(checked(p.core)), camera_(p.camera) {
    setup.on(kCameraInfo,
             [this](const msg::CameraInfo& info, Context& ctx) { intrinsics(info, ctx); });
    setup.on(kImage, [this](const msg::Image& image, Context& ctx) { frame(image, ctx); });
  }

  void stop(Context& ctx) override {
    const auto s = detector_ ? detector_->stats() : marker::TagDetectorStats{};
    ctx.log(LogLevel::kInfo,
            std::to_string(s.frames) + " images, " + std::to_string(s.tags) + " tags (" +
                std::to_string(s.ambiguous) + " with an ambiguous pose); " +
                std::to_string(s.full_scans) + " full scans, " + std::to_string(s.roi_scans) +
                " region searches (" + std::to_string(s.roi_misses) + " fell back); refused " +
                std::to_string(refusals_.count()) + " images");
  }

 private:
  void intrinsics(const msg::CameraInfo& info, Context& ctx) {
    marker::CameraIntrinsics in;
    in.fx = info.k()[0];
    in.fy = info.k()[4];
    in.cx = info.k()[2];
    in.cy = info.k()[5];
    in.width = static_cast<int>(info.width());
    in.height = static_cast<int>(info.height());
    if (info.distortion_model().to_string() == "plumb_bob") {
      for (std::size_t k = 0; k < std::min<std::size_t>(5, info.d().size()); ++k) {
        in.distortion[k] = info.d()[k];
      }
    }
    if (detector_ && in.fx == intrinsics_.fx && in.fy == intrinsics_.fy &&
        in.cx == intrinsics_.cx && in.cy == intrinsics_.cy &&
        in.distortion == intrinsics_.distortion && in.width == intrinsics_.width &&
        in.height == intrinsics_.height) {
      return;
    }
    if (!in.valid()) {
      return refusals_.add(ctx, "camera_info refused: " + join(in.problems()));
    }
    detector_.emplace(config_, in);
    intrinsics_ = in;
  }

  void frame(const msg::Image& image, Context& ctx) {
    if (!detector_) return refuse(ctx, "no camera_info yet (the tag poses need the intrinsics)");
    const auto w = static_cast<int>(image.width()), h = static_cast<int>(image.height());
    const std::string encoding = image.encoding().to_string();
    const std::size_t channels = encoding == "mono8"                          ? 1
                                 : (encoding == "rgb8" || encoding == "bgr8") ? 3
                                                                              : 0;
    if (channels == 0)
      return refuse(ctx, "encoding '" + encoding + "', expected rgb8, bgr8 or mono8");
    if (w != intrinsics_.width || h != intrinsics_.height) {
      return refuse(ctx, std::to_string(w) + "x" + std::to_string(h) + " but camera_info is " +
                             std::to_string(intrinsics_.width) + "x" +
                             std::to_string(intrinsics_.height));
    }
    const std::size_t row = static_cast<std::size_t>(w) * channels;
    if (image.step() < row ||
        image.data().size() != static_cast<std::size_t>(image.step()) * image.height()) {
      return refuse(ctx, "step " + std::to_string(image.step()) + " and " +
                             std::to_string(image.data().size()) + " bytes do not hold " +
                             std::to_string(w) + "x" + std::to_string(h) + " " + encoding);
    }
    // Only what is searched is turned gray: the regions around the last tags, most frames.
    const auto tags = detector_->detect(marker::ImageView{
        {image.data().data(), image.data().size()},
        w,
        h,
        image.step(),
        channels == 1
            ? marker::PixelFormat::kGray8
            : (encoding == "rgb8" ? marker::PixelFormat::kRgb8 : marker::PixelFormat::kBgr8)});
    auto out = std::make_shared<msg::TagDetections>();
    out->header().stamp_ns(image.header().stamp_ns());
    msgs::set_frame_id(*out, msgs::frame_id(image));
    std::string camera = camera_;
    if (camera.empty()) {  // the optical frame's camera: kinect1_optical -> kinect1
      camera = std::string(msgs::frame_id(image));
      if (camera.ends_with("_optical")) camera.resize(camera.size() - 8);
    }
    out->camera(camera);
    out->items().reserve(tags.size());
    for (const auto& t : tags) out->items().push_back(tag_message(t, config_.tag_size_m));
    ctx.emit(kDetectedTags, std::move(out));
  }

  void refuse(Context& ctx, const std::string& why) { refusals_.add(ctx, "image refused: " + why); }

  marker::TagDetectorConfig config_;
  std::string camera_;
  marker::CameraIntrinsics intrinsics_;
  std::optional<marker::TagDetector> detector_;
  Refusals refusals_;
};

Contract tag_detector() {
  return Contract("marker.tag_detector",
                  "AprilTag 36h11 poses on FullHD images, next to the camera (seed 004)")
      .input(kImage, "rgb8, bgr8 or mono8 image")
      .input(kCameraInfo, "the image's intrinsics (needed for the tag poses)")
      .output(kDetectedTags,
              traffic::per_input_message(traffic::kHeaderBytes + 5 * 420, std::string(kImage.name)),
              "tag poses in the camera's optical frame, one message per image (empty: none seen)")
      .params(tag_detector_params())
      .implementation<TagDetectorComponent>();
}

// The frame whose pose marker.fusion's `pose` output carries.
enum class PoseFrame { kChassis, kCube };

// marker.fusion's params: the cube model, the two cores' configs, and what the adapter uses.
struct CubeFusionParams {
  std::string cube;
  double rate_hz = 30.0;
  std::string world_frame = "world";
  PoseFrame pose_frame = PoseFrame::kChassis;
  bool predict = true;
  double max_reprojection_px = 2.0;
  marker::CubeFusionConfig core;
  marker::OdometryRefinementConfig odometry;
};

const ParamTable<CubeFusionParams>& cube_fusion_params() {
  using P = CubeFusionParams;
  static const auto table =
      ParamTable<P>()
          .required("cube", &P::cube, "", "cube model file (configs/markers/)")
          .reads_file()
          .param("rate_hz", &P::rate_hz, "Hz", {1, 200}, "level-2 steps and outputs")
          .text("world_frame", &P::world_frame, {}, "the fixed frame of the cameras' poses")
          .choice("pose_frame", &P::pose_frame,
                  {{"chassis", PoseFrame::kChassis}, {"cube", PoseFrame::kCube}},
                  "the frame whose pose `pose` carries")
          .flag("predict", &P::predict,
                "without odometry, also send world -> cube predicted to each tick's time (so that "
                "a detection newer than the last fix interpolates instead of holding it)")
          .param("max_reprojection_px", &P::max_reprojection_px, "px", {0.1, 100},
                 "tags above: ignored")
          .param(
              "tag_position_noise", [](P & p) -> auto& { return p.core.tag_position_noise; },
              "m/sqrt(s)", {1e-4, 100}, "level 1: a tag's random walk")
          .param(
              "tag_rotation_noise", [](P & p) -> auto& { return p.core.tag_rotation_noise; },
              "rad/sqrt(s)", {1e-4, 100}, "level 1: a tag's random walk")
          .param(
              "acceleration_noise", [](P & p) -> auto& { return p.core.acceleration_noise; },
              "m/s^2/sqrt(Hz)", {1e-4, 100}, "level 2: the cube's white acceleration")
          .param(
              "angular_acceleration_noise",
              [](P & p) -> auto& { return p.core.angular_acceleration_noise; }, "rad/s^2/sqrt(Hz)",
              {1e-4, 100}, "level 2: the cube's white angular acceleration")
          .param(
              "min_position_sigma_m", [](P & p) -> auto& { return p.core.min_position_sigma_m; },
              "m", {1e-5, 1}, "added to every view: calibration and print errors")
          .param(
              "min_rotation_sigma_deg",
              [](P & p) -> auto& { return p.core.min_rotation_sigma_deg; }, "deg", {1e-4, 30},
              "added to every view")
          .param(
              "max_disagreement_m", [](P & p) -> auto& { return p.core.max_disagreement_m; }, "m",
              {1e-3, 10}, "projected centres further apart disagree (the outlier is dropped)")
          .param(
              "max_disagreement_deg", [](P & p) -> auto& { return p.core.max_disagreement_deg; },
              "deg", {0.01, 180}, "projected centres turned further apart disagree")
          .param(
              "max_speed_mps", [](P & p) -> auto& { return p.core.max_speed_mps; }, "m/s",
              {0.01, 20}, "the robot's top speed: a centre implying more is a pose jump")
          .param(
              "max_turn_rate_deg_s", [](P & p) -> auto& { return p.core.max_turn_rate_deg_s; },
              "deg/s", {1, 2000},
              "the robot's top turn rate: a centre implying more is a pose jump")
          .param(
              "max_lag_s", [](P & p) -> auto& { return p.core.max_lag_s; }, "s", {1e-3, 10},
              "views later than this are dropped")
          .param(
              "reacquire_after_s", [](P & p) -> auto& { return p.core.reacquire_after_s; }, "s",
              {0.01, 60}, "rejected for this long: start again from the views")
          .param(
              "lost_after_s", [](P & p) -> auto& { return p.core.lost_after_s; }, "s", {0.05, 600},
              "no fix this long: lost")
          .param(
              "odometry_gate_m", [](P & p) -> auto& { return p.odometry.gate_m; }, "m", {1e-3, 10},
              "a fix further from the odometry does not re-anchor it")
          .param(
              "odometry_gate_deg", [](P & p) -> auto& { return p.odometry.gate_deg; }, "deg",
              {0.01, 180}, "likewise for the heading");
  return table;
}

constexpr In<msg::TagDetections> kTags{"tags"};
constexpr In<msg::Odometry> kOdometry{"odometry"};
constexpr Out<msg::PoseWithCovariance> kPose{"pose"};
constexpr Out<msg::Transforms> kTransforms{"transforms"};

marker::Matrix6d covariance_of(const std::array<double, 36>& c) {
  return Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(c.data());
}

// marker.fusion: tags of every camera in; the robot's pose and the frames world -> cube ->
// chassis -> robot cameras out, at rate_hz.
class FusionComponent final : public Component {
 public:
  explicit FusionComponent(Setup& setup)
      : FusionComponent(setup, cube_fusion_params().from(setup.params())) {}
  FusionComponent(Setup& setup, const CubeFusionParams& p)
      : fusion_(marker::load_cube_model_or_throw(p.cube), p.core),
        odometry_(p.odometry),
        world_(p.world_frame),
        pose_of_chassis_(p.pose_frame == PoseFrame::kChassis),
        predict_(p.predict),
        max_reprojection_px_(p.max_reprojection_px) {
    setup.on(kTags, [this](const msg::TagDetections& m, Context& ctx) { tags(m, ctx); });
    if (!setup.input_topic(kOdometry.name).empty()) {
      setup.on(kOdometry, [this](const msg::Odometry& m, Context& ctx) { odometry(m, ctx); });
    }
    setup.every(period_of(p.rate_hz), [this](TimeNs at, Context& ctx) { tick(at, ctx); });
  }

  void stop(Context& ctx) override {
    const auto& s = fusion_.stats();
    const auto& o = odometry_.stats();
    ctx.log(LogLevel::kInfo,
            std::to_string(s.fixes) + " fixes from " + std::to_string(s.fused_views) + " of " +
                std::to_string(s.views) + " tag views; ignored: " + std::to_string(s.unknown_tags) +
                " not on the cube, " + std::to_string(s.malformed) + " malformed, " +
                std::to_string(s.late_views) + " late, " + std::to_string(s.rejected_views) +
                " outside their tag's gate, " + std::to_string(inaccurate_) +
                " above max_reprojection_px; centres: " + std::to_string(s.inconsistent_tags) +
                " inconsistent, " + std::to_string(s.pose_jumps) + " pose jumps; " +
                std::to_string(s.restarts) + " (re)starts; " + std::to_string(refusals_.count()) +
                " messages refused" +
                (o.odometry > 0 ? "; odometry: " + std::to_string(o.anchored) + " anchorings, " +
                                      std::to_string(o.inconsistent) + " inconsistent fixes, " +
                                      std::to_string(o.reanchored) +
                                      " re-anchorings, largest "
                                      "correction " +
                                      std::to_string(o.max_correction_m) + " m"
                                : std::string()));
  }

 private:
  void tags(const msg::TagDetections& m, Context& ctx) {
    const std::string camera_frame(msgs::frame_id(m));
    const auto stamp = m.header().stamp_ns();
    const auto found = ctx.transform(world_, camera_frame, stamp);
    if (const auto* error = std::get_if<TransformError>(&found)) {
      return refusals_.add(
          ctx, "tags of '" + camera_frame + "' refused, no pose for the camera: " + error->message);
    }
    const auto& world_T_camera = std::get<Eigen::Isometry3d>(found);
    const double model_size = fusion_.model().tag_size_m;
    for (const auto& t : m.items()) {
      if (t.reprojection_error_px() > max_reprojection_px_) {
        ++inaccurate_;
        continue;
      }
      Eigen::Isometry3d camera_T_tag = msgs::to_isometry(t.pose());
      marker::Matrix6d cov = covariance_of(t.pose_covariance());
      // A detector told another tag size scales every distance: put it right, and say so once.
      if (t.tag_size_m() > 0 && std::abs(t.tag_size_m() - model_size) > 1e-4) {
        const double k = model_size / t.tag_size_m();
        camera_T_tag.translation() *= k;
        cov.topRows<3>() *= k;
        cov.leftCols<3>() *= k;
        if (!size_warned_) {
          size_warned_ = true;
          ctx.log(LogLevel::kWarning, "'" + camera_frame + "' detects tags of " +
                                          std::to_string(t.tag_size_m()) + " m, the cube's are " +
                                          std::to_string(model_size) +
                                          " m: positions rescaled (set the detector's tag_size_m)");
        }
      }
      marker::TagView view;
      view.id = t.id();
      view.camera = m.camera().to_string();
      view.stamp_ns = stamp;
      view.world_T_tag = world_T_camera * camera_T_tag;
      view.covariance = marker::world_covariance(world_T_camera, camera_T_tag, cov);
      fusion_.add(view);
    }
  }

  // Between fixes the odometry carries the pose, sent as each sample arrives: a detection of the
  // robot's camera finds a transform at its stamp without waiting for the next fix.
  void odometry(const msg::Odometry& m, Context& ctx) {
    const auto stamp = m.header().stamp_ns();
    odometry_.add_odometry(stamp, msgs::to_isometry(m.pose()));
    if (stamp <= newest_sent_) return;
    if (const auto base = odometry_.world_T_base(stamp)) {
      send(stamp, *base * fusion_.model().cube_T_chassis.inverse(), ctx);
    }
  }

  void tick(TimeNs at, Context& ctx) {
    const auto& model = fusion_.model();
    if (const auto fix = fusion_.step()) {
      send(fix->stamp_ns, fix->world_T_cube, ctx);
      emit_pose(*fix, ctx);
      if (odometry_.stats().odometry > 0) {
        odometry_.add_fix(fix->stamp_ns, fix->world_T_cube * model.cube_T_chassis);
      }
    }
    const auto odometry_ns = odometry_.newest_odometry_ns();
    const bool odometry_live =
        odometry_.anchored() && odometry_ns && at - *odometry_ns < 500'000'000;
    if (!odometry_live && predict_ && at > newest_sent_) {
      if (const auto p = fusion_.predict(at)) send(p->stamp_ns, p->world_T_cube, ctx);
    }
  }

  // world -> cube at `stamp`, with the cube's static children.
  void send(std::int64_t stamp, const Eigen::Isometry3d& world_T_cube, Context& ctx) {
    const auto& model = fusion_.model();
    auto out = std::make_shared<msg::Transforms>();
    out->items().push_back(
        msgs::transform_message(stamp, world_, model.cube_frame, world_T_cube, false));
    out->items().push_back(msgs::transform_message(stamp, model.cube_frame, model.chassis_frame,
                                                   model.cube_T_chassis, true));
    for (const auto& c : model.cameras) {
      out->items().push_back(
          msgs::transform_message(stamp, model.chassis_frame, c.frame, c.chassis_T_camera, true));
    }
    out->header().stamp_ns(stamp);
    msgs::set_frame_id(*out, world_);
    ctx.emit(kTransforms, std::move(out));
    newest_sent_ = std::max(newest_sent_, stamp);
  }

  void emit_pose(const marker::CubeEstimate& fix, Context& ctx) {
    const auto& model = fusion_.model();
    msg::PoseWithCovariance pose;
    pose.header().stamp_ns(fix.stamp_ns);
    msgs::set_frame_id(pose, world_);
    marker::Matrix6d cov = fix.covariance;
    Eigen::Isometry3d world_T_child = fix.world_T_cube;
    if (pose_of_chassis_) {
      world_T_child = fix.world_T_cube * model.cube_T_chassis;
      cov = marker::covariance_through_lever(
          fix.covariance, fix.world_T_cube.linear() * model.cube_T_chassis.translation());
    }
    pose.child_frame_id(pose_of_chassis_ ? model.chassis_frame : model.cube_frame);
    msgs::set_pose(pose.pose(), world_T_child);
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(pose.covariance().data()) =
        0.5 * (cov + cov.transpose());
    ctx.emit(kPose, std::move(pose));
  }

  marker::CubeFusion fusion_;
  marker::OdometryRefinement odometry_;
  std::string world_;
  bool pose_of_chassis_;
  bool predict_;
  double max_reprojection_px_;
  std::int64_t newest_sent_ = 0;
  std::uint64_t inaccurate_ = 0;
  bool size_warned_ = false;
  Refusals refusals_;
};

Contract fusion() {
  return Contract("marker.fusion",
                  "cube of five tags fused over cameras by two Kalman levels (seed 004)")
      .input(kTags, "from every tag detector (camera poses from the frames)")
      .optional_input(kOdometry, "wheel odometry (odom -> chassis) between fixes")
      .output(kPose, traffic::at_param_rate(480, "rate_hz"),
              "the robot's pose in the world at each fix (pose_frame), with covariance")
      .output(
          kTransforms,
          [](const Params& params, const InputTraffic& inputs) {
            const auto p = cube_fusion_params().from(params);
            // One message per fix or prediction, and one per odometry sample between fixes.
            return Traffic{traffic::kHeaderBytes + 4 * 180,
                           p.rate_hz + traffic::input_rate(inputs, std::string(kOdometry.name))};
          },
          "world -> cube (dynamic), cube -> chassis -> robot cameras (static)")
      .params(cube_fusion_params())
      .implementation<FusionComponent>();
}

}  // namespace

PTG_REGISTER_COMPONENT(tag_detector)
PTG_REGISTER_COMPONENT(fusion)

}  // namespace ptg::component
