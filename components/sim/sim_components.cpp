// The simulator's components: cameras that render a scenario, its ground truth, and
// truth turned into detections. The algorithms live in components/sim/core; this file turns
// their frames into messages. Scenario time is graph time since the run's origin, so cameras on
// different hosts of one run render the same instants.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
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

// The params of every simulated camera; publish_cloud and cloud_colour are sim.rgbd's only.
struct SimCameraParams {
  std::string scenario;
  std::string camera;
  std::string frame_id;
  bool publish_cloud = true;
  bool cloud_colour = true;
};

const ParamTable<SimCameraParams>& sim_camera_params() {
  using P = SimCameraParams;
  static const auto table =
      ParamTable<P>()
          .required("scenario", &P::scenario, "", "scenario file (configs/scenarios/)")
          .reads_file()
          .required("camera", &P::camera, "", "the camera's name in the scenario")
          .text("frame_id", &P::frame_id, {}, "frame id of the messages; default CAMERA_optical");
  return table;
}

const ParamTable<SimCameraParams>& sim_rgbd_params() {
  using P = SimCameraParams;
  static const auto table =
      sim_camera_params()
          .flag("publish_cloud", &P::publish_cloud,
                "publish the organized point cloud (false: depth and rgb only)")
          .flag("cloud_colour", &P::cloud_colour,
                "colour the cloud (false: xyz only, and no colour rendering unless rgb is read)");
  return table;
}

// The scenario's camera, for traffic estimates while planning. A file that does not load plans
// as a Kinect v1 at 30 Hz; `ptgraph run` then refuses it with every diagnostic.
sim::Camera planned_camera(const SimCameraParams& p) {
  files::Diagnostics ignored;
  const auto s = sim::load_scenario(p.scenario, ignored);
  if (const auto* c = s.camera(p.camera); c != nullptr && !ignored.has_errors()) return *c;
  sim::Camera fallback;
  const auto d = sim::model_defaults(sim::CameraModel::kKinect1);
  fallback.depth = d.depth;
  fallback.rgb = d.rgb;
  return fallback;
}
double pixels(const sim::Intrinsics& in) {
  return static_cast<double>(in.width) * static_cast<double>(in.height);
}

std::string frame_of(const SimCameraParams& p) {
  return p.frame_id.empty() ? p.camera + "_optical" : p.frame_id;
}

msg::CameraInfo camera_info(const sim::Intrinsics& in, std::int64_t stamp,
                            const std::string& frame) {
  msg::CameraInfo info;
  info.header().stamp_ns(stamp);
  msgs::set_frame_id(info, frame);
  info.width(static_cast<std::uint32_t>(in.width));
  info.height(static_cast<std::uint32_t>(in.height));
  info.k() = {in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1};
  info.distortion_model("none");
  return info;
}

void set(msg::Vector3& v, double x, double y, double z) {
  v.x(x);
  v.y(y);
  v.z(z);
}
void set(msg::Pose3D& p, const Eigen::Isometry3d& pose) {
  msgs::set_pose(p, pose);
}

// What every simulated camera shares: the scenario, its clock, and when frames are due.
// An rgb8 image message around pixels that are already made.
std::shared_ptr<msg::Image> rgb_image(const sim::Intrinsics& in, std::int64_t stamp,
                                      const std::string& frame, std::vector<std::uint8_t> pixels) {
  auto image = std::make_shared<msg::Image>();
  image->header().stamp_ns(stamp);
  msgs::set_frame_id(*image, frame);
  image->width(static_cast<std::uint32_t>(in.width));
  image->height(static_cast<std::uint32_t>(in.height));
  image->step(static_cast<std::uint32_t>(in.width * 3));
  image->encoding("rgb8");
  image->data() = std::move(pixels);
  return image;
}

