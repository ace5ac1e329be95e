// detector.ground_based's core against PCL's GroundBasedPeopleDetectionApp (the reference) on
// the same clouds with the same ground plane and parameters, in one run: PCL's five_people.pcd
// (real Kinect v1, five people) and simulated Kinect v1 clouds of the demo scenario. Both run the
// same HOG + SVM classifier (PCL's PersonClassifier) on every person cluster. Prints the time per
// cloud of each, the ratio, and whether the detections are the same (each of ours within 0.1 m of
// one of PCL's on the floor and as many). Goal: at least 3x faster.
//
//   build/release/tools/bench/ptg_bench_ground_based [PCD_FILE]
//
// PCL's app changes its input cloud in place, so each of its runs gets a fresh copy, made
// outside the timed part. One thread for both.
#include <pcl/io/pcd_io.h>
#include <pcl/people/ground_based_people_detection_app.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "components/detector/core/ground_based.hpp"
#include "components/detector/hog_classifier.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/scenario_file.hpp"
#include "tools/bench/harness.hpp"

namespace {

namespace fs = std::filesystem;
using Point = pcl::PointXYZRGBA;
using ptg::detection::GroundPlane;

struct Input {
  std::string name;
  pcl::PointCloud<Point> cloud;
  std::vector<float> x, y, z;
  std::vector<std::uint8_t> rgb;
  GroundPlane ground;  // ours: normal up, camera above
  Eigen::Matrix3f intrinsics;
  // Simulated only: the camera's pose and where the people stand (world, floor).
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> truth;
};

void fill_arrays(Input& in) {
  const auto n = in.cloud.size();
  in.x.resize(n);
  in.y.resize(n);
  in.z.resize(n);
  in.rgb.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = in.cloud[i];
    in.x[i] = p.x;
    in.y[i] = p.y;
    in.z[i] = p.z;
    in.rgb[3 * i] = p.r;
    in.rgb[3 * i + 1] = p.g;
    in.rgb[3 * i + 2] = p.b;
  }
}

Input five_people(const fs::path& file) {
  Input in;
  in.name = file.filename().string();
  if (pcl::io::loadPCDFile(file.string(), in.cloud) != 0) return in;
  // ../shared/data/README.md: PCL's test plane and intrinsics.
  const Eigen::Vector3d n(-0.0103586, 0.997011, 0.0765573);
  in.ground = {-n / n.norm(), 1.26614 / n.norm()};
  in.intrinsics << 525, 0, 319.5, 0, 525, 239.5, 0, 0, 1;
  fill_arrays(in);
  return in;
}

// The demo's kinect_a at scenario time t, colour mapped onto the depth pixels as sim.rgbd does
// for a Kinect v1 (same intrinsics for both).
Input simulated(const fs::path& scenario_file, double t) {
  const auto scenario = ptg::sim::load_scenario_or_throw(scenario_file);
  ptg::sim::CameraSimulator camera(scenario, "kinect_a");
  const auto depth = camera.depth(t);
  const auto colour = camera.colour(t);
  const auto& k = camera.camera().depth;
  Input in;
  in.name = "demo kinect_a t=" + std::to_string(static_cast<int>(t)) + " s";
  in.cloud.resize(static_cast<std::size_t>(depth.width) * static_cast<std::size_t>(depth.height));
  in.cloud.width = static_cast<std::uint32_t>(depth.width);
  in.cloud.height = static_cast<std::uint32_t>(depth.height);
  in.cloud.is_dense = false;
  const bool same_size = colour.size() == 3 * in.cloud.size();
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const auto i = static_cast<std::size_t>(v * depth.width + u);
      auto& p = in.cloud[i];
      const double z = depth.mm[i] * 0.001;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      p.x = depth.mm[i] == 0 ? nan : static_cast<float>((u - k.cx) / k.fx * z);
      p.y = depth.mm[i] == 0 ? nan : static_cast<float>((v - k.cy) / k.fy * z);
      p.z = depth.mm[i] == 0 ? nan : static_cast<float>(z);
      if (same_size) {
        p.r = colour[3 * i];
        p.g = colour[3 * i + 1];
        p.b = colour[3 * i + 2];
      }
    }
  }
  const auto& pose = camera.camera().pose;
  in.world_T_camera = pose;
  for (const auto& p : camera.motion().people(t)) {
    if (p.present) in.truth.push_back(p.xy);
  }
  in.ground = {pose.linear().transpose() * Eigen::Vector3d::UnitZ(), pose.translation().z()};
  in.intrinsics << static_cast<float>(k.fx), 0, static_cast<float>(k.cx), 0,
      static_cast<float>(k.fy), static_cast<float>(k.cy), 0, 0, 1;
  fill_arrays(in);
  return in;
}

