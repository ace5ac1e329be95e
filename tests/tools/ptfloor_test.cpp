// `ptfloor` as a user runs it: PCL's five_people.pcd gives the floor of PCL's own test (the
// camera 1.27 m above it), a listing with the automatic choice marked, the detector's param
// line and a file; --pick, bad options and unreadable files give their exit statuses
// (0 done, 1 usage, 2 no floor, 3 cannot read or write).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>

#include <cmath>
#include <fstream>
#include <regex>

#include "graph/loader/calibration.hpp"
#include "tests/support/files.hpp"
#include "tests/support/run_program.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

testing::ProgramRun ptfloor(std::vector<std::string> args) {
  return testing::run_program(PTG_PTFLOOR, std::move(args), std::chrono::seconds(60));
}

TEST(Ptfloor, FindsTheFloorOfPclsFivePeople) {
  const auto cloud = testing::shared_data() / "pcl/five_people.pcd";
  if (!fs::exists(cloud)) GTEST_SKIP() << cloud << " is absent (../shared/data)";
  testing::TempDir dir("ptg_ptfloor_");
  const auto out = dir.file("floor.yaml");
  const auto r = ptfloor({cloud.string(), "-o", out.string()});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(automatic)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\n* "), std::string::npos) << r.output;  // the choice, marked
  const std::regex line(R"re(ground_plane: "([-0-9.]+) ([-0-9.]+) ([-0-9.]+) ([-0-9.]+)")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, line)) << r.output;
  // PCL's test plane (-0.0103586, 0.997011, 0.0765573, -1.26614), normal towards the camera.
  const Eigen::Vector3d pcl = -Eigen::Vector3d(-0.0103586, 0.997011, 0.0765573).normalized();
  const Eigen::Vector3d ours(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
  EXPECT_GT(ours.dot(pcl), std::cos(2.0 * 3.14159265 / 180));  // within 2 degrees
  EXPECT_NEAR(std::stod(m[4]), 1.266, 0.03);
  const auto written = testing::read_text(out);
  EXPECT_NE(written.find("ground_plane: \"" + m[1].str()), std::string::npos) << written;
  EXPECT_NE(written.find("camera_height_m: "), std::string::npos) << written;

  EXPECT_EQ(ptfloor({cloud.string(), "--pick", "9"}).status, 2);  // only a few candidates
  const auto picked = ptfloor({cloud.string(), "--pick", "0"});
  EXPECT_EQ(picked.status, 0) << picked.output;
  EXPECT_NE(picked.output.find("(picked)"), std::string::npos) << picked.output;
}

// --calibration keeps the rig's transforms and comments, adds the frame's line, replaces it on a
// second run, and leaves a file it cannot extend cleanly exactly as it was.
TEST(Ptfloor, StoresTheFloorWithTheRigsCalibration) {
  const auto cloud = testing::shared_data() / "pcl/five_people.pcd";
  if (!fs::exists(cloud)) GTEST_SKIP() << cloud << " is absent (../shared/data)";
  testing::TempDir dir("ptg_ptfloor_");
  const auto rig = dir.file("rig.yaml");
  const std::string original =
      "# the lab rig\ntransforms:\n"
      "  - { parent: world, child: kinect, translation: [0, 0, 1.3], rpy_deg: [-90, 0, 0] }\n"
      "ground_planes:\n  - { frame: other, plane: [0, 0, -1, 2.5] }\n\n";
  std::ofstream(rig) << original;
  const auto added = ptfloor({cloud.string(), "--calibration", rig.string(), "--frame", "kinect"});
  ASSERT_EQ(added.status, 0) << added.output;
  EXPECT_NE(added.output.find("frame kinect added"), std::string::npos) << added.output;
  const auto text = testing::read_text(rig);
  EXPECT_EQ(text.rfind(original.substr(0, original.size() - 1), 0), 0U) << text;
  files::Diagnostics d;
  auto loaded = graph::load_calibration_file(rig, {}, d);
  ASSERT_EQ(d.errors(), 0U) << d.format();
  ASSERT_EQ(loaded.transforms.size(), 1U);
  ASSERT_EQ(loaded.ground_planes.size(), 2U) << text;
  EXPECT_EQ(loaded.ground_planes[1].frame, "kinect");
  EXPECT_NEAR(loaded.ground_planes[1].plane[3], 1.266, 0.03);

  const auto again =
      ptfloor({cloud.string(), "--pick", "0", "--calibration", rig.string(), "--frame", "kinect"});
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("frame kinect replaced"), std::string::npos) << again.output;
  loaded = graph::load_calibration_file(rig, {}, d);
  ASSERT_EQ(loaded.ground_planes.size(), 2U) << testing::read_text(rig);
  EXPECT_GT(std::fabs(loaded.ground_planes[1].plane[3] - 1.266), 0.3);  // the wall, picked

  // The frame given block-style by hand: the result would hold it twice, so nothing is written.
  const std::string by_hand = "ground_planes:\n  - frame: kinect\n    plane: [0, 0, -1, 2]\n";
  std::ofstream(rig) << by_hand;
  const auto refused =
      ptfloor({cloud.string(), "--calibration", rig.string(), "--frame", "kinect"});
  EXPECT_EQ(refused.status, 3) << refused.output;
  EXPECT_NE(refused.output.find("already has a ground plane"), std::string::npos) << refused.output;
  EXPECT_EQ(testing::read_text(rig), by_hand);
  EXPECT_FALSE(fs::exists(rig.string() + ".ptfloor.tmp"));
  EXPECT_EQ(ptfloor({cloud.string(), "--calibration", rig.string()}).status, 1);  // no --frame
}

TEST(Ptfloor, ExitStatusesSayWhatWentWrong) {
  EXPECT_EQ(ptfloor({}).status, 1);
  EXPECT_EQ(ptfloor({"a.pcd", "--up", "x"}).status, 1);
  EXPECT_EQ(ptfloor({"a.pcd", "--frobnicate"}).status, 1);
  const auto missing = ptfloor({"/nonexistent/cloud.pcd"});
  EXPECT_EQ(missing.status, 3);
  EXPECT_NE(missing.output.find("/nonexistent/cloud.pcd"), std::string::npos) << missing.output;
  const auto help = ptfloor({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("EXIT STATUS"), std::string::npos);
}

}  // namespace
}  // namespace ptg
