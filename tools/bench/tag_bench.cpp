// marker.tag_detector's core against libapriltag, side by side in one run, on simulated
// FullHD frames of the robot's cube 0.5 to 5 m from the camera (configs/scenarios/
// marker_bench.yaml, camera marker_cam): six stretches of 10 consecutive 30 fps frames, at cube
// distances 0.5, 1.4, 2.3, 3.2, 4.1 and 5.0 m, rendered and converted to gray before timing. Rows:
// - the reference: libapriltag on the full frame at apriltag_detector_create's defaults
//   (quad_decimate 2, one thread, 2 corrected bits), no pose;
// - ours, a full scan of every frame: libapriltag's settings plus IPPE poses and covariances, with
//   quad_sigma 0 (libapriltag's) and 0.8 (ours: apriltag.h's advice for noisy images; the
//   simulator's camera noise, like a real camera's, makes libapriltag segment a lot of noise);
// - ours with region-of-interest tracking (seed 004 section 4.0.1), a full scan every 30 frames,
//   with both sigmas. The last of these is our default configuration;
// - the whole per-image cost of the marker.tag_detector component: the default detector on the
//   rgb8 frame it receives (only what it searches is turned gray); the same after turning the
//   whole frame gray; and that conversion alone;
// - the people detector that shares a camera's host (lab_mobile_robot.yaml: kinect{i}'s people
//   and tags detectors on client1), detector.ground_based's core on 640x480 organized clouds of
//   configs/scenarios/lab.yaml's kinect1 (a fixed Kinect v1, three people), as sim.rgbd makes
//   them and the component runs it (floor z = 0 through the camera's pose, its defaults): six
//   stretches of 10 frames from t = 5 s, without a classifier (as the graphs run it) and with
//   PCL's HOG + SVM (seed 004's OpenPTrack; when ../shared/data/pcl has its file).
// Each run plays the whole sequence in order (tracking needs it); times are per frame, the
// sequence's median and 90th percentile divided by its length. The detection rate of each row is
// printed beside it. Goals: >= 5x faster than the reference at the same rate, and (seed 004's
// condition for a consistent camera registration) faster than the people detector on the same
// host: the people / tag ratio printed last must be above 1.
//
// Three runs on the 2-core development machine: libapriltag 49.4-51.6 ms, ours by default
// 1.43-1.48 ms (34-36x), the component's whole cost on the rgb8 1.49-1.55 ms (the whole frame
// turned gray first 1.78-1.86 ms); the people detector 2.07-2.50 ms without HOG, 2.98-3.10 ms
// with it: people / tag 1.37-1.67 and 1.99.
//
//   build/release/tools/bench/ptg_bench_tag
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "components/detector/core/ground_based.hpp"
#include "components/detector/hog_classifier.hpp"
#include "components/marker/core/tag_detector.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/motion.hpp"
#include "components/sim/scenario_file.hpp"
#include "tools/bench/harness.hpp"

namespace {

using ptg::marker::CameraIntrinsics;
using ptg::marker::TagDetector;
using ptg::marker::TagDetectorConfig;

struct Sequence {
  int width = 0, height = 0;
  std::vector<std::vector<std::uint8_t>> rgb;  // what marker.tag_detector receives
  std::vector<std::vector<std::uint8_t>> gray;
  std::vector<double> distance_m;  // camera to cube centre, per frame
};

// The scenario time at which the cube centre is `d` from the camera on the robot's first leg.
double time_at_distance(const ptg::sim::Motion& motion, const Eigen::Vector3d& camera, double d) {
  double lo = 0, hi = 9.0;  // the first leg: 4.66 m at 0.5 m/s
  const auto distance = [&](double t) {
    return (motion.robot(t)->marker.translation() - camera).norm();
  };
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (distance(mid) < d ? lo : hi) = mid;
  }
  return lo;
}

Sequence render(const ptg::sim::Scenario& scenario) {
  ptg::sim::CameraSimulator sim(scenario, "marker_cam");
  const ptg::sim::Motion motion(scenario);
  const Eigen::Vector3d camera = sim.camera().pose.translation();
  Sequence s;
  s.width = sim.camera().rgb.width;
  s.height = sim.camera().rgb.height;
  const double fps = sim.camera().fps;
  for (const double d : {0.5, 1.4, 2.3, 3.2, 4.1, 5.0}) {
    const double start = time_at_distance(motion, camera, d);
    for (int k = 0; k < 10; ++k) {
      const double t = start + k / fps;
      const auto rgb = sim.colour(t);
      std::vector<std::uint8_t> gray(static_cast<std::size_t>(s.width) *
                                     static_cast<std::size_t>(s.height));
      ptg::marker::rgb_to_gray(rgb, s.width, s.height, gray);
      s.rgb.push_back(rgb);
      s.gray.push_back(std::move(gray));
      s.distance_m.push_back((motion.robot(t)->marker.translation() - camera).norm());
    }
  }
  return s;
}

