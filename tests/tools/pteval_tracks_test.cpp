// `pteval tracks` on recordings written here with known truth and tracks, so that every count
// it prints is known beforehand: the pieces of one run that a restarted recorder leaves.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "idl/fastdds/perception.h"
#include "idl/fastdds/system.h"
#include "tests/support/files.hpp"
#include "tests/support/run_program.hpp"
#include "tests/support/write_recording.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kStart = 1'800'000'000'000'000'000;
constexpr std::int64_t kPeriod = 100'000'000;  // 10 Hz truth and tracks

// Two people walking along x, 2 m apart; tracks on them exactly, numbered from `first_id`.
void write_piece(const fs::path& file, int from_frame, int frames, std::uint32_t first_id) {
  testing::RecordingWriter rec(file);
  for (int k = from_frame; k < from_frame + frames; ++k) {
    const std::int64_t stamp = kStart + k * kPeriod;
    msg::GroundTruth truth;
    truth.header().stamp_ns(stamp);
    truth.header().frame_id("world");
    msg::Tracks tracks;
    tracks.header().stamp_ns(stamp);
    tracks.header().frame_id("world");
    for (std::uint32_t person = 0; person < 2; ++person) {
      msg::PersonTruth p;
      p.id(person + 1);
      p.position().x(0.05 * k);
      p.position().y(2.0 * person);
      truth.people().push_back(p);
      msg::Track t;
      t.id(first_id + person);
      t.state(msg::TrackState::TRACK_CONFIRMED);
      t.position().x(0.05 * k);
      t.position().y(2.0 * person);
      tracks.items().push_back(t);
    }
    rec.write("sim/truth", truth);
    rec.write("tracks", tracks);
  }
  rec.close();
}

class PtevalTracks : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_pteval_tracks_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static testing::ProgramRun pteval(std::vector<std::string> args) {
    return testing::run_program(PTG_PTEVAL, std::move(args), std::chrono::seconds(60));
  }
  static std::string field(const std::string& json, const std::string& key) {
    std::smatch m;
    const std::regex pattern("\"" + key + "\": *([-0-9.e]+)");
    return std::regex_search(json, m, pattern) ? m[1].str() : "";
  }

  fs::path dir_;
};

// A recorder restarted 2 s after its first piece ended, with a tracker restarted too: its
// tracks are numbered 1 and 2 again. Read as one run, those are new tracks (one ID switch per
// person at the restart), and the 2 s without a recording have no frames to score.
TEST_F(PtevalTracks, ThePiecesOfARunReadAsOneWithEachPiecesTracksNew) {
  const auto first = dir_ / "run.mcap";
  const auto second = dir_ / "run.1.mcap";
  write_piece(first, 0, 100, 1);
  write_piece(second, 120, 80, 1);
  const auto json = dir_ / "run.json";
  const auto both = pteval(
      {"tracks", first.string(), second.string(), "--threshold", "0.5", "--json", json.string()});
  ASSERT_EQ(both.status, 0) << both.output;
  EXPECT_NE(both.output.find(first.string() + " + " + second.string() + ": 180 frames"),
            std::string::npos)
      << both.output;
  const auto scores = testing::read_text(json);
  EXPECT_EQ(field(scores, "frames"), "180") << scores;
  EXPECT_EQ(field(scores, "truth_objects"), "360") << scores;
  EXPECT_EQ(field(scores, "id_switches"), "2") << scores;
  EXPECT_EQ(field(scores, "hypothesis_ids"), "4") << scores;
  EXPECT_NEAR(std::stod(field(scores, "mota")), 1.0 - 2.0 / 360, 1e-9) << scores;
  // Each piece alone is tracked without a switch.
  for (const auto& piece : {first, second}) {
    const auto alone =
        pteval({"tracks", piece.string(), "--threshold", "0.5", "--json", json.string()});
    ASSERT_EQ(alone.status, 0) << alone.output;
    EXPECT_EQ(field(testing::read_text(json), "id_switches"), "0");
  }
}

TEST_F(PtevalTracks, PiecesGivenOutOfOrderAreRefusedWithBothNames) {
  const auto first = dir_ / "run.mcap";
  const auto second = dir_ / "run.1.mcap";
  write_piece(first, 0, 50, 1);
  write_piece(second, 60, 50, 1);
  const auto swapped = pteval({"tracks", second.string(), first.string()});
  EXPECT_EQ(swapped.status, 2) << swapped.output;
  EXPECT_NE(swapped.output.find(first.string() + " starts before " + second.string() +
                                " ends: give the pieces of a run in the order they were recorded"),
            std::string::npos)
      << swapped.output;
}

}  // namespace
}  // namespace ptg