double now_us() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

ptg::bench::Measurement summarise(std::string name, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  return {std::move(name), us[us.size() / 2], us[us.size() * 9 / 10], us.size(), 0};
}

void compare(const Input& in, const fs::path& svm_file, double min_confidence) {
  constexpr int kRuns = 30;
  pcl::people::PersonClassifier<pcl::RGB> pcl_classifier;
  pcl_classifier.loadSVMFromFile(svm_file.string());
  // PCL's plane: the same, in its sign convention (either works for it).
  Eigen::VectorXf pcl_ground(4);
  pcl_ground << static_cast<float>(in.ground.normal.x()), static_cast<float>(in.ground.normal.y()),
      static_cast<float>(in.ground.normal.z()), static_cast<float>(in.ground.d);

  std::vector<double> pcl_us;
  std::vector<Eigen::Vector3f> pcl_people;
  for (int r = 0; r < kRuns + 3; ++r) {
    pcl::PointCloud<Point>::Ptr copy(new pcl::PointCloud<Point>(in.cloud));
    pcl::people::GroundBasedPeopleDetectionApp<Point> app;
    app.setVoxelSize(0.06F);
    app.setIntrinsics(in.intrinsics);
    app.setClassifier(pcl_classifier);
    app.setPersonClusterLimits(1.3F, 2.3F, 0.1F, 8.0F);
    app.setGround(pcl_ground);
    app.setInputCloud(copy);
    std::vector<pcl::people::PersonCluster<Point>> clusters;
    const double t0 = now_us();
    app.compute(clusters);
    const double t1 = now_us();
    if (r >= 3) pcl_us.push_back(t1 - t0);
    pcl_people.clear();
    for (auto& c : clusters) {
      if (c.getPersonConfidence() > min_confidence) pcl_people.push_back(c.getTBottom());
    }
  }

  ptg::detection::GroundBasedConfig config;
  config.min_height_m = 1.3;  // PCL's
  config.max_range_m = 50;    // PCL's fov limit
  config.top_margin_px = 0;   // PCL has no such check
  config.min_confidence = min_confidence;
  ptg::detection::GroundBasedDetector ours(config, in.ground);
  ptg::detection::HogClassifier hog(svm_file);
  const ptg::detection::CloudView view{static_cast<int>(in.cloud.width),
                                       static_cast<int>(in.cloud.height),
                                       in.x.data(),
                                       in.y.data(),
                                       in.z.data(),
                                       in.rgb.data()};
  const ptg::detection::Intrinsics k{in.intrinsics(0, 0), in.intrinsics(1, 1), in.intrinsics(0, 2),
                                     in.intrinsics(1, 2)};
  std::vector<double> ours_us, ours_geometry_us;
  std::vector<ptg::detection::PersonDetection> found;
  for (int r = 0; r < kRuns + 3; ++r) {
    const double t0 = now_us();
    hog.set_image(view.width, view.height, view.rgb);
    found = ours.detect(view, k,
                        [&](const ptg::detection::PersonWindow& w) { return hog.evaluate(w); });
    const double t1 = now_us();
    const auto clusters = ours.detect(view, k);
    const double t2 = now_us();
    ptg::bench::keep(clusters);
    if (r >= 3) {
      ours_us.push_back(t1 - t0);
      ours_geometry_us.push_back(t2 - t1);
    }
  }

  std::size_t matched = 0;
  for (const auto& p : found) {
    const bool near = std::any_of(pcl_people.begin(), pcl_people.end(), [&](const auto& q) {
      return (p.bottom.cast<float>() - q).norm() < 0.1F;
    });
    matched += near ? 1 : 0;
  }
  const bool same = matched == found.size() && found.size() == pcl_people.size();
  if (!in.truth.empty()) {
    // Against the simulator's truth: people found within 0.3 m on the floor, and the rest.
    const auto count = [&](const std::vector<Eigen::Vector3d>& bottoms) {
      int hits = 0;
      for (const auto& b : bottoms) {
        const Eigen::Vector2d w = (in.world_T_camera * b).head<2>();
        hits += std::any_of(in.truth.begin(), in.truth.end(),
                            [&](const auto& t) { return (t - w).norm() < 0.3; })
                    ? 1
                    : 0;
      }
      return std::to_string(hits) + " true, " + std::to_string(bottoms.size() - hits) + " false";
    };
    std::vector<Eigen::Vector3d> pcl_b, ours_b;
    for (const auto& q : pcl_people) pcl_b.push_back(q.cast<double>());
    for (const auto& p : found) ours_b.push_back(p.bottom);
    std::printf(
        "\n%s: %zu people in the scene; PCL %s; ours %s (PCL measures height at the "
        "lowest camera y, wrong for this camera tilted %.0f degrees)",
        in.name.c_str(), in.truth.size(), count(pcl_b).c_str(), count(ours_b).c_str(),
        std::asin(-in.world_T_camera.linear().col(2).z()) * 180 / 3.14159265358979);
  }
  ptg::bench::print_table(
      in.name + ": PCL " + std::to_string(pcl_people.size()) + " people, ours " +
          std::to_string(found.size()) + " (" + std::to_string(matched) +
          " within 0.1 m of PCL's): " + (same ? "same detections" : "DIFFERENT detections"),
      {summarise("PCL GroundBasedPeopleDetectionApp (with HOG)", pcl_us),
       summarise("ours (same HOG)", ours_us),
       summarise("ours without the HOG stage", ours_geometry_us)});
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path source(PTG_SOURCE_DIR);
  const fs::path data = source / "../shared/data/pcl";
  const fs::path pcd = argc > 1 ? fs::path(argv[1]) : data / "five_people.pcd";
  const fs::path svm = data / "trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  if (!fs::exists(svm)) {
    std::fprintf(stderr, "ptg_bench_ground_based: %s is absent (../shared/data)\n", svm.c_str());
    return 1;
  }
  std::printf(
      "detector.ground_based vs PCL 1.13 GroundBasedPeopleDetectionApp, one thread; "
      "voxel 0.06 m, heights 1.3-2.3 m, the same ground plane for both\n");
  if (fs::exists(pcd)) {
    const auto in = five_people(pcd);
    if (in.cloud.empty()) {
      std::fprintf(stderr, "ptg_bench_ground_based: cannot read %s\n", pcd.c_str());
      return 1;
    }
    compare(in, svm, -1.5);  // PCL's test threshold
  } else {
    std::printf("(%s absent: only simulated clouds)\n", pcd.c_str());
  }
  // Rendered people do not look like the HOG's training images: every cluster is kept there
  // (threshold -inf for both), so the comparison is of the clusters.
  for (const double t : {5.0, 17.0, 29.0}) {
    compare(simulated(source / "configs/scenarios/demo.yaml", t), svm,
            -std::numeric_limits<double>::infinity());
  }
  return 0;
}
