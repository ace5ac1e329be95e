// Real data as streams: file sequences and their times, PCD and image files into messages
// (PCL's own recordings from ../shared/data), and source.pcd playing a grabber recording at its
// own pace inside the runtime. OpenNI2 is tested in openni2_test.cpp.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "components/source/core/file_sequence.hpp"
#include "components/source/readers.hpp"
#include "graph/check.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/files.hpp"
#include "tests/support/simulate.hpp"

namespace ptg::source {
namespace {

namespace fs = std::filesystem;

using ptg::testing::shared_data;

class Source : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_source_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Source, SequencesAreInNameOrderWithTimesFromGrabberNames) {
  for (const char* name : {"frame_20121214T142256.332395.pcd", "frame_20121214T142255.814212.pcd",
                           "frame_20121214T142256.068683.pcd", "notes.txt"}) {
    std::ofstream(dir_ / name) << "x";
  }
  const auto files = list_sequence(dir_, {".pcd"});
  ASSERT_EQ(files.size(), 3U);
  EXPECT_EQ(files[0].path.filename(), "frame_20121214T142255.814212.pcd");
  ASSERT_TRUE(files[2].taken_ns);
  EXPECT_EQ(*files[0].taken_ns, 0);
  EXPECT_EQ(*files[1].taken_ns, 254'471'000);
  EXPECT_EQ(*files[2].taken_ns, 518'183'000);
  EXPECT_EQ(*stamp_from_name("frame_19700101T000010.5.pcd"), 10'500'000'000);
  EXPECT_EQ(*stamp_from_name("frame_19700102T000000.0000000019.pcd"), 86'400'000'000'001);
  EXPECT_FALSE(stamp_from_name("frame_20121399T142256.pcd"));  // month 13
  EXPECT_FALSE(stamp_from_name("cloud_0001.pcd"));
  // One file without a time in its name: the sequence plays at its rate instead.
  std::ofstream(dir_ / "extra.pcd") << "x";
  for (const auto& f : list_sequence(dir_, {".pcd"})) EXPECT_FALSE(f.taken_ns);
}

TEST_F(Source, ClearErrorsForWhatCannotBePlayed) {
  auto error = [](const fs::path& p, const std::vector<std::string>& ext) {
    try {
      (void)list_sequence(p, ext);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(dir_ / "missing", {".pcd"}),
            (dir_ / "missing").string() + ": no such file or folder");
  EXPECT_EQ(error(dir_, {".pcd"}), dir_.string() + ": no .pcd file in this folder");
  std::ofstream(dir_ / "a.txt") << "x";
  EXPECT_EQ(error(dir_ / "a.txt", {".png", ".jpg"}),
            (dir_ / "a.txt").string() + ": expected a .png, .jpg file or a folder of them");
  std::ofstream(dir_ / "broken.pcd") << "not a pcd\n";
  EXPECT_THROW(read_pcd(dir_ / "broken.pcd"), std::runtime_error);
  std::ofstream(dir_ / "broken.png") << "not a png";
  try {
    (void)read_image(dir_ / "broken.png");
    ADD_FAILURE() << "a broken image was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "broken.png").string() + ": not a readable image");
  }
}

TEST_F(Source, ReadsPclsFivePeopleCloud) {
  const auto file = shared_data() / "pcl/five_people.pcd";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (../shared/data)";
  const auto cloud = read_pcd(file);
  EXPECT_EQ(cloud.width(), 640U);
  EXPECT_EQ(cloud.height(), 480U);
  EXPECT_FALSE(cloud.is_dense());
  ASSERT_EQ(cloud.points().z().size(), 640U * 480U);
  EXPECT_EQ(cloud.rgb().size(), 640U * 480U * 3U);
  std::size_t valid = 0;
  double nearest = 1e9;
  for (const float z : cloud.points().z()) {
    if (!std::isfinite(z)) continue;
    ++valid;
    nearest = std::min(nearest, static_cast<double>(z));
  }
  EXPECT_GT(valid, 200000U);
  EXPECT_GT(nearest, 0.3);  // a Kinect sees nothing nearer
  // The same file cut in half (a copy interrupted): refused, never a crash in PCL.
  {
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir_ / "half.pcd", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_THROW(read_pcd(dir_ / "half.pcd"), std::runtime_error);
}

TEST_F(Source, ReadsImagesAsRgbOrGrey) {
  const auto photo = shared_data() / "apriltag/34085369442_304b6bafd9_c.jpg";
  if (fs::exists(photo)) {
    const auto image = read_image(photo);
    EXPECT_EQ(image.encoding(), "rgb8");
    EXPECT_EQ(image.data().size(), static_cast<std::size_t>(image.step()) * image.height());
  }
  cv::Mat grey(4, 6, CV_8UC1, cv::Scalar(7));
  cv::imwrite((dir_ / "grey.png").string(), grey);
  const auto g = read_image(dir_ / "grey.png");
  EXPECT_EQ(g.encoding(), "mono8");
  EXPECT_EQ(g.width(), 6U);
  EXPECT_EQ(g.data()[5], 7);
  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));  // OpenCV's order: b, g, r
  cv::imwrite((dir_ / "colour.png").string(), colour);
  const auto c = read_image(dir_ / "colour.png");
  EXPECT_EQ(c.encoding(), "rgb8");
  EXPECT_EQ(c.data()[0], 30);  // red first
  EXPECT_EQ(c.data()[2], 10);
}

TEST_F(Source, PcdSourcePlaysAGrabberRecordingAtItsOwnPace) {
  const auto folder = shared_data() / "pcl/grabber_sequences";
  if (!fs::exists(folder)) GTEST_SKIP() << folder << " is absent (../shared/data)";
  const auto recording = dir_ / "clouds.mcap";
  const auto file = dir_ / "graph.yaml";
  std::ofstream(file)
      << "graph: source_test\ndds: { domain: " << 200 + getpid() % 30
      << " }\nhosts: [h]\ncomponents:\n"
      << "  clouds: { type: source.pcd, host: h, params: { path: " << folder.string()
      << ", timing: names, loop: false, fps: 100 }, outputs: { cloud: cam/points } }\n"
      << "  rec: { type: sink.record, host: h, params: { file: " << recording.string()
      << " }, inputs: { point_cloud: cam/points } }\n";
  const auto checked = graph::check_graph_file(file, component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  // The names space the three clouds 0.52 s apart; loop: false, so a longer run adds none.
  (void)ptg::testing::simulate(checked.graph, std::chrono::milliseconds(1500));
  const auto contents = record::McapReader().read_all(recording);
  ASSERT_EQ(contents.messages.size(), 3U);
  std::vector<std::int64_t> stamps;
  for (const auto& m : contents.messages) {
    msg::PointCloud c;
    msgs::deserialize(m.payload, c);
    EXPECT_EQ(c.width(), 640U);
    stamps.push_back(c.header().stamp_ns());
  }
  // The names (…55.814212, …56.068683, …56.332395) say 0.254471 s and 0.263712 s between the
  // frames: the stamps keep that spacing even when a tick comes late (reading a 640x480 file
  // under the sanitizers takes longer than one tick).
  EXPECT_EQ(stamps[1] - stamps[0], 254'471'000);
  EXPECT_EQ(stamps[2] - stamps[1], 263'712'000);
}

}  // namespace
}  // namespace ptg::source