// A frame is due at every tick of 1 / fps; frame() renders the scene at its acquisition stamp.
class SimulatedCamera : public Component {
 protected:
  // `renders` says whether this component can render the scenario's camera; `needs` what it
  // renders, for the error when it cannot.
  SimulatedCamera(Setup& setup, const SimCameraParams& p,
                  bool (*renders)(const sim::CameraSimulator&), const char* needs)
      : sim_(sim::load_scenario_or_throw(p.scenario), p.camera),
        frame_(frame_of(p)),
        origin_ns_(setup.run_origin_ns()) {
    if (!renders(sim_)) {
      throw std::invalid_argument("camera '" + sim_.camera().name + "' is a " +
                                  sim::model_name(sim_.camera().model) + ": " + needs);
    }
    setup.every(period_of(sim_.camera().fps), [this](TimeNs at, Context& ctx) {
      const auto stamp = stamp_for(at);
      const double t = scenario_time(stamp);
      if (t >= 0) frame(stamp, t, ctx);
    });
  }
  virtual void frame(std::int64_t stamp, double t, Context& ctx) = 0;

  // The acquisition stamp of the frame a tick at `at` delivers: the device's latency earlier.
  std::int64_t stamp_for(TimeNs at) const {
    return at - static_cast<std::int64_t>(std::llround(sim_.camera().latency_s * kNsPerS));
  }
  double scenario_time(std::int64_t stamp) const {
    return static_cast<double>(stamp - origin_ns_) / kNsPerS;
  }

  sim::CameraSimulator sim_;
  std::string frame_;
  std::int64_t origin_ns_;
};

constexpr Out<msg::DepthImage> kDepth{"depth"};
constexpr Out<msg::Image> kRgb{"rgb"};
constexpr Out<msg::PointCloud> kCloud{"cloud"};
constexpr Out<msg::CameraInfo> kCameraInfo{"camera_info"};
constexpr Out<msg::CameraInfo> kRgbCameraInfo{"rgb_camera_info"};

class SimRgbd final : public SimulatedCamera {
 public:
  explicit SimRgbd(Setup& setup) : SimRgbd(setup, sim_rgbd_params().from(setup.params())) {}
  SimRgbd(Setup& setup, const SimCameraParams& p)
      : SimulatedCamera(
            setup, p, [](const sim::CameraSimulator& c) { return c.has_depth() && !c.is_tof(); },
            "sim.rgbd renders kinect1 and kinect2 (use sim.tof or sim.rgb)"),
        cloud_(p.publish_cloud && !setup.output_topic(kCloud.name).empty()),
        cloud_colour_(p.cloud_colour),
        rgb_read_(!setup.output_topic(kRgb.name).empty()) {}

 private:
  void frame(std::int64_t stamp, double t, Context& ctx) override {
    const auto& cam = sim_.camera();
    const auto depth = sim_.depth(t);
    auto image = std::make_shared<msg::DepthImage>();
    image->header().stamp_ns(stamp);
    msgs::set_frame_id(*image, frame_);
    image->width(static_cast<std::uint32_t>(depth.width));
    image->height(static_cast<std::uint32_t>(depth.height));
    image->step(static_cast<std::uint32_t>(depth.width * 2));
    image->encoding("16UC1");
    image->depth_scale(0.001F);
    image->data().resize(depth.mm.size() * 2);
    for (std::size_t i = 0; i < depth.mm.size(); ++i) {  // little endian on the wire
      image->data()[2 * i] = static_cast<std::uint8_t>(depth.mm[i] & 0xFFU);
      image->data()[2 * i + 1] = static_cast<std::uint8_t>(depth.mm[i] >> 8U);
    }
    // The intrinsics first: a reader that needs them for the depth has them with the first frame.
    ctx.emit(kCameraInfo, camera_info(cam.depth, stamp, frame_));
    ctx.emit(kRgbCameraInfo, camera_info(cam.rgb, stamp, frame_));
    // Colour costs as much as depth (a Kinect v2's is FullHD): rendered only when the rgb image
    // or a coloured cloud is read.
    if (rgb_read_ || (cloud_ && cloud_colour_)) {
      auto rgb = sim_.colour(t);
      if (cloud_) ctx.emit(kCloud, cloud(depth, rgb, stamp));
      if (rgb_read_) ctx.emit(kRgb, rgb_image(cam.rgb, stamp, frame_, std::move(rgb)));
    } else if (cloud_) {
      ctx.emit(kCloud, cloud(depth, {}, stamp));
    }
    ctx.emit(kDepth, std::move(image));
  }

