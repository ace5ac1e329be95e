// detector.users' core on one core, the OR's people as its kinect1 sees them (the simulator's
// Kinect v1, 640 x 480, and Kinect v2, 512 x 424, at that pose), 30 frames to learn the
// background and then the measured ones at 30 Hz. The time per frame side by side: each user
// sampled on the image grid with the statistical outlier removal (k = 50, alpha = 1) in a window
// of samples (what runs); voxelized with the removal on a k-d tree (the reference, PCL's method);
// voxelized with PCL's StatisticalOutlierRemoval; and sampled without removal (the rest of the
// pipeline). Then how far each removal decides like PCL's on the same clouds: the points one keeps
// and the other removes. The same on a real cloud, PCL's five_people.pcd (../shared/data, skipped
// with a line when absent) sampled every 4th pixel. Figures, not assertions.
//
//   build/release/tools/bench/ptg_bench_users [FRAMES [WINDOW]]
//
// FRAMES measured (default 300: 10 s of the scenario); WINDOW the window's radius in samples
// (default detector.users' sor_window, 4: 13 x 13).
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "components/detector/core/user_segmentation.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/scenario.hpp"
#include "components/sim/scenario_file.hpp"
#include "components/util/core/kd_tree.hpp"
#include "components/util/core/organised_outlier_removal.hpp"
#include "tools/bench/harness.hpp"

namespace {

namespace fs = std::filesystem;
using ptg::detection::DepthFrame;
using ptg::detection::GroundPlane;
using ptg::detection::UserConfig;
using ptg::detection::UserSegmenter;
using Clock = std::chrono::steady_clock;

constexpr int kLearning = 30;
constexpr double kFps = 30.0;
constexpr int kK = 50;
constexpr double kAlpha = 1.0;

// kinect1 of the OR with `model`'s sensor, rendered frame by frame from t = 0 at 30 Hz.
class Sequence {
 public:
  Sequence(ptg::sim::Scenario scenario, ptg::sim::CameraModel model)
      : sim_(with_model(std::move(scenario), model), "kinect1") {
    const auto& k = sim_.camera().depth;
    name = std::string(ptg::sim::model_name(model)) + " " + std::to_string(k.width) + "x" +
           std::to_string(k.height);
    const auto& pose = sim_.camera().pose;
    floor = {pose.linear().transpose() * Eigen::Vector3d::UnitZ(), pose.translation().z()};
  }
  DepthFrame frame(int f) {
    const auto& k = sim_.camera().depth;
    const auto depth = sim_.depth(f / kFps);
    DepthFrame out{depth.width, depth.height, {}, k.fx, k.fy, k.cx, k.cy};
    out.metres.resize(depth.mm.size());
    for (std::size_t i = 0; i < depth.mm.size(); ++i) {
      out.metres[i] = depth.mm[i] == 0 ? 0.0F : static_cast<float>(depth.mm[i]) * 0.001F;
    }
    return out;
  }

  std::string name;
  GroundPlane floor;

