// `ptsim` as a user runs it: check, preview, render, calibration and report, with their exit
// statuses (0 done, 1 usage, 2 invalid scenario or recording, 3 cannot write).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "components/record/core/mcap.hpp"
#include "idl/fastdds/system.h"
#include "idl/msgs/schema.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/files.hpp"
#include "tests/support/run_program.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

class Ptsim : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::current_path(PTG_SOURCE_DIR);
    dir_ = fs::temp_directory_path() / ("ptg_ptsim_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static testing::ProgramRun ptsim(std::vector<std::string> args) {
    return testing::run_program(PTG_PTSIM, std::move(args), std::chrono::seconds(120));
  }
  fs::path dir_;
};

TEST_F(Ptsim, ChecksScenariosLikeACompiler) {
  const auto ok = ptsim({"check", "configs/scenarios/demo.yaml"});
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("valid: 4 cameras, 3 people, a robot, 60 s"), std::string::npos)
      << ok.output;
  std::ofstream(dir_ / "bad.yaml")
      << "name: x\nroom: { size: [8, 6, 3] }\ncameras:\n"
         "  c: { model: kinect3, position: [1, 1, 2], look_at: [2, 2, 1] }\n";
  const auto bad = ptsim({"check", (dir_ / "bad.yaml").string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(
      bad.output.find("bad.yaml:4:15: error: cameras.c.model: unknown camera model 'kinect3'"),
      std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("hint: did you mean 'kinect1'?"), std::string::npos) << bad.output;
  EXPECT_EQ(ptsim({"check"}).status, 1);
  EXPECT_EQ(ptsim({"frobnicate", "x.yaml"}).status, 1);
  EXPECT_EQ(ptsim({"--help"}).status, 0);
}

TEST_F(Ptsim, RendersEachKindOfImage) {
  const auto depth = dir_ / "depth.png";
  const auto r = ptsim({"render", "configs/scenarios/demo.yaml", "--camera", "kinect_a", "--t",
                        "3.5", "-o", depth.string()});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cv::imread(depth.string()).cols, 640);
  const auto tof = dir_ / "tof.png";
  ASSERT_EQ(ptsim({"render", "configs/scenarios/demo.yaml", "--camera", "tof_top", "--what",
                   "amplitude", "-o", tof.string()})
                .status,
            0);
  EXPECT_EQ(cv::imread(tof.string()).cols, 160 * 4) << "small images are enlarged";
  const auto missing = ptsim({"render", "configs/scenarios/demo.yaml", "--camera", "nope", "-o",
                              (dir_ / "x.png").string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find(
                "no camera 'nope' (the scenario has kinect_a, kinect_b, marker_cam, tof_top)"),
            std::string::npos)
      << missing.output;
  EXPECT_EQ(ptsim({"render", "configs/scenarios/demo.yaml", "--camera", "marker_cam", "--what",
                   "amplitude", "-o", (dir_ / "x.png").string()})
                .status,
            1);
  EXPECT_EQ(ptsim({"render", "configs/scenarios/demo.yaml", "--camera", "kinect_a", "--t", "-1",
                   "-o", (dir_ / "x.png").string()})
                .status,
            1);
}

TEST_F(Ptsim, PreviewAndCalibrationDescribeTheRig) {
  const auto svg = dir_ / "top.svg";
  ASSERT_EQ(ptsim({"preview", "configs/scenarios/demo.yaml", "-o", svg.string()}).status, 0);
  const auto text = testing::read_text(svg);
  EXPECT_NE(text.find(">marker_cam (rgb_fullhd"), std::string::npos);
  const auto calibration = dir_ / "calibration.yaml";
  ASSERT_EQ(
      ptsim({"calibration", "configs/scenarios/demo.yaml", "-o", calibration.string()}).status, 0);
  const auto calib = testing::read_text(calibration);
  EXPECT_NE(calib.find("child: tof_top_optical, translation: [4, 3, 2.95]"), std::string::npos)
      << calib;
  EXPECT_EQ(
      ptsim({"preview", "configs/scenarios/demo.yaml", "-o", "/nonexistent/dir/x.svg"}).status, 3);
}

// The graphs' calibration files are ptsim's output for their scenarios: a camera moved in a
// scenario without rewriting its calibration would place every detection wrongly.
TEST_F(Ptsim, CommittedCalibrationsMatchTheirScenarios) {
  for (const char* rig :
       {"demo", "or", "doorway", "tof_lab", "marker_bench", "marker_lab", "marker_spin", "lab"}) {
    const auto written = dir_ / (std::string(rig) + ".yaml");
    const auto scenario = "configs/scenarios/" + std::string(rig) + ".yaml";
    ASSERT_EQ(ptsim({"calibration", scenario, "-o", written.string()}).status, 0) << rig;
    EXPECT_EQ(testing::read_text(written),
              testing::read_text("configs/calibration/" + std::string(rig) + ".yaml"))
        << rig << ": run ptsim calibration " << scenario << " -o configs/calibration/" << rig
        << ".yaml";
  }
}

TEST_F(Ptsim, ReportsWhatARecordingHolds) {
  const auto recording = dir_ / "run.mcap";
  {
    record::McapWriter writer(recording);
    const auto& idl = msgs::catalog_idl_schema();
    const auto schema =
        writer.add_schema("ptg::msg::GroundTruth", "omgidl",
                          std::as_bytes(std::span<const char>(idl.data(), idl.size())));
    const auto channel = writer.add_channel(schema, "truth", "cdr");
    for (int k = 0; k < 30; ++k) {
      msg::GroundTruth g;
      g.header().stamp_ns(1'000'000'000LL * 100 + k * 100'000'000LL);
      for (std::uint32_t id : {1U, 2U}) {
        msg::PersonTruth p;
        p.id(id);
        p.position().x(1 + 0.1 * k);
        p.position().y(id);
        g.people().push_back(p);
      }
      const auto bytes = msgs::serialize(g);
      writer.write(channel, static_cast<std::uint64_t>(g.header().stamp_ns()),
                   static_cast<std::uint64_t>(g.header().stamp_ns()), bytes);
    }
    writer.close();
  }
  const auto out = dir_ / "report";
  const auto r =
      ptsim({"report", "configs/scenarios/demo.yaml", recording.string(), "-o", out.string()});
  ASSERT_EQ(r.status, 0) << r.output;
  const auto md = testing::read_text(out / "report.md");
  EXPECT_NE(md.find("2.9 s of ground truth"), std::string::npos) << md;
  EXPECT_NE(md.find("| truth | 30 |"), std::string::npos) << md;
  EXPECT_NE(md.find("People in the truth: 2; tracks: 0."), std::string::npos) << md;
  EXPECT_GT(cv::imread((out / "top.png").string()).cols, 700);
  EXPECT_NE(testing::read_text(out / "top.svg").find("person 2 (truth)"), std::string::npos);
  std::ofstream(dir_ / "not.mcap") << "not a recording";
  const auto bad = ptsim(
      {"report", "configs/scenarios/demo.yaml", (dir_ / "not.mcap").string(), "-o", out.string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("not an MCAP file (bad magic)"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace ptg