  // Organized, in the optical frame; each depth pixel's colour is the rgb pixel on the same ray
  // (the two share the pose in the simulator), found once per pixel when the camera is built.
  std::shared_ptr<msg::PointCloud> cloud(const sim::DepthMillimetres& depth,
                                         const std::vector<std::uint8_t>& rgb, std::int64_t stamp) {
    const auto& in = sim_.camera().depth;
    const auto& rin = sim_.camera().rgb;
    const std::size_t n = depth.mm.size();
    if (colour_of_pixel_.size() != n) {
      colour_of_pixel_.assign(n, -1);
      column_.resize(static_cast<std::size_t>(in.width));
      row_.resize(static_cast<std::size_t>(in.height));
      for (int u = 0; u < in.width; ++u)
        column_[static_cast<std::size_t>(u)] = static_cast<float>((u - in.cx) / in.fx);
      for (int v = 0; v < in.height; ++v)
        row_[static_cast<std::size_t>(v)] = static_cast<float>((v - in.cy) / in.fy);
      for (int v = 0; v < in.height; ++v) {
        for (int u = 0; u < in.width; ++u) {
          const auto ru =
              static_cast<int>(std::lround(rin.fx * column_[static_cast<std::size_t>(u)] + rin.cx));
          const auto rv =
              static_cast<int>(std::lround(rin.fy * row_[static_cast<std::size_t>(v)] + rin.cy));
          if (ru >= 0 && rv >= 0 && ru < rin.width && rv < rin.height) {
            colour_of_pixel_[static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) +
                             static_cast<std::size_t>(u)] = (rv * rin.width + ru) * 3;
          }
        }
      }
    }
    auto c = std::make_shared<msg::PointCloud>();
    c->header().stamp_ns(stamp);
    msgs::set_frame_id(*c, frame_);
    c->width(static_cast<std::uint32_t>(in.width));
    c->height(static_cast<std::uint32_t>(in.height));
    auto& x = c->points().x();
    auto& y = c->points().y();
    auto& z = c->points().z();
    x.resize(n);
    y.resize(n);
    z.resize(n);
    auto& colour = c->rgb();
    const bool coloured = !rgb.empty();  // an xyz-only cloud has no rgb at all
    if (coloured) colour.assign(n * 3, 0);
    bool dense = true;
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    for (int v = 0; v < in.height; ++v) {
      const float fy = row_[static_cast<std::size_t>(v)];
      for (int u = 0; u < in.width; ++u) {
        const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) +
                       static_cast<std::size_t>(u);
        if (depth.mm[i] == 0) {
          x[i] = y[i] = z[i] = kNaN;
          dense = false;
          continue;
        }
        const float zm = static_cast<float>(depth.mm[i]) * 0.001F;
        x[i] = column_[static_cast<std::size_t>(u)] * zm;
        y[i] = fy * zm;
        z[i] = zm;
        if (const auto from = colour_of_pixel_[i]; coloured && from >= 0) {
          std::memcpy(&colour[i * 3], &rgb[static_cast<std::size_t>(from)], 3);
        }
      }
    }
    c->is_dense(dense);
    return c;
  }

  std::vector<std::int32_t> colour_of_pixel_;  // byte offset in the rgb image, -1: outside
  std::vector<float> column_, row_;            // (u - cx) / fx and (v - cy) / fy
  bool cloud_;                                 // publish_cloud, and some topic takes the cloud
  bool cloud_colour_;                          // the cloud carries rgb
  bool rgb_read_;                              // some topic takes the rgb image
};

