// `ptfloor` as a user runs it: PCL's five_people.pcd gives the floor of PCL's own test (the
// camera 1.27 m above it), a listing with the automatic choice marked, the detector's param
// line and a file; --pick, bad options and unreadable files give their exit statuses
// (0 done, 1 usage, 2 no floor, 3 cannot read or write).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>

#include <cmath>
#include <regex>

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