// What detector.ground_based receives from sim.rgbd on the same host: organized clouds of a
// fixed Kinect v1 (lab.yaml's kinect1, with people walking), xyz in the optical frame, NaN where
// there is no depth, the colour of each pixel for the HOG stage (a Kinect v1's colour and depth
// share the intrinsics and the size in the simulator).
struct Clouds {
  int width = 0, height = 0;
  std::vector<std::vector<float>> x, y, z;
  std::vector<std::vector<std::uint8_t>> rgb;
  std::vector<std::vector<Eigen::Vector2d>> truth;  // the people present, on the world's floor
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();

  ptg::detection::CloudView view(std::size_t f) const {
    return {width, height, x[f].data(), y[f].data(), z[f].data(), rgb[f].data()};
  }
  // The world's floor (z = 0) seen from the camera, as detector.ground_based takes it from the
  // camera's pose.
  ptg::detection::GroundPlane floor() const {
    return {world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ(),
            world_T_camera.translation().z()};
  }
};

// Six stretches of 10 consecutive frames across the scenario, as many frames as the tag sequence.
Clouds render_clouds(const ptg::sim::Scenario& scenario, const std::string& camera) {
  ptg::sim::CameraSimulator sim(scenario, camera);
  const auto& k = sim.camera().depth;
  Clouds c;
  c.width = k.width;
  c.height = k.height;
  c.world_T_camera = sim.camera().pose;
  const std::size_t n = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (const double start : {5.0, 14.0, 23.0, 32.0, 41.0, 50.0}) {
    for (int f = 0; f < 10; ++f) {
      const double t = start + f / sim.camera().fps;
      const auto depth = sim.depth(t);
      auto colour = sim.colour(t);
      if (colour.size() != 3 * n) colour.assign(3 * n, 0);
      std::vector<float> x(n), y(n), z(n);
      for (int v = 0; v < k.height; ++v) {
        for (int u = 0; u < k.width; ++u) {
          const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
                         static_cast<std::size_t>(u);
          if (depth.mm[i] == 0) {
            x[i] = y[i] = z[i] = kNaN;
            continue;
          }
          const double zm = depth.mm[i] * 0.001;
          x[i] = static_cast<float>((u - k.cx) / k.fx * zm);
          y[i] = static_cast<float>((v - k.cy) / k.fy * zm);
          z[i] = static_cast<float>(zm);
        }
      }
      c.x.push_back(std::move(x));
      c.y.push_back(std::move(y));
      c.z.push_back(std::move(z));
      c.rgb.push_back(std::move(colour));
      std::vector<Eigen::Vector2d> present;
      for (const auto& p : sim.motion().people(t)) {
        if (p.present) present.push_back(p.xy);
      }
      c.truth.push_back(std::move(present));
    }
  }
  return c;
}

// libapriltag exactly as apriltag_detector_create leaves it, tag36h11 added as apriltag.h does.
class Reference {
 public:
  Reference()
      : family_(tag36h11_create(), tag36h11_destroy),
        detector_(apriltag_detector_create(), apriltag_detector_destroy) {
    apriltag_detector_add_family(detector_.get(), family_.get());
  }
  int detect(std::vector<std::uint8_t>& gray, int width, int height) {
    image_u8_t image{width, height, width, gray.data()};
    zarray_t* found = apriltag_detector_detect(detector_.get(), &image);
    const int n = zarray_size(found);
    apriltag_detections_destroy(found);
    return n;
  }

 private:
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family_;
  std::unique_ptr<apriltag_detector_t, void (*)(apriltag_detector_t*)> detector_;
};

struct Rate {
  std::size_t frames_with_tags = 0, tags = 0;
};

std::string describe(const std::string& name, const Rate& r, std::size_t frames) {
  char text[160];
  std::snprintf(text, sizeof text, "%s [%zu/%zu, %.2f/frame]", name.c_str(), r.frames_with_tags,
                frames, static_cast<double>(r.tags) / static_cast<double>(frames));
  return text;
}

// One run = the whole sequence in order; the figures per frame.
ptg::bench::Measurement per_frame(const std::string& name, std::size_t frames,
                                  const std::function<void()>& run) {
  auto m = ptg::bench::measure(name, run, 0, std::chrono::milliseconds(1000));
  m.median_us /= static_cast<double>(frames);
  m.p90_us /= static_cast<double>(frames);
  return m;
}

}  // namespace

