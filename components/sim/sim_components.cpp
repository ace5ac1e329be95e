// The simulator's cameras (sim.rgbd, sim.tof, sim.rgb): they render a scenario. Its ground truth
// and the detections made from it are in sim_truth_components.cpp. The algorithms live in
// components/sim/core; this file turns their frames into messages. Scenario time is graph time
// since the run's origin, so cameras on different hosts of one run render the same instants.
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

}  // namespace

PTG_REGISTER_COMPONENT(sim_rgbd)
PTG_REGISTER_COMPONENT(sim_tof)
PTG_REGISTER_COMPONENT(sim_rgb)

}  // namespace ptg::component
