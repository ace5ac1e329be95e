// source.openni2's camera without hardware: each way it cannot open says why. Not run under the
// sanitizers: Debian's OpenNI2 drivers (libopenni2 2.2.0.33) leak at shutdown, from libraries
// they have unloaded, which LeakSanitizer cannot even name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "components/source/openni2_camera.hpp"

namespace ptg::source {
namespace {

namespace fs = std::filesystem;

class Source : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_openni2_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Source, OpenNi2SaysWhyItCannotOpen) {
  auto error = [](const std::string& uri) {
    try {
      OpenNi2Camera camera(uri, true, true);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("opened");
  };
  const auto none = error("");
  if (none == "opened") GTEST_SKIP() << "an OpenNI2 device is attached";
  EXPECT_NE(none.find("no OpenNI2 device found"), std::string::npos) << none;
  EXPECT_EQ(error((dir_ / "missing.oni").string()),
            (dir_ / "missing.oni").string() + ": no such .oni recording");
  std::ofstream(dir_ / "garbage.oni") << "not a recording";
  const auto garbage = error((dir_ / "garbage.oni").string());
  EXPECT_NE(garbage.find("not an OpenNI recording"), std::string::npos) << garbage;
}

}  // namespace
}  // namespace ptg::source