int main() {
  const auto scenario = ptg::sim::load_scenario_or_throw(std::filesystem::path(PTG_SOURCE_DIR) /
                                                         "configs/scenarios/marker_bench.yaml");
  std::printf("rendering the sequence...\n");
  Sequence seq = render(scenario);
  const std::size_t n = seq.gray.size();
  std::printf("%zu frames %dx%d, cube at", n, seq.width, seq.height);
  for (std::size_t k = 0; k < n; k += 10) std::printf(" %.2f", seq.distance_m[k]);
  std::printf(" m (first frame of each stretch)\n");
  // The people detector's clouds too, before anything is timed.
  const std::filesystem::path source(PTG_SOURCE_DIR);
  const auto lab = ptg::sim::load_scenario_or_throw(source / "configs/scenarios/lab.yaml");
  std::printf("rendering lab.yaml kinect1's clouds...\n");
  const Clouds clouds = render_clouds(lab, "kinect1");
  std::printf("%zu clouds %dx%d\n", clouds.x.size(), clouds.width, clouds.height);

  const auto& cam = scenario.cameras.front();
  CameraIntrinsics k;
  k.fx = cam.rgb.fx;
  k.fy = cam.rgb.fy;
  k.cx = cam.rgb.cx;
  k.cy = cam.rgb.cy;
  k.width = seq.width;
  k.height = seq.height;
  TagDetectorConfig defaults;  // ours: decimate 2, sigma 0.8, ROI with a full scan every 30
  defaults.tag_size_m = scenario.robot->marker.tag_size_m;

  // One pass for the detection rate (and the tags per distance stretch), then the timed runs.
  Reference reference;
  Rate rate_ref;
  std::vector<int> ref_per_frame(n);
  for (std::size_t f = 0; f < n; ++f) {
    ref_per_frame[f] = reference.detect(seq.gray[f], seq.width, seq.height);
    rate_ref.frames_with_tags += ref_per_frame[f] > 0;
    rate_ref.tags += static_cast<std::size_t>(ref_per_frame[f]);
  }
  std::printf("%-40s tags per stretch:", "libapriltag");
  for (std::size_t f = 0; f < n; f += 10) {
    int stretch = 0;
    for (std::size_t g = f; g < f + 10 && g < n; ++g) stretch += ref_per_frame[g];
    std::printf(" %d", stretch);
  }
  std::printf("\n");
  std::vector<ptg::bench::Measurement> rows;
  rows.push_back(per_frame(describe("libapriltag full frame, its defaults", rate_ref, n), n, [&] {
    for (auto& g : seq.gray) ptg::bench::keep(reference.detect(g, seq.width, seq.height));
  }));
  const auto ours = [&](const std::string& name, int full_scan_every, double sigma) {
    auto config = defaults;
    config.full_scan_every = full_scan_every;
    config.sigma = sigma;
    TagDetector detector(config, k);
    Rate rate;
    std::string per_stretch;
    std::size_t stretch = 0;
    for (std::size_t f = 0; f < n; ++f) {
      const auto m = detector.detect(seq.gray[f], seq.width, seq.height).size();
      rate.frames_with_tags += m > 0;
      rate.tags += m;
      stretch += m;
      if (f % 10 == 9) per_stretch += " " + std::to_string(std::exchange(stretch, 0));
    }
    const auto& st = detector.stats();
    std::printf("%-40s tags per stretch:%s; %llu full scans (%llu after an ROI miss), %llu ROI\n",
                name.c_str(), per_stretch.c_str(), static_cast<unsigned long long>(st.full_scans),
                static_cast<unsigned long long>(st.roi_misses),
                static_cast<unsigned long long>(st.roi_scans));
    rows.push_back(per_frame(describe(name, rate, n), n, [&] {
      detector.reset();
      for (const auto& g : seq.gray) ptg::bench::keep(detector.detect(g, seq.width, seq.height));
    }));
  };
  ours("ours, full every frame, sigma 0", 1, 0.0);
  ours("ours, full every frame, sigma 0.8", 1, 0.8);
  ours("ours, ROI, full every 30, sigma 0", 30, 0.0);
  ours("ours, ROI, full every 30, sigma 0.8", 30, 0.8);

  std::vector<std::uint8_t> gray(static_cast<std::size_t>(seq.width) *
                                 static_cast<std::size_t>(seq.height));
  // What marker.tag_detector costs per image: our default detector on the rgb8 it receives,
  // which turns gray only what it searches (the whole frame every 10th, the regions of interest
  // between); and, for comparison, the whole frame turned gray first.
  const auto rgb_view = [&](const std::vector<std::uint8_t>& rgb) {
    return ptg::marker::ImageView{rgb, seq.width, seq.height,
                                  3 * static_cast<std::size_t>(seq.width),
                                  ptg::marker::PixelFormat::kRgb8};
  };
  const std::size_t tag_row = rows.size();
  {
    TagDetector detector(defaults, k);
    Rate rate;
    for (const auto& rgb : seq.rgb) {
      const auto m = detector.detect(rgb_view(rgb)).size();
      rate.frames_with_tags += m > 0;
      rate.tags += m;
    }
    rows.push_back(per_frame(describe("ours default on the rgb8 (the component)", rate, n), n, [&] {
      detector.reset();
      for (const auto& rgb : seq.rgb) ptg::bench::keep(detector.detect(rgb_view(rgb)));
    }));
  }
  {
    TagDetector detector(defaults, k);
    Rate rate;
    for (const auto& rgb : seq.rgb) {
      ptg::marker::rgb_to_gray(rgb, seq.width, seq.height, gray);
      const auto m = detector.detect(gray, seq.width, seq.height).size();
      rate.frames_with_tags += m > 0;
      rate.tags += m;
    }
    rows.push_back(per_frame(describe("whole frame to gray, then ours default", rate, n), n, [&] {
      detector.reset();
      for (const auto& rgb : seq.rgb) {
        ptg::marker::rgb_to_gray(rgb, seq.width, seq.height, gray);
        ptg::bench::keep(detector.detect(gray, seq.width, seq.height));
      }
    }));
  }
  rows.push_back(ptg::bench::measure("rgb8 -> gray alone", [&] {
    ptg::marker::rgb_to_gray(seq.rgb.front(), seq.width, seq.height, gray);
    ptg::bench::keep(gray);
  }));

  // The people detector on the same host, as detector.ground_based runs it: the floor from the
  // camera's pose, the component's defaults, the intrinsics fitted from the cloud; the graphs
  // run it without a classifier, seed 004's OpenPTrack with PCL's HOG (when ../shared has it).
  const auto svm = source / "../shared/data/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  std::vector<std::pair<std::string, double>> people_rows;
  const auto people = [&](const std::string& name, ptg::detection::HogClassifier* hog) {
    ptg::detection::GroundBasedDetector detector(ptg::detection::GroundBasedConfig{},
                                                 clouds.floor());
    // The component fits them only for the classifier; without one the detector fits its own.
    const auto intrinsics = hog != nullptr ? ptg::detection::intrinsics_from_cloud(clouds.view(0))
                                           : ptg::detection::Intrinsics{};
    const auto detect = [&](std::size_t f) {
      const auto view = clouds.view(f);
      ptg::detection::WindowClassifier score;
      if (hog != nullptr) {
        hog->set_image(view.width, view.height, view.rgb);
        score = [hog](const ptg::detection::PersonWindow& w) { return hog->evaluate(w); };
      }
      return detector.detect(view, intrinsics, score);
    };
    const std::size_t frames = clouds.x.size();
    Rate rate;
    std::size_t near_truth = 0;
    std::string per_stretch;
    std::size_t stretch = 0;
    for (std::size_t f = 0; f < frames; ++f) {
      const auto found = detect(f);
      rate.frames_with_tags += !found.empty();
      rate.tags += found.size();
      stretch += found.size();
      for (const auto& p : found) {
        const Eigen::Vector2d at = (clouds.world_T_camera * p.bottom).head<2>();
        for (const auto& t : clouds.truth[f]) {
          if ((t - at).norm() < 0.3) {
            ++near_truth;
            break;
          }
        }
      }
      if (f % 10 == 9) per_stretch += " " + std::to_string(std::exchange(stretch, 0));
    }
    std::printf("%-40s people per stretch:%s; %zu of %zu within 0.3 m of a person present\n",
                name.c_str(), per_stretch.c_str(), near_truth, rate.tags);
    rows.push_back(per_frame(describe(name, rate, frames), frames, [&] {
      for (std::size_t f = 0; f < frames; ++f) ptg::bench::keep(detect(f));
    }));
    people_rows.emplace_back(name, rows.back().median_us);
  };
  people("people, lab kinect1, no HOG (the graphs)", nullptr);
  if (std::filesystem::exists(svm)) {
    ptg::detection::HogClassifier hog(svm);
    people("people, lab kinect1, PCL's HOG (seed 004)", &hog);
  } else {
    std::printf("no %s: the row with the HOG stage is left out\n", svm.c_str());
  }

  ptg::bench::print_table(
      "per frame, one thread: marker.tag_detector on 1920x1080 rgb of marker_bench.yaml's "
      "marker_cam, cube 0.5-5 m; detector.ground_based on 640x480 clouds of lab.yaml's kinect1",
      rows);
  // The goal: the tag detector is faster than the people detector it shares a host with.
  std::printf("\npeople detector / tag detector (ours default on the rgb8), per frame:\n");
  for (const auto& [name, us] : people_rows) {
    std::printf("  %-52s %8.2f\n", name.c_str(), us / rows[tag_row].median_us);
  }
  return 0;
}