Contract sim_rgbd() {
  return Contract("sim.rgbd", "simulated RGB-D camera (Kinect v1 or v2) rendering a scenario")
      .output(
          kDepth,
          [](const Params& params, const InputTraffic&) {
            const auto c = planned_camera(sim_rgbd_params().from(params));
            return Traffic{kHeader + pixels(c.depth) * 2, c.fps};
          },
          "16UC1 depth in millimetres, 0 = invalid; stamp = acquisition")
      .output(
          kRgb,
          [](const Params& params, const InputTraffic&) {
            const auto c = planned_camera(sim_rgbd_params().from(params));
            return Traffic{kHeader + pixels(c.rgb) * 3, c.fps};
          },
          "rgb8 colour image")
      .output(
          kCloud,
          [](const Params& params, const InputTraffic&) {
            const auto p = sim_rgbd_params().from(params);
            const auto c = planned_camera(p);
            return Traffic{p.publish_cloud ? kHeader + pixels(c.depth) * 15 : 0, c.fps};
          },
          "organized cloud in the optical frame, xyz + rgb, NaN where depth is invalid")
      .output(
          kCameraInfo,
          [](const Params& params, const InputTraffic&) {
            return Traffic{400, planned_camera(sim_rgbd_params().from(params)).fps};
          },
          "depth intrinsics")
      .output(
          kRgbCameraInfo,
          [](const Params& params, const InputTraffic&) {
            return Traffic{400, planned_camera(sim_rgbd_params().from(params)).fps};
          },
          "colour intrinsics (a Kinect v2's 1920x1080 differ from its depth's)")
      .params(sim_rgbd_params())
      .implementation<SimRgbd>();
}

constexpr Out<msg::ToFFrame> kTofFrame{"frame"};
constexpr Out<msg::HumanSegmentation> kTruthMask{"truth_mask"};

class SimTof final : public SimulatedCamera {
 public:
  explicit SimTof(Setup& setup)
      : SimulatedCamera(
            setup, sim_camera_params().from(setup.params()),
            [](const sim::CameraSimulator& c) { return c.is_tof(); },
            "sim.tof renders tof_p100 and pmd_s3") {}

 private:
  void frame(std::int64_t stamp, double t, Context& ctx) override {
    const auto& in = sim_.camera().depth;
    const auto image = sim_.tof(t);
    auto f = std::make_shared<msg::ToFFrame>();
    f->header().stamp_ns(stamp);
    msgs::set_frame_id(*f, frame_);
    f->width(static_cast<std::uint32_t>(in.width));
    f->height(static_cast<std::uint32_t>(in.height));
    f->depth() = image.depth;
    f->amplitude() = image.amplitude;
    auto& px = f->points();
    px.x().resize(image.depth.size());
    px.y().resize(image.depth.size());
    px.z().resize(image.depth.size());
    for (int v = 0; v < in.height; ++v) {
      for (int u = 0; u < in.width; ++u) {
        const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) +
                       static_cast<std::size_t>(u);
        const float z = image.depth[i];  // NaN stays NaN
        px.x()[i] = static_cast<float>((u - in.cx) / in.fx) * z;
        px.y()[i] = static_cast<float>((v - in.cy) / in.fy) * z;
        px.z()[i] = z;
      }
    }
    ctx.emit(kTofFrame, std::move(f));
    ctx.emit(kTruthMask, truth_mask(stamp));
  }

  // The ground truth of this very frame: which person each pixel sees (its id, up to 255).
  std::shared_ptr<msg::HumanSegmentation> truth_mask(std::int64_t stamp) const {
    const auto& r = sim_.last_depth_rendering();
    const auto& in = sim_.camera().depth;
    auto m = std::make_shared<msg::HumanSegmentation>();
    m->header().stamp_ns(stamp);
    msgs::set_frame_id(*m, frame_);
    m->width(static_cast<std::uint32_t>(r.width));
    m->height(static_cast<std::uint32_t>(r.height));
    m->mask().assign(r.size(), 0);
    struct Target {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::AlignedBox3d box;
      std::uint32_t count = 0;
    };
    std::map<std::uint16_t, Target> targets;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto l = r.labels[i];
      if (!sim::label::is_person(l)) continue;
      const int u = static_cast<int>(i) % r.width, v = static_cast<int>(i) / r.width;
      const double z = r.z[i];
      auto& target = targets[l];
      const Eigen::Vector3d p((u - in.cx) / in.fx * z, (v - in.cy) / in.fy * z, z);
      target.sum += p;
      target.box.extend(p);
      ++target.count;
      m->selected().x().push_back(static_cast<float>((u - in.cx) / in.fx * z));
      m->selected().y().push_back(static_cast<float>((v - in.cy) / in.fy * z));
      m->selected().z().push_back(static_cast<float>(z));
    }
    // As the message defines it: mask value k is targets[k - 1]; target_id is the person's id.
    std::map<std::uint16_t, std::uint8_t> value_of;
    for (const auto& [id, acc] : targets) {
      if (value_of.size() == 255) break;  // a mask holds 255 people
      value_of[id] = static_cast<std::uint8_t>(value_of.size() + 1);
    }
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (const auto it = value_of.find(r.labels[i]); it != value_of.end())
        m->mask()[i] = it->second;
    }
    for (const auto& [id, acc] : targets) {
      if (value_of.count(id) == 0) continue;
      msg::SegmentedTarget target;
      target.target_id(id);
      const Eigen::Vector3d c = acc.sum / acc.count;
      set(target.centroid(), c.x(), c.y(), c.z());
      const Eigen::Vector3d extent = acc.box.sizes();
      set(target.size(), extent.x(), extent.y(), extent.z());
      target.pixel_count(acc.count);
      m->targets().push_back(target);
    }
    m->ground_truth_stamp_ns(stamp);
    m->ground_truth_age_ns(0);
    return m;
  }
};