 private:
  static ptg::sim::Scenario with_model(ptg::sim::Scenario scenario, ptg::sim::CameraModel model) {
    auto& camera = *std::find_if(scenario.cameras.begin(), scenario.cameras.end(),
                                 [](const auto& c) { return c.name == "kinect1"; });
    const auto defaults = ptg::sim::model_defaults(model);
    camera.model = model;
    camera.depth = defaults.depth;
    camera.rgb = defaults.rgb;
    camera.min_range_m = defaults.min_range_m;
    camera.max_range_m = defaults.max_range_m;
    return scenario;
  }
  ptg::sim::CameraSimulator sim_;
};

double elapsed_us(Clock::time_point since) {
  return std::chrono::duration<double, std::micro>(Clock::now() - since).count();
}

ptg::bench::Measurement summary(std::string name, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  return {std::move(name), us[us.size() / 2], us[us.size() * 9 / 10], us.size(), 0};
}

// PCL's filter on a copy of `cloud`; the kept points in order.
std::vector<Eigen::Vector3f> pcl_sor(const std::vector<Eigen::Vector3f>& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->reserve(cloud.size());
  for (const auto& p : cloud) in->push_back({p.x(), p.y(), p.z()});
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setMeanK(kK);
  sor.setStddevMulThresh(kAlpha);
  sor.setInputCloud(in);
  pcl::PointCloud<pcl::PointXYZ> out;
  sor.filter(out);
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(out.size());
  for (const auto& p : out) kept.emplace_back(p.x, p.y, p.z);
  return kept;
}

// Points of `cloud` kept by exactly one of `a` and `b` (each in the cloud's order).
struct Agreement {
  std::size_t points = 0, removed_a = 0, removed_b = 0, differ = 0;
  void add(const std::vector<Eigen::Vector3f>& cloud, const std::vector<Eigen::Vector3f>& a,
           const std::vector<Eigen::Vector3f>& b) {
    const auto key = [](const Eigen::Vector3f& p) { return std::tuple(p.x(), p.y(), p.z()); };
    std::map<std::tuple<float, float, float>, int> seen;
    for (const auto& p : a) seen[key(p)] |= 1;
    for (const auto& p : b) seen[key(p)] |= 2;
    points += cloud.size();
    removed_a += cloud.size() - a.size();
    removed_b += cloud.size() - b.size();
    for (const auto& p : cloud) {
      const auto it = seen.find(key(p));
      const int mask = it == seen.end() ? 0 : it->second;
      differ += mask == 1 || mask == 2 ? 1 : 0;
    }
  }
  void print(const char* a, const char* b) const {
    std::printf(
        "  %-34s %8zu points, %s removes %zu, %s removes %zu, decided apart: %zu (%.3f%%)\n",
        (std::string(a) + " vs " + b).c_str(), points, a, removed_a, b, removed_b, differ,
        points > 0 ? 100.0 * static_cast<double>(differ) / static_cast<double>(points) : 0.0);
  }
};

void run(Sequence s, int measured, int window_radius) {
  UserConfig window_config;  // what detector.users runs
  window_config.sor_window = window_radius;
  UserConfig tree_config;
  tree_config.sor_search = UserConfig::OutlierSearch::kVoxelKdTree;
  UserConfig samples_config = window_config;
  samples_config.sor_k = 0;
  UserConfig voxels_config = tree_config;
  voxels_config.sor_k = 0;
  UserSegmenter window(window_config, s.floor);
  UserSegmenter tree(tree_config, s.floor);
  UserSegmenter samples(samples_config, s.floor);
  UserSegmenter voxels(voxels_config, s.floor);
  std::vector<double> window_us, tree_us, pcl_us, none_us;
  std::size_t users = 0, points = 0, frames_apart = 0;
  Agreement window_vs_pcl, tree_vs_pcl;
  for (int f = 0; f < kLearning + measured; ++f) {
    const auto frame = s.frame(f);
    auto t0 = Clock::now();
    const auto by_window = window.segment(frame);
    const double w = elapsed_us(t0);
    t0 = Clock::now();
    const auto by_tree = tree.segment(frame);
    const double t = elapsed_us(t0);
    // PCL's SOR where the reference runs its own: the voxel clouds, then PCL's on each.
    t0 = Clock::now();
    const auto voxel_clouds = voxels.segment(frame);
    std::vector<std::vector<Eigen::Vector3f>> by_pcl;
    for (const auto& cloud : voxel_clouds.clouds) by_pcl.push_back(pcl_sor(cloud));
    const double p = elapsed_us(t0);
    t0 = Clock::now();
    const auto sample_clouds = samples.segment(frame);
    const double none = elapsed_us(t0);
    if (f < kLearning) continue;
    window_us.push_back(w);
    tree_us.push_back(t);
    pcl_us.push_back(p);
    none_us.push_back(none);
    users += by_window.clouds.size();
    // The same clouds: the samples before the window's outlier removal, and the voxels before
    // the k-d tree's, each against PCL's filter of them. Users pair by their pixel counts (a
    // user whose cloud the removal emptied is missing on one side: that frame is left out).
    if (sample_clouds.pixels == by_window.pixels) {
      for (std::size_t u = 0; u < sample_clouds.clouds.size(); ++u) {
        points += sample_clouds.clouds[u].size();
        window_vs_pcl.add(sample_clouds.clouds[u], by_window.clouds[u],
                          pcl_sor(sample_clouds.clouds[u]));
      }
    } else {
      ++frames_apart;
    }
    if (voxel_clouds.pixels == by_tree.pixels) {
      for (std::size_t u = 0; u < voxel_clouds.clouds.size(); ++u) {
        tree_vs_pcl.add(voxel_clouds.clouds[u], by_tree.clouds[u], by_pcl[u]);
      }
    }
  }
  const double frames = static_cast<double>(window_us.size());
  const std::string window_text =
      std::to_string(2 * window_radius + 1) + "x" + std::to_string(2 * window_radius + 1);
  char title[256];
  std::snprintf(title, sizeof title,
                "detector.users, the OR's kinect1 as a %s, %zu frames after %d learning ones, "
                "%.2f users and %.0f samples a frame (per frame):",
                s.name.c_str(), window_us.size(), kLearning, static_cast<double>(users) / frames,
                static_cast<double>(points) / frames);
  ptg::bench::print_table(
      title, {summary("voxel grid + SOR on a k-d tree (reference)", tree_us),
              summary("image-grid samples + SOR in a " + window_text + " window (detector.users)",
                      window_us),
              summary("voxel grid + PCL StatisticalOutlierRemoval", pcl_us),
              summary("image-grid samples, no outlier removal", none_us)});
  std::printf(
      "  agreement with PCL on the same clouds (k = %d, alpha = %.1f; %zu frames left out):\n", kK,
      kAlpha, frames_apart);
  window_vs_pcl.print((window_text + " window on the samples").c_str(), "PCL");
  tree_vs_pcl.print("k-d tree on the voxels", "PCL");
}

// A real organised cloud sampled every `stride` pixels as detector.users samples a user: the
// window's outlier removal against the k-d tree's and PCL's on the same samples.
void real_cloud(const fs::path& file, int stride, int window_radius) {
  if (!fs::exists(file)) {
    std::printf("\nreal cloud: %s is absent, skipped\n", file.string().c_str());
    return;
  }
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  if (pcl::io::loadPCDFile(file.string(), cloud) != 0 || cloud.height < 2) {
    std::printf("\nreal cloud: %s does not read as an organised cloud, skipped\n",
                file.string().c_str());
    return;
  }
  std::vector<Eigen::Vector3f> points;
  std::vector<std::array<std::int32_t, 2>> cells;
  for (int v = 0; v < static_cast<int>(cloud.height); v += stride) {
    for (int u = 0; u < static_cast<int>(cloud.width); u += stride) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      points.emplace_back(p.x, p.y, p.z);
      cells.push_back(
          {static_cast<std::int32_t>(u) / stride, static_cast<std::int32_t>(v) / stride});
    }
  }
  ptg::geometry::OutlierRemovalWorkspace ws;
  ptg::geometry::OrganisedOutlierWorkspace ows;
  std::vector<Eigen::Vector3f> by_window, by_tree, by_pcl;
  const auto tree_row = ptg::bench::measure("SOR on a k-d tree (reference)", [&] {
    by_tree = points;
    ptg::geometry::statistical_outlier_removal(by_tree, kK, kAlpha, ws);
  });
  const std::string window_text =
      std::to_string(2 * window_radius + 1) + "x" + std::to_string(2 * window_radius + 1);
  const auto window_row =
      ptg::bench::measure("SOR in a " + window_text + " window (detector.users)", [&] {
        by_window = points;
        auto c = cells;
        ptg::geometry::organised_outlier_removal(
            by_window, c,
            {.k = kK, .alpha = kAlpha, .radius = window_radius, .max_radius = 2 * window_radius},
            ows);
      });
  const auto pcl_row =
      ptg::bench::measure("PCL StatisticalOutlierRemoval", [&] { by_pcl = pcl_sor(points); });
  ptg::bench::print_table("real cloud: " + file.filename().string() + ", every " +
                              std::to_string(stride) + "th pixel each way, " +
                              std::to_string(points.size()) + " points:",
                          {tree_row, window_row, pcl_row});
  Agreement window_vs_pcl, tree_vs_pcl;
  window_vs_pcl.add(points, by_window, by_pcl);
  tree_vs_pcl.add(points, by_tree, by_pcl);
  window_vs_pcl.print((window_text + " window").c_str(), "PCL");
  tree_vs_pcl.print("k-d tree", "PCL");
}

}  // namespace

int main(int argc, char** argv) {
  const int measured = argc > 1 ? std::max(1, std::atoi(argv[1])) : 300;
  const int window = argc > 2 ? std::clamp(std::atoi(argv[2]), 1, 32) : UserConfig().sor_window;
  const auto scenario =
      ptg::sim::load_scenario_or_throw(fs::path(PTG_SOURCE_DIR) / "configs/scenarios/or.yaml");
  for (const auto model : {ptg::sim::CameraModel::kKinect1, ptg::sim::CameraModel::kKinect2}) {
    run(Sequence(scenario, model), measured, window);
  }
  // Every 4th pixel: about 2 cm apart at 2.6 m, where the five people stand.
  real_cloud(fs::path(PTG_SOURCE_DIR) / "../shared/data/pcl/five_people.pcd", 4, window);
  return 0;
}
