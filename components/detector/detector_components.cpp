// The people detectors (issue 7), which run on the host of their camera and send only
// Detections in the world frame. The algorithms are components/detector/core.
#include <optional>
#include <sstream>
#include <stdexcept>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/detector/core/ground_based.hpp"
#include "components/detector/hog_classifier.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"

namespace ptg::component {
namespace {

constexpr const char* kNotBuilt = "the detector is not built yet (issue 7)";
// Header + camera name + up to 16 detections of 3 points and 4 floats.
constexpr double kDetectionsBytes = traffic::kHeaderBytes + 16 * 96;
constexpr TimeNs kWarnEveryNs = 5'000'000'000;

void set(msg::Vector3& v, const Eigen::Vector3d& p) {
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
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
    setup.on<msg::PointCloud>("cloud",
                              [this](const msg::PointCloud& c, Context& ctx) { on_cloud(c, ctx); });
  }

  void stop(Context& ctx) override {
    if (!detector_) return;
    const auto& s = detector_->stats();
    ctx.log(LogLevel::kInfo, std::to_string(s.frames) + " clouds, " + std::to_string(people_) +
                                 " people; refused: " + std::to_string(refused_) +
                                 " clouds (size, calibration), " + std::to_string(s.rejected_size) +
                                 " clusters by size, " + std::to_string(s.rejected_height) +
                                 " by height, " + std::to_string(s.rejected_confidence) +
                                 " by confidence");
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

  void on_cloud(const msg::PointCloud& cloud, Context& ctx) {
    const auto& pts = cloud.points();
    const std::size_t n = static_cast<std::size_t>(cloud.width()) * cloud.height();
    if (n == 0 || pts.x().size() != n || pts.y().size() != n || pts.z().size() != n ||
        (!cloud.rgb().empty() && cloud.rgb().size() != 3 * n)) {
      ++refused_;
      warn(ctx, "cloud refused: " + std::to_string(cloud.width()) + "x" +
                    std::to_string(cloud.height()) + " points but " +
                    std::to_string(pts.x().size()) + " x, " + std::to_string(pts.z().size()) +
                    " z values and " + std::to_string(cloud.rgb().size()) + " colour bytes");
      return;
    }
    const std::string camera_frame(msgs::frame_id(cloud));
    const auto stamp = cloud.header().stamp_ns();
    const auto found = ctx.transform(frame_, camera_frame, stamp);
    if (const auto* error = std::get_if<TransformError>(&found)) {
      ++refused_;
      warn(ctx, "cloud dropped, no pose for its camera: " + error->message);
      return;
    }
    const auto& world_T_camera = std::get<Eigen::Isometry3d>(found);
    if (!detector_) {
      // The world's floor (z = 0) seen from the camera: n = R^T e_z, d = the camera's height.
      detection::GroundPlane plane{world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ(),
                                   world_T_camera.translation().z()};
      detector_.emplace(config_, plane);
    }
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
    const auto people = detector_->detect(view, intrinsics_, score);
    msg::Detections out;
    out.header().stamp_ns(stamp);
    msgs::set_frame_id(out, frame_);
    out.camera(camera_.substr(0, msgs::kMaxNameLength));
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
    people_ += people.size();
    ctx.emit("detections", std::move(out));
  }

  void warn(Context& ctx, const std::string& text) {
    if (ctx.now_ns() - warned_at_ < kWarnEveryNs && warned_at_ != 0) return;
    warned_at_ = ctx.now_ns();
    ctx.log(LogLevel::kWarning, text + " (" + std::to_string(refused_) + " so far)");
  }

  detection::GroundBasedConfig config_;
  std::string ground_mode_;
  std::string frame_;
  std::string camera_;
  std::optional<detection::GroundPlane> ground_;
  std::optional<detection::GroundBasedDetector> detector_;  // from the first pose, or the param
  std::optional<detection::HogClassifier> classifier_;
  detection::Intrinsics intrinsics_;
  std::size_t intrinsics_size_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t people_ = 0;
  TimeNs warned_at_ = 0;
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
      .param("ground", std::string("calibration"), {"calibration", "plane"},
             "calibration: the world's floor (z = 0) through the camera's pose; plane: "
             "ground_plane")
      .param("ground_plane", std::string(), {},
             "'a b c d': a x + b y + c z + d = 0 in the camera frame (PCL's convention)")
      .param("refit_ground", d.refit_ground, "refit the plane to each cloud's floor points")
      .param("classifier", std::string(), {},
             "HOG + SVM file (PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml); empty: no "
             "HOG, confidence 1")
      .param("min_confidence", d.min_confidence, "", {-10, 10},
             "with a classifier: people at or below are dropped")
      .param("frame", std::string("world"), {}, "frame of the detections")
      .param("camera", std::string(), {}, "camera name in the detections; default: NAME")
      .implementation<GroundBasedPeople>();
}

Contract topview_heads() {
  return Contract("detector.topview_heads",
                  "heads seen from a ceiling depth camera, for doorway counting (seed 003)")
      .input("depth", "DepthImage", "top-view depth image")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "depth"),
              "heads in the world frame, one message per frame")
      .param("h_m", 0.15, "m", {0.02, 0.5}, "h-maxima height")
      .param("min_height_m", 1.0, "m", {0.3, 2.5}, "height threshold above the floor")
      .param("min_area_px", std::int64_t{150}, "px", {1, 100000}, "smallest head region at 320x240")
      .not_runnable(kNotBuilt);
}

Contract users() {
  return Contract("detector.users",
                  "per-user clouds by background subtraction, centroid on the floor (seed 001)")
      .input("depth", "DepthImage", "depth image")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "depth"),
              "users' floor positions in the world frame")
      .output("users", "HumanClouds",
              traffic::per_input_message(traffic::kHeaderBytes + 4 * 2000 * 12, "depth"),
              "each user's downsampled cloud in the world frame")
      .param("erosion_px", std::int64_t{2}, "px", {0, 10}, "rectangular erosion kernel")
      .param("outlier_k", std::int64_t{50}, "", {1, 500}, "statistical outlier removal neighbours")
      .param("outlier_alpha", 1.0, "", {0.1, 10}, "standard deviations kept")
      .not_runnable(kNotBuilt);
}

}  // namespace

PTG_REGISTER_COMPONENT(ground_based)
PTG_REGISTER_COMPONENT(topview_heads)
PTG_REGISTER_COMPONENT(users)

}  // namespace ptg::component