Contract sim_tof() {
  return Contract("sim.tof", "simulated time-of-flight camera (PMD/Mesa class), depth + amplitude")
      .output(
          kTofFrame,
          [](const Params& params, const InputTraffic&) {
            const auto c = planned_camera(sim_camera_params().from(params));
            return Traffic{kHeader + pixels(c.depth) * (4 + 2 + 12), c.fps};
          },
          "depth (m, NaN = invalid), amplitude and organized points in the optical frame")
      .output(
          kTruthMask,
          [](const Params& params, const InputTraffic&) {
            const auto c = planned_camera(sim_camera_params().from(params));
            return Traffic{kHeader + pixels(c.depth) * 1.5, c.fps};
          },
          "ground truth of each frame: mask k = targets[k-1] (0: nobody), target_id = the person's "
          "id, the people's points")
      .params(sim_camera_params())
      .implementation<SimTof>();
}

constexpr Out<msg::Image> kImage{"image"};

class SimRgb final : public SimulatedCamera {
 public:
  explicit SimRgb(Setup& setup)
      : SimulatedCamera(
            setup, sim_camera_params().from(setup.params()),
            [](const sim::CameraSimulator& c) { return c.has_colour(); },
            "it has no colour sensor") {}

 private:
  void frame(std::int64_t stamp, double t, Context& ctx) override {
    const auto& in = sim_.camera().rgb;
    // The intrinsics first, as sim.rgbd: a tag detector refuses an image it has none for, so the
    // other order would lose the very first frame.
    ctx.emit(kCameraInfo, camera_info(in, stamp, frame_));
    ctx.emit(kImage, rgb_image(in, stamp, frame_, sim_.colour(t)));
  }
};

Contract sim_rgb() {
  return Contract("sim.rgb",
                  "simulated colour camera (FullHD by default) with the cube's AprilTags")
      .output(
          kImage,
          [](const Params& params, const InputTraffic&) {
            const auto c = planned_camera(sim_camera_params().from(params));
            return Traffic{kHeader + pixels(c.rgb.width > 0 ? c.rgb : c.depth) * 3, c.fps};
          },
          "rgb8 image: 3x3 optical blur and sensor noise")
      .output(
          kCameraInfo,
          [](const Params& params, const InputTraffic&) {
            return Traffic{400, planned_camera(sim_camera_params().from(params)).fps};
          },
          "intrinsics")
      .params(sim_camera_params())
      .implementation<SimRgb>();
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

PTG_REGISTER_COMPONENT(sim_rgbd)
PTG_REGISTER_COMPONENT(sim_tof)
PTG_REGISTER_COMPONENT(sim_rgb)
PTG_REGISTER_COMPONENT(sim_truth)
PTG_REGISTER_COMPONENT(sim_detections)

}  // namespace ptg::component
