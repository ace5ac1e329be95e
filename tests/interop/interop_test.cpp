// A Fast DDS writer and a Cyclone DDS reader (C API) exchange Detections and Tracks between two
// processes on loopback, and the other way round. Delivery is checked by content in the reader,
// never by "matched" (Fast DDS reports matched even when Cyclone refused the match).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "graph/process/child_process.hpp"
#include "tests/support/files.hpp"

namespace ptg {
namespace {

constexpr int kCount = 50;
constexpr int kTimeoutMs = 20000;

struct Case {
  const char* writer;
  const char* reader;
  const char* type;
};

class Interop : public ::testing::TestWithParam<Case> {};

TEST_P(Interop, ReaderGetsEverySampleIntact) {
  const auto& c = GetParam();
  // Domain and topic unique to this process, so that parallel test runs never meet.
  const auto pid = static_cast<unsigned>(getpid());
  const std::string domain = std::to_string(100 + pid % 100);
  const std::string topic = "ptg/interop/" + std::to_string(pid) + "/" + c.type;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ptg_interop_" + std::to_string(pid) + "_" + c.type);
  std::filesystem::create_directories(dir);
  const auto args = [&](const char* role) {
    return std::vector<std::string>{
        role, c.type, domain, topic, std::to_string(kCount), std::to_string(kTimeoutMs)};
  };
  graph::ChildProcess reader(
      {.executable = c.reader, .args = args("reader"), .output = dir / "reader.log"});
  graph::ChildProcess writer(
      {.executable = c.writer, .args = args("writer"), .output = dir / "writer.log"});
  const auto reader_status = reader.wait_for(std::chrono::milliseconds(kTimeoutMs + 5000));
  const auto writer_status = writer.wait_for(std::chrono::milliseconds(kTimeoutMs + 5000));
  const std::string reader_log = testing::read_text(dir / "reader.log");
  const std::string writer_log = testing::read_text(dir / "writer.log");
  EXPECT_EQ(reader_status, 0) << reader_log;
  EXPECT_EQ(writer_status, 0) << writer_log;
  EXPECT_NE(reader_log.find("received " + std::to_string(kCount) + "/" + std::to_string(kCount) +
                            " intact, 0 wrong"),
            std::string::npos)
      << reader_log;
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(FastAndCyclone, Interop,
                         ::testing::Values(Case{PTG_FAST_PEER, PTG_CYCLONE_PEER, "detections"},
                                           Case{PTG_FAST_PEER, PTG_CYCLONE_PEER, "tracks"},
                                           Case{PTG_CYCLONE_PEER, PTG_FAST_PEER, "detections"},
                                           Case{PTG_CYCLONE_PEER, PTG_FAST_PEER, "tracks"}),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           const std::string from =
                               p.param.writer == std::string(PTG_FAST_PEER) ? "Fast" : "Cyclone";
                           const std::string to =
                               p.param.reader == std::string(PTG_FAST_PEER) ? "Fast" : "Cyclone";
                           return from + "To" + to + "_" + p.param.type;
                         });

}  // namespace
}  // namespace ptg
