// pteval's metrics core: CLEAR MOT, IDF1, HOTA, flow counting, masks, poses, reports and plots,
// each against cases counted by hand (the comments give the count).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "components/eval/core/align.hpp"
#include "components/eval/core/detection_metrics.hpp"
#include "components/eval/core/flow_metrics.hpp"
#include "components/eval/core/json_writer.hpp"
#include "components/eval/core/mask_metrics.hpp"
#include "components/eval/core/plots.hpp"
#include "components/eval/core/pose_metrics.hpp"
#include "components/eval/core/report.hpp"
#include "components/eval/core/tracking_metrics.hpp"

namespace ptg::eval {
namespace {

constexpr double kTight = 1e-12;

Frame frame(std::int64_t stamp_ns, std::vector<Object> truth, std::vector<Object> hypotheses) {
  return Frame{stamp_ns, std::move(truth), std::move(hypotheses)};
}

std::size_t occurrences(std::string_view text, std::string_view what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string_view::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A strict reader of JSON text (RFC 8259 grammar, no extensions): true when `text` is exactly
// one JSON value. Enough to prove the writer's output parses; values are not kept.
class JsonChecker {
 public:
  explicit JsonChecker(std::string_view text) : s_(text) {}
  bool valid() {
    skip_space();
    if (!value()) return false;
    skip_space();
    return i_ == s_.size();
  }

 private:
  bool value() {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return string();
    if (literal("true") || literal("false") || literal("null")) return true;
    return number();
  }
  bool object() {
    ++i_;
    skip_space();
    if (eat('}')) return true;
    do {
      skip_space();
      if (!string()) return false;
      skip_space();
      if (!eat(':')) return false;
      skip_space();
      if (!value()) return false;
      skip_space();
    } while (eat(','));
    return eat('}');
  }
  bool array() {
    ++i_;
    skip_space();
    if (eat(']')) return true;
    do {
      skip_space();
      if (!value()) return false;
      skip_space();
    } while (eat(','));
    return eat(']');
  }
  bool string() {
    if (!eat('"')) return false;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20) return false;
      if (s_[i_] == '\\' && !escape()) return false;
      if (s_[i_] != '\\') ++i_;
    }
    return eat('"');
  }
  bool escape() {
    ++i_;
    if (i_ >= s_.size()) return false;
    if (std::string_view("\"\\/bfnrt").find(s_[i_]) != std::string_view::npos) {
      ++i_;
      return true;
    }
    if (s_[i_] != 'u' || i_ + 4 >= s_.size()) return false;
    for (std::size_t k = 1; k <= 4; ++k) {
      if (!std::isxdigit(static_cast<unsigned char>(s_[i_ + k]))) return false;
    }
    i_ += 5;
    return true;
  }
  bool number() {
    eat('-');
    if (eat('0')) {
    } else if (!digits()) {
      return false;
    }
    if (eat('.') && !digits()) return false;
    if (eat('e') || eat('E')) {
      if (!eat('+')) eat('-');
      if (!digits()) return false;
    }
    return true;
  }
  bool digits() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }
  bool literal(std::string_view word) {
    if (s_.substr(i_, word.size()) != word) return false;
    i_ += word.size();
    return true;
  }
  bool eat(char c) {
    if (i_ >= s_.size() || s_[i_] != c) return false;
    ++i_;
    return true;
  }
  void skip_space() {
    while (i_ < s_.size() && std::string_view(" \t\n\r").find(s_[i_]) != std::string_view::npos) {
      ++i_;
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

bool valid_json(std::string_view text) {
  return JsonChecker(text).valid();
}

// Rows of HOTA's per-alpha table: eight cells, the first an alpha such as "0.05".
std::size_t alpha_rows(const std::string& table) {
  std::size_t rows = 0;
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream cells(line);
    std::vector<std::string> words;
    for (std::string w; cells >> w;) words.push_back(w);
    if (words.size() == 8 && words[0].size() == 4 && words[0].starts_with("0.")) ++rows;
  }
  return rows;
}

// The number after "key": in compact JSON, or NaN.
double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

// ---- CLEAR MOT ----

// Truth 1 is followed at 0.2 m by hypothesis 101 in all 4 frames (4 TP); truth 2 is never
// tracked (4 FN); hypothesis 102 is far from everything (4 FP) and 103 joins it in the last
// frame (1 FP). MOTA = 1 - (4 + 5 + 0) / 8.
std::vector<Frame> four_by_five_frames() {
  std::vector<Frame> frames;
  for (int f = 0; f < 4; ++f) {
    std::vector<Object> hypotheses = {{101, 0.2, 0.0}, {102, 20.0, 0.0}};
    if (f == 3) hypotheses.push_back({103, -20.0, 0.0});
    frames.push_back(frame(f, {{1, 0.0, 0.0}, {2, 10.0, 0.0}}, hypotheses));
  }
  return frames;
}

TEST(ClearMot, HandCountedFramesGiveANegativeMota) {
  const ClearMot r = score_clear_mot(four_by_five_frames(), 1.0);
  EXPECT_EQ(r.frames, 4U);
  EXPECT_EQ(r.matches, 4U);
  EXPECT_EQ(r.misses, 4U);
  EXPECT_EQ(r.false_positives, 5U);
  EXPECT_EQ(r.id_switches, 0U);
  EXPECT_EQ(r.fragmentations, 0U);
  EXPECT_EQ(r.truth_objects, 8U);
  EXPECT_EQ(r.hypothesis_objects, 9U);
  EXPECT_NEAR(r.mota, -0.125, kTight);
  EXPECT_NEAR(r.motp_m, 0.2, kTight);
  EXPECT_EQ(r.truth_ids, 2U);
  EXPECT_EQ(r.hypothesis_ids, 3U);
  EXPECT_EQ(r.mostly_tracked, 1U);  // truth 1: 4 of 4 frames
  EXPECT_EQ(r.partially_tracked, 0U);
  EXPECT_EQ(r.mostly_lost, 1U);  // truth 2: 0 of 4
}

TEST(ClearMot, ATruthTakenOverByAnotherHypothesisIsOneIdSwitch) {
  // Truth 1 walks along x; 101 follows it for two frames, then 102 for two.
  std::vector<Frame> frames;
  for (int f = 0; f < 4; ++f) {
    const std::uint32_t hypothesis = f < 2 ? 101 : 102;
    frames.push_back(frame(f, {{1, f * 1.0, 0.0}}, {{hypothesis, f * 1.0 + 0.1, 0.0}}));
  }
  const ClearMot r = score_clear_mot(frames, 1.0);
  EXPECT_EQ(r.matches, 4U);
  EXPECT_EQ(r.id_switches, 1U);
  EXPECT_EQ(r.fragmentations, 0U);
  EXPECT_NEAR(r.mota, 1.0 - 1.0 / 4.0, kTight);
}

TEST(ClearMot, ACorrespondenceWithinTheThresholdSurvivesACloserHypothesis) {
  // f0: 101 at 0.4 m matches. f1: 102 comes to 0.05 m but 101 is still within 1 m: kept, 102
  // is a FP. f2: 101 is 1.5 m away: truth 1 goes to 102, one switch, 101 a FP.
  const std::vector<Frame> frames = {
      frame(0, {{1, 0, 0}}, {{101, 0.4, 0}}),
      frame(1, {{1, 0, 0}}, {{101, 0.4, 0}, {102, 0.05, 0}}),
      frame(2, {{1, 0, 0}}, {{101, 1.5, 0}, {102, 0.05, 0}}),
  };
  const ClearMot r = score_clear_mot(frames, 1.0);
  EXPECT_EQ(r.matches, 3U);
  EXPECT_EQ(r.false_positives, 2U);
  EXPECT_EQ(r.id_switches, 1U);
  EXPECT_NEAR(r.motp_m, (0.4 + 0.4 + 0.05) / 3.0, kTight);
}

TEST(ClearMot, ACorrespondenceIsKeptOnlyFromThePreviousFrame) {
  // f1 misses truth 1, so in f2 nothing is kept: hungarian picks the closer 102, a switch
  // from 101; the loss and return are one fragmentation.
  const std::vector<Frame> frames = {
      frame(0, {{1, 0, 0}}, {{101, 0.4, 0}}),
      frame(1, {{1, 0, 0}}, {}),
      frame(2, {{1, 0, 0}}, {{101, 0.4, 0}, {102, 0.05, 0}}),
  };
  const ClearMot r = score_clear_mot(frames, 1.0);
  EXPECT_EQ(r.matches, 2U);
  EXPECT_EQ(r.misses, 1U);
  EXPECT_EQ(r.id_switches, 1U);
  EXPECT_EQ(r.fragmentations, 1U);
}

TEST(ClearMot, FragmentationsCountEachReturnAfterALoss) {
  // Truth 1 (6 frames): tracked f0 f1, lost f2, absent f3, tracked f4, lost f5 f6: 1 (a loss
  // that never ends is not a fragment). Truth 2 (5 frames): tracked f0, lost f1, tracked f2,
  // lost f3, tracked f4: 2.
  const Object t1{1, 0, 0};
  const Object t2{2, 5, 0};
  const Object h1{101, 0.1, 0};
  const Object h2{102, 5.1, 0};
  const std::vector<Frame> frames = {
      frame(0, {t1, t2}, {h1, h2}), frame(1, {t1, t2}, {h1}),     frame(2, {t1, t2}, {h2}),
      frame(3, {t2}, {}),           frame(4, {t1, t2}, {h1, h2}), frame(5, {t1}, {}),
      frame(6, {t1}, {}),
  };
  const ClearMot r = score_clear_mot(frames, 1.0);
  EXPECT_EQ(r.fragmentations, 3U);
  EXPECT_EQ(r.matches, 6U);
  EXPECT_EQ(r.misses, 5U);
  EXPECT_EQ(r.id_switches, 0U);
  EXPECT_NEAR(r.mota, 1.0 - 5.0 / 11.0, kTight);
  EXPECT_EQ(r.partially_tracked, 2U);  // 3 of 6 and 3 of 5
}

TEST(ClearMot, TheThresholdDecidesWhetherAPairMatches) {
  // 0.7 m apart in f0 and f1, exactly 0.5 m in f2 (the threshold is inclusive).
  const std::vector<Frame> frames = {
      frame(0, {{1, 0, 0}}, {{101, 0.7, 0}}),
      frame(1, {{1, 0, 0}}, {{101, 0.7, 0}}),
      frame(2, {{1, 0, 0}}, {{101, 0.5, 0}}),
  };
  const ClearMot wide = score_clear_mot(frames, 1.0);
  EXPECT_EQ(wide.matches, 3U);
  EXPECT_NEAR(wide.mota, 1.0, kTight);
  EXPECT_NEAR(wide.motp_m, (0.7 + 0.7 + 0.5) / 3.0, kTight);
  const ClearMot narrow = score_clear_mot(frames, 0.5);
  EXPECT_EQ(narrow.matches, 1U);
  EXPECT_EQ(narrow.misses, 2U);
  EXPECT_EQ(narrow.false_positives, 2U);
  EXPECT_NEAR(narrow.mota, 1.0 - 4.0 / 3.0, kTight);
  EXPECT_NEAR(narrow.motp_m, 0.5, kTight);
}

TEST(ClearMot, EachFrameMatchesTheMostPairs) {
  // Nearest first would give truth 2 the 0.7 m hypothesis and leave truth 1 alone; the optimum
  // pairs truth 1 at 0.8 m and truth 2 at exactly 1.0 m.
  const std::vector<Frame> frames = {
      frame(0, {{1, 0, 0}, {2, 1.5, 0}}, {{101, 0.8, 0}, {102, 2.5, 0}})};
  const ClearMot r = score_clear_mot(frames, 1.0);
  EXPECT_EQ(r.matches, 2U);
  EXPECT_NEAR(r.motp_m, 0.9, kTight);
}

TEST(ClearMot, WithoutTruthMotaIsUndefined) {
  const ClearMot none = score_clear_mot({}, 1.0);
  EXPECT_TRUE(std::isnan(none.mota));
  EXPECT_TRUE(std::isnan(none.motp_m));
  EXPECT_EQ(none.truth_ids, 0U);
  const std::vector<Frame> only_hypotheses = {frame(0, {}, {{7, 0, 0}})};
  const ClearMot r = score_clear_mot(only_hypotheses, 1.0);
  EXPECT_EQ(r.false_positives, 1U);
  EXPECT_EQ(r.hypothesis_ids, 1U);
  EXPECT_TRUE(std::isnan(r.mota));
}

TEST(ClearMot, RejectsBadThresholdsAndRepeatedIds) {
  const std::vector<Frame> frames = four_by_five_frames();
  EXPECT_THROW(score_clear_mot(frames, 0.0), std::invalid_argument);
  EXPECT_THROW(score_clear_mot(frames, std::nan("")), std::invalid_argument);
  const std::vector<Frame> repeated = {frame(5, {{1, 0, 0}, {1, 3, 0}}, {})};
  EXPECT_THROW(score_clear_mot(repeated, 1.0), std::invalid_argument);
  EXPECT_THROW(score_idf1(repeated, 1.0), std::invalid_argument);
  EXPECT_THROW(score_hota(repeated, 1.0), std::invalid_argument);
}

// ---- IDF1 ----

TEST(Idf1, OneTruthCoveredByTwoHypothesesKeepsTheLongerOne) {
  // Truth 1 for 10 frames; 101 covers f0..f5, 102 covers f6..f9. Identity 1 <-> 101:
  // IDTP 6, IDFN 4, IDFP 4 (all of 102). CLEAR MOT sees 10 matches and one switch instead.
  std::vector<Frame> frames;
  for (int f = 0; f < 10; ++f) {
    const std::uint32_t hypothesis = f < 6 ? 101 : 102;
    frames.push_back(frame(f, {{1, f * 0.5, 0}}, {{hypothesis, f * 0.5, 0.1}}));
  }
  const Idf1 r = score_idf1(frames, 1.0);
  EXPECT_EQ(r.idtp, 6U);
  EXPECT_EQ(r.idfn, 4U);
  EXPECT_EQ(r.idfp, 4U);
  EXPECT_NEAR(r.idp, 0.6, kTight);
  EXPECT_NEAR(r.idr, 0.6, kTight);
  EXPECT_NEAR(r.idf1, 12.0 / 20.0, kTight);
  ASSERT_EQ(r.matches.size(), 1U);
  EXPECT_EQ(r.matches[0].hypothesis_id, 101U);
  const ClearMot mot = score_clear_mot(frames, 1.0);
  EXPECT_EQ(mot.matches, 10U);
  EXPECT_EQ(mot.id_switches, 1U);
}

TEST(Idf1, TheGlobalMatchingIsNotEachTruthsBestHypothesis) {
  // Truth 1 (f0..f9 at the origin): 101 covers f0..f5 (6), 102 covers f6..f9 (4).
  // Truth 2 (f6..f15 at x = 10): 101 covers f6..f13 (8).
  // Giving truth 1 its best (101) yields IDTP 6; the optimum 1<->102, 2<->101 yields 12.
  // Truth detections 20, hypothesis detections 6 + 8 + 4 = 18.
  std::vector<Frame> frames;
  for (int f = 0; f < 16; ++f) {
    Frame fr = frame(f, {}, {});
    if (f < 10) fr.truth.push_back({1, 0, 0});
    if (f >= 6) fr.truth.push_back({2, 10, 0});
    if (f < 6) fr.hypotheses.push_back({101, 0.1, 0});
    if (f >= 6 && f < 14) fr.hypotheses.push_back({101, 10.1, 0});
    if (f >= 6 && f < 10) fr.hypotheses.push_back({102, 0.1, 0});
    frames.push_back(fr);
  }
  const Idf1 r = score_idf1(frames, 1.0);
  EXPECT_EQ(r.idtp, 12U);
  EXPECT_EQ(r.idfn, 8U);
  EXPECT_EQ(r.idfp, 6U);
  EXPECT_NEAR(r.idp, 12.0 / 18.0, kTight);
  EXPECT_NEAR(r.idr, 12.0 / 20.0, kTight);
  EXPECT_NEAR(r.idf1, 24.0 / 38.0, kTight);
  ASSERT_EQ(r.matches.size(), 2U);
  EXPECT_EQ(r.matches[0].truth_id, 1U);
  EXPECT_EQ(r.matches[0].hypothesis_id, 102U);
  EXPECT_EQ(r.matches[0].frames, 4U);
  EXPECT_EQ(r.matches[1].truth_id, 2U);
  EXPECT_EQ(r.matches[1].hypothesis_id, 101U);
  EXPECT_EQ(r.matches[1].frames, 8U);
}

TEST(Idf1, TheMatchingMaximisesIdtpRatherThanTakingTheBestPairFirst) {
  // Along x: 102 at -0.4, truth 1 at 0, 101 at 0.4, truth 2 at 0.8 (f0..f3); f4 has only
  // truth 1 and 101. Covered frames: 1-101 5 (a perfect pair on its own), 1-102 4, 2-101 4,
  // 2-102 none (1.2 m). Taking 1-101 first gives IDTP 5; 1-102 with 2-101 gives 8.
  std::vector<Frame> frames;
  frames.reserve(4);
  for (int f = 0; f < 4; ++f) {
    frames.push_back(frame(f, {{1, 0, 0}, {2, 0.8, 0}}, {{101, 0.4, 0}, {102, -0.4, 0}}));
  }
  frames.push_back(frame(4, {{1, 0, 0}}, {{101, 0.4, 0}}));
  const Idf1 r = score_idf1(frames, 1.0);
  EXPECT_EQ(r.idtp, 8U);
  EXPECT_EQ(r.idfn, 1U);
  EXPECT_EQ(r.idfp, 1U);
  EXPECT_NEAR(r.idf1, 16.0 / 18.0, kTight);
}

TEST(Idf1, WithoutHypothesesRecallIsZeroAndPrecisionUndefined) {
  const std::vector<Frame> frames = {frame(0, {{1, 0, 0}}, {}), frame(1, {{1, 0, 0}}, {})};
  const Idf1 r = score_idf1(frames, 0.5);
  EXPECT_EQ(r.idfn, 2U);
  EXPECT_NEAR(r.idr, 0.0, kTight);
  EXPECT_NEAR(r.idf1, 0.0, kTight);
  EXPECT_TRUE(std::isnan(r.idp));
  EXPECT_TRUE(std::isnan(score_idf1({}, 1.0).idf1));
}

// ---- HOTA ----

TEST(Hota, APerfectTrackScoresOne) {
  std::vector<Frame> frames;
  frames.reserve(5);
  for (int f = 0; f < 5; ++f) frames.push_back(frame(f, {{1, f * 0.3, 1}}, {{9, f * 0.3, 1}}));
  const Hota r = score_hota(frames, 1.0);
  EXPECT_NEAR(r.hota, 1.0, kTight);
  EXPECT_NEAR(r.det_a, 1.0, kTight);
  EXPECT_NEAR(r.ass_a, 1.0, kTight);
  EXPECT_NEAR(r.loc_a, 1.0, kTight);
  ASSERT_EQ(r.per_alpha.size(), 19U);
  EXPECT_NEAR(r.per_alpha.front().alpha, 0.05, kTight);
  EXPECT_NEAR(r.per_alpha.back().alpha, 0.95, kTight);
  EXPECT_EQ(r.per_alpha.back().tp, 5U);
}

TEST(Hota, ATrackAtHalfTheThresholdMatchesForTenOfNineteenAlphas) {
  // d = 0.5 m, threshold 1 m: S = 0.5. Alphas 0.05..0.50 (10): everything matches, HOTA 1.
  // Alphas 0.55..0.95 (9): nothing does, HOTA 0. LocA 0.5 where defined.
  std::vector<Frame> frames;
  frames.reserve(4);
  for (int f = 0; f < 4; ++f) frames.push_back(frame(f, {{1, 0, f * 1.0}}, {{2, 0.5, f * 1.0}}));
  const Hota r = score_hota(frames, 1.0);
  EXPECT_NEAR(r.hota, 10.0 / 19.0, kTight);
  EXPECT_NEAR(r.det_a, 10.0 / 19.0, kTight);
  EXPECT_NEAR(r.ass_a, 10.0 / 19.0, kTight);
  EXPECT_NEAR(r.loc_a, 0.5, kTight);
  EXPECT_EQ(r.per_alpha[9].tp, 4U);   // alpha 0.50
  EXPECT_EQ(r.per_alpha[10].tp, 0U);  // alpha 0.55
  EXPECT_EQ(r.per_alpha[10].fn, 4U);
  EXPECT_EQ(r.per_alpha[10].fp, 4U);
  EXPECT_TRUE(std::isnan(r.per_alpha[10].loc_a));
  // With a 2 m threshold S = 0.75: 15 alphas (0.05..0.75) match.
  const Hota wide = score_hota(frames, 2.0);
  EXPECT_NEAR(wide.hota, 15.0 / 19.0, kTight);
  EXPECT_NEAR(wide.loc_a, 0.75, kTight);
}

TEST(Hota, AnIdentityChangeHalvesAssociation) {
  // Truth 1 for 4 frames, exactly on 101 then on 102: TP 4 at every alpha (DetA 1); each pair
  // has TPA 2, FNA 2, FPA 0: A = 0.5, so AssA 0.5 and HOTA sqrt(0.5).
  std::vector<Frame> frames;
  frames.reserve(4);
  for (int f = 0; f < 4; ++f) {
    frames.push_back(frame(f, {{1, f * 1.0, 0}}, {{f < 2 ? 101U : 102U, f * 1.0, 0}}));
  }
  const Hota r = score_hota(frames, 1.0);
  EXPECT_NEAR(r.det_a, 1.0, kTight);
  EXPECT_NEAR(r.ass_a, 0.5, kTight);
  EXPECT_NEAR(r.hota, std::sqrt(0.5), kTight);
}

TEST(Hota, MatchingPrefersTheAssociationOverASlightlyCloserSwap) {
  // f0..f3: truth 1 on 101 at the origin, truth 2 on 102 at x = 10. f4, along x: truth 1 at 0,
  // 102 at 0.1, 101 at 0.2, truth 2 at 0.3: the swapped pairs are closer (S 0.9 vs 0.8).
  // alpha <= 0.80 (16 alphas): both pairings are allowed; the potential association (1 vs 1/9)
  // keeps 1-101 and 2-102: DetA 1, AssA 1.
  // alpha 0.85, 0.90: only the swap is allowed in f4: pairs 1-101 and 2-102 have 4 matches
  // (A = 4/6), 1-102 and 2-101 one (A = 1/9): AssA = (2*4*4/6 + 2*1/9) / 10 = 5/9, DetA 1.
  // alpha 0.95: f4 unmatched: TP 8, FN 2, FP 2: DetA 2/3, AssA 4/6.
  std::vector<Frame> frames;
  frames.reserve(4);
  for (int f = 0; f < 4; ++f) {
    frames.push_back(frame(f, {{1, 0, 0}, {2, 10, 0}}, {{101, 0, 0}, {102, 10, 0}}));
  }
  frames.push_back(frame(4, {{1, 0.0, 0}, {2, 0.3, 0}}, {{101, 0.2, 0}, {102, 0.1, 0}}));
  const Hota r = score_hota(frames, 1.0);
  EXPECT_NEAR(r.per_alpha[0].ass_a, 1.0, 1e-9);
  EXPECT_NEAR(r.per_alpha[15].ass_a, 1.0, 1e-9);  // alpha 0.80
  EXPECT_NEAR(r.per_alpha[16].ass_a, 5.0 / 9.0, 1e-9);
  EXPECT_NEAR(r.per_alpha[18].det_a, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(r.per_alpha[18].ass_a, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(r.hota, (16.0 + 2.0 * std::sqrt(5.0 / 9.0) + 2.0 / 3.0) / 19.0, 1e-9);
  EXPECT_NEAR(r.loc_a, (16.0 * 0.96 + 2.0 * 0.98 + 1.0) / 19.0, 1e-9);
}

TEST(Hota, UndefinedWithoutDataAndZeroWithoutHypotheses) {
  const Hota empty = score_hota({}, 1.0);
  EXPECT_TRUE(std::isnan(empty.hota));
  EXPECT_TRUE(std::isnan(empty.loc_a));
  const std::vector<Frame> frames = {frame(0, {{1, 0, 0}}, {})};
  const Hota r = score_hota(frames, 1.0);
  EXPECT_NEAR(r.hota, 0.0, kTight);
  EXPECT_NEAR(r.det_a, 0.0, kTight);
  EXPECT_NEAR(r.ass_a, 0.0, kTight);
  EXPECT_TRUE(std::isnan(r.loc_a));
}

// ---- flow ----

FlowEvent event(FlowDirection direction, double seconds, std::uint32_t track_id = 0) {
  return {track_id, direction, static_cast<std::int64_t>(std::llround(seconds * 1e9))};
}

constexpr FlowDirection kAB = FlowDirection::kAToB;
constexpr FlowDirection kBA = FlowDirection::kBToA;

TEST(Flow, HandCountedEventsPerDirectionAndTogether) {
  // A->B truth 10 20 30; detected 10.5 11 (one of them pairs with 10, the other is a FP),
  // 21.5 (pairs with 20), 32 (exactly 2 s from 30: pairs), 40 (FP): TP 3, FN 0, FP 2.
  // B->A truth 15 50; detected 15.5 (pairs), 30 (FP: the A->B truth at 30 is the wrong
  // direction): TP 1, FN 1, FP 1.
  const std::vector<FlowEvent> truth = {event(kAB, 10), event(kAB, 20), event(kAB, 30),
                                        event(kBA, 15), event(kBA, 50)};
  const std::vector<FlowEvent> detected = {event(kAB, 10.5), event(kAB, 11), event(kAB, 21.5),
                                           event(kAB, 32),   event(kAB, 40), event(kBA, 15.5),
                                           event(kBA, 30)};
  const FlowMetrics r = score_flow(truth, detected);
  EXPECT_EQ(r.tolerance_ns, 2'000'000'000);
  EXPECT_EQ(r.a_to_b.tp, 3U);
  EXPECT_EQ(r.a_to_b.fn, 0U);
  EXPECT_EQ(r.a_to_b.fp, 2U);
  EXPECT_NEAR(r.a_to_b.precision, 3.0 / 5.0, kTight);
  EXPECT_NEAR(r.a_to_b.recall, 1.0, kTight);
  EXPECT_NEAR(r.a_to_b.accuracy, 3.0 / 5.0, kTight);
  EXPECT_EQ(r.b_to_a.tp, 1U);
  EXPECT_EQ(r.b_to_a.fn, 1U);
  EXPECT_EQ(r.b_to_a.fp, 1U);
  EXPECT_NEAR(r.b_to_a.accuracy, 1.0 / 3.0, kTight);
  EXPECT_EQ(r.both.tp, 4U);
  EXPECT_EQ(r.both.fn, 1U);
  EXPECT_EQ(r.both.fp, 3U);
  EXPECT_NEAR(r.both.precision, 4.0 / 7.0, kTight);
  EXPECT_NEAR(r.both.recall, 4.0 / 5.0, kTight);
  EXPECT_NEAR(r.both.accuracy, 4.0 / 8.0, kTight);
  // At 1.9 s the crossing at 32 no longer pairs with 30.
  const FlowMetrics tight = score_flow(truth, detected, 1'900'000'000);
  EXPECT_EQ(tight.a_to_b.tp, 2U);
  EXPECT_EQ(tight.a_to_b.fn, 1U);
  EXPECT_EQ(tight.a_to_b.fp, 3U);
}

TEST(Flow, PairingIsOptimalNotNearestFirst) {
  // Truth 0 s and 3 s, detected 1.9 s and 4.5 s: nearest first pairs 3 with 1.9 and strands
  // the rest; the optimum pairs 0-1.9 and 3-4.5.
  const std::vector<FlowEvent> truth = {event(kAB, 0), event(kAB, 3)};
  const std::vector<FlowEvent> detected = {event(kAB, 4.5), event(kAB, 1.9)};
  const FlowMetrics r = score_flow(truth, detected);
  EXPECT_EQ(r.a_to_b.tp, 2U);
  EXPECT_EQ(r.a_to_b.fp, 0U);
}

TEST(Flow, ALongDayOfEventsIsMatchedWindowByWindow) {
  std::vector<FlowEvent> truth;
  std::vector<FlowEvent> detected;
  for (int k = 0; k < 3000; ++k) {
    truth.push_back(event(k % 3 == 0 ? kBA : kAB, 10.0 * k));
    if (k % 10 != 0) detected.push_back(event(k % 3 == 0 ? kBA : kAB, 10.0 * k + 0.5));
  }
  const FlowMetrics r = score_flow(truth, detected);
  EXPECT_EQ(r.both.tp, 2700U);
  EXPECT_EQ(r.both.fn, 300U);
  EXPECT_EQ(r.both.fp, 0U);
}

TEST(Flow, NoEventsGiveUndefinedRatiosAndANegativeToleranceThrows) {
  const FlowMetrics r = score_flow({}, {});
  EXPECT_EQ(r.both.tp, 0U);
  EXPECT_TRUE(std::isnan(r.both.precision));
  EXPECT_TRUE(std::isnan(r.both.recall));
  EXPECT_TRUE(std::isnan(r.both.accuracy));
  EXPECT_THROW(score_flow({}, {}, -1), std::invalid_argument);
}

// ---- masks ----

TEST(Mask, CountsHumanPixelsWhateverTheTarget) {
  // 3 x 2. Frame 1: human in both at 1 and 5 (labels differ at 5: still human), estimate only
  // at 2, truth only at 3: TP 2, FP 1, FN 1. Frame 2: the truth has one pixel, the estimate
  // none: FN 1, precision undefined.
  const std::vector<std::uint8_t> estimated = {0, 1, 2, 0, 0, 1};
  const std::vector<std::uint8_t> truth = {0, 1, 0, 1, 0, 2};
  const std::vector<std::uint8_t> empty(6, 0);
  const std::vector<std::uint8_t> one = {0, 0, 0, 0, 0, 3};
  MaskScorer scorer;
  scorer.add(100, {3, 2, estimated}, {3, 2, truth});
  scorer.add(200, {3, 2, empty}, {3, 2, one});
  const MaskMetrics& m = scorer.metrics();
  ASSERT_EQ(m.per_frame.size(), 2U);
  EXPECT_EQ(m.per_frame[0].stamp_ns, 100);
  EXPECT_EQ(m.per_frame[0].counts.tp, 2U);
  EXPECT_EQ(m.per_frame[0].counts.fp, 1U);
  EXPECT_EQ(m.per_frame[0].counts.fn, 1U);
  EXPECT_NEAR(m.per_frame[0].counts.precision(), 2.0 / 3.0, kTight);
  EXPECT_TRUE(std::isnan(m.per_frame[1].counts.precision()));
  EXPECT_NEAR(m.per_frame[1].counts.recall(), 0.0, kTight);
  EXPECT_EQ(m.total.tp, 2U);
  EXPECT_EQ(m.total.fp, 1U);
  EXPECT_EQ(m.total.fn, 2U);
  EXPECT_NEAR(m.total.precision(), 2.0 / 3.0, kTight);
  EXPECT_NEAR(m.total.recall(), 0.5, kTight);
}

TEST(Mask, ASizeMismatchThrowsNamingBothSizes) {
  const std::vector<std::uint8_t> six(6, 1);
  try {
    count_pixels({3, 2, six}, {2, 3, six});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("3x2"), std::string::npos) << what;
    EXPECT_NE(what.find("2x3"), std::string::npos) << what;
  }
  const std::vector<std::uint8_t> five(5, 1);
  EXPECT_THROW(count_pixels({3, 2, five}, {3, 2, six}), std::invalid_argument);
}

// ---- poses ----

TEST(Pose, AQuarterTurnIsNinetyDegrees) {
  Pose estimated;
  estimated.position = {1, 2, 2};
  estimated.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  const Pose truth;
  EXPECT_NEAR(position_error_m(estimated, truth), 3.0, kTight);
  EXPECT_NEAR(orientation_error_deg(estimated.orientation, truth.orientation), 90.0, 1e-9);
  // The same about another axis, with the truth turned instead and a non-unit quaternion.
  const Eigen::Quaterniond turned(
      Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond scaled(2.0 * turned.w(), 2.0 * turned.x(), 0.0, 0.0);
  EXPECT_NEAR(orientation_error_deg(Eigen::Quaterniond::Identity(), scaled), 90.0, 1e-9);
}

TEST(Pose, OppositeQuaternionsAreOneRotationAndAHalfTurnIs180) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(orientation_error_deg(q, minus_q), 0.0, 1e-6);
  const Eigen::Quaterniond half(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(orientation_error_deg(Eigen::Quaterniond::Identity(), half), 180.0, 1e-9);
  EXPECT_THROW(orientation_error_deg(Eigen::Quaterniond(0, 0, 0, 0), q), std::invalid_argument);
}

TEST(Pose, SummariesOfKnownErrors) {
  const std::vector<double> odd = {3, 0, 4};
  const ErrorSummary s = summarize_errors(odd);
  EXPECT_EQ(s.count, 3U);
  EXPECT_NEAR(s.mean, 7.0 / 3.0, kTight);
  EXPECT_NEAR(s.median, 3.0, kTight);
  EXPECT_NEAR(s.rmse, std::sqrt(25.0 / 3.0), kTight);
  EXPECT_NEAR(s.max, 4.0, kTight);
  const std::vector<double> even = {10, 1, 3, 2};
  EXPECT_NEAR(summarize_errors(even).median, 2.5, kTight);
  const ErrorSummary none = summarize_errors({});
  EXPECT_EQ(none.count, 0U);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(Pose, ScoresPairsInOrder) {
  const Eigen::Quaterniond quarter(
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  std::vector<PosePair> pairs(2);
  pairs[0].estimated.position = {0.3, 0.4, 0};
  pairs[1].estimated.orientation = quarter;
  const PoseErrors r = score_poses(pairs);
  ASSERT_EQ(r.position_errors_m.size(), 2U);
  EXPECT_NEAR(r.position_errors_m[0], 0.5, kTight);
  EXPECT_NEAR(r.orientation_errors_deg[1], 90.0, 1e-9);
  EXPECT_NEAR(r.position.max, 0.5, kTight);
  EXPECT_NEAR(r.orientation.mean, 45.0, 1e-9);
}

// ---- JSON and tables ----

TEST(JsonWriter, EscapesStringsAndWritesNaNAsNull) {
  JsonWriter w;
  w.begin_object().key("name").string("a\"b\\c\n\x01/é");
  w.key("nan").number(std::nan("")).key("inf").number(HUGE_VAL).key("third").number(1.0 / 3.0);
  w.key("list").begin_array().count(1).integer(-2).boolean(true).null().end_array();
  w.key("nested").begin_object().end_object();
  const std::string json = w.end_object().str();
  EXPECT_TRUE(valid_json(json)) << json;
  EXPECT_NE(json.find(R"("name":"a\"b\\c\n\u0001/é")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("nan":null,"inf":null)"), std::string::npos) << json;
  EXPECT_EQ(json_number(json, "third"), 1.0 / 3.0);  // reads back to the same double
  EXPECT_NE(json.find(R"("list":[1,-2,true,null],"nested":{})"), std::string::npos) << json;
}

TEST(JsonWriter, MisuseThrowsInsteadOfWritingBrokenJson) {
  JsonWriter w;
  w.begin_object();
  EXPECT_THROW(w.number(1.0), std::logic_error);  // no key
  EXPECT_THROW(w.end_array(), std::logic_error);
  EXPECT_THROW(w.str(), std::logic_error);  // still open
  JsonWriter done;
  done.number(1.0);
  EXPECT_THROW(done.number(2.0), std::logic_error);  // a second top-level value
}

TEST(Report, ClearMotJsonAndTable) {
  const ClearMot r = score_clear_mot(four_by_five_frames(), 1.0);
  const std::string json = to_json(r);
  EXPECT_TRUE(valid_json(json)) << json;
  EXPECT_NE(json.find(R"("metric":"clear_mot")"), std::string::npos) << json;
  EXPECT_NEAR(json_number(json, "mota"), -0.125, kTight);
  EXPECT_NEAR(json_number(json, "motp_m"), 0.2, kTight);
  EXPECT_EQ(json_number(json, "false_positives"), 5.0);
  EXPECT_EQ(json_number(json, "threshold_m"), 1.0);
  const std::string empty_json = to_json(score_clear_mot({}, 0.5));
  EXPECT_TRUE(valid_json(empty_json)) << empty_json;
  EXPECT_NE(empty_json.find(R"("mota":null)"), std::string::npos) << empty_json;

  const std::string table = to_table(r);
  EXPECT_NE(table.find("match within 1 m"), std::string::npos) << table;
  EXPECT_NE(table.find("-0.1250"), std::string::npos) << table;
  EXPECT_NE(table.find("0.200  m"), std::string::npos) << table;
  // Values are right-aligned in one column.
  const auto end_of = [&](const std::string& row, const std::string& value) {
    const auto line = table.find(row);
    return table.find(value, line) + value.size() - table.rfind('\n', line);
  };
  EXPECT_EQ(end_of("MOTA", "-0.1250"), end_of("false positives (FP)", "5"));
  EXPECT_NE(to_table(score_clear_mot({}, 1.0)).find("n/a"), std::string::npos);
}

TEST(Report, EveryResultKindWritesValidJsonAndATable) {
  std::vector<Frame> frames = four_by_five_frames();
  const Idf1 idf1 = score_idf1(frames, 1.0);
  const Hota hota = score_hota(frames, 0.5);
  const FlowMetrics flow = score_flow(std::vector<FlowEvent>{event(kAB, 1)}, {});
  MaskScorer masks;
  const std::vector<std::uint8_t> labels = {0, 1};
  masks.add(7, {2, 1, labels}, {2, 1, labels});
  std::vector<PosePair> poses(1);
  poses[0].estimated.position = {0, 0, 0.25};

  for (const std::string& json :
       {to_json(idf1), to_json(hota), to_json(flow), to_json(masks.metrics()),
        to_json(score_poses(poses)), to_json(score_poses({}))}) {
    EXPECT_TRUE(valid_json(json)) << json;
  }
  EXPECT_NEAR(json_number(to_json(idf1), "idf1"), idf1.idf1, kTight);
  const std::string hota_json = to_json(hota);
  EXPECT_NE(hota_json.find(R"("alpha":[0.05,0.1,0.15)"), std::string::npos) << hota_json;
  EXPECT_NE(to_json(flow).find(R"("both":{"tp":0,"fn":1,"fp":0,"precision":null)"),
            std::string::npos);
  EXPECT_NE(to_json(masks.metrics()).find(R"("stamp_ns":[7])"), std::string::npos);
  EXPECT_NE(to_json(score_poses(poses)).find(R"("position_m":[0.25])"), std::string::npos);

  EXPECT_NE(to_table(idf1).find("IDF1"), std::string::npos);
  const std::string hota_table = to_table(hota);
  EXPECT_NE(hota_table.find("0.95"), std::string::npos) << hota_table;
  EXPECT_EQ(alpha_rows(hota_table), 19U) << hota_table;
  EXPECT_NE(to_table(flow).find("A->B"), std::string::npos);
  EXPECT_NE(to_table(masks.metrics()).find("px"), std::string::npos);
  EXPECT_NE(to_table(score_poses(poses)).find("0.250  m"), std::string::npos)
      << to_table(score_poses(poses));
}

// ---- plots ----

// The pixel coordinates of the n-th polyline.
std::vector<double> polyline_points(const std::string& svg, std::size_t n) {
  auto at = svg.find("<polyline");
  for (std::size_t k = 0; k < n; ++k) at = svg.find("<polyline", at + 1);
  const auto begin = svg.find("points=\"", at) + 8;
  const auto end = svg.find('"', begin);
  std::string points = svg.substr(begin, end - begin);
  for (char& c : points) c = c == ',' ? ' ' : c;
  std::vector<double> values;
  const char* cursor = points.c_str();
  char* next = nullptr;
  for (double v = std::strtod(cursor, &next); next != cursor; v = std::strtod(cursor, &next)) {
    values.push_back(v);
    cursor = next;
  }
  return values;
}

TEST(Plots, TrackPlotHasOnePolylinePerIdAndEqualAspect) {
  // Truth 1 runs 4 m along x, truth 2 runs 2 m along y; three hypotheses, 103 far up so that
  // y is the axis that sets the scale.
  std::vector<Frame> frames;
  for (int f = 0; f <= 4; ++f) {
    frames.push_back(frame(f, {{1, f * 1.0, 0}, {2, 0, f * 0.5}},
                           {{101, f * 1.0, 0.1}, {102, 0.1, f * 0.5}, {103, 3, 8}}));
  }
  TrackPlotOptions options;
  options.hypothesis_to_truth = {{101, 1}};
  const std::string svg = plot_tracks(frames, options);
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(occurrences(svg, "<polyline"), 5U);
  EXPECT_EQ(occurrences(svg, "stroke-dasharray=\"7 4\" stroke-linejoin"), 2U);  // the truth
  EXPECT_NE(svg.find(">truth 1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">track 101 (truth 1)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">x (m)</text>"), std::string::npos);
  // Truth 1 and track 101 share a colour; truth 2 differs.
  const auto stroke_of = [&](std::size_t n) {
    auto at = svg.find("<polyline");
    for (std::size_t k = 0; k < n; ++k) at = svg.find("<polyline", at + 1);
    const auto begin = svg.find("stroke=\"", at) + 8;
    return svg.substr(begin, 7);
  };
  EXPECT_EQ(stroke_of(0), stroke_of(2));  // truth 1, then truth 2, then 101 102 103
  EXPECT_NE(stroke_of(0), stroke_of(1));
  // 4 m across takes twice the pixels of 2 m up.
  const std::vector<double> across = polyline_points(svg, 0);
  const std::vector<double> up = polyline_points(svg, 1);
  ASSERT_EQ(across.size(), 10U);
  ASSERT_EQ(up.size(), 10U);
  EXPECT_NEAR((across[8] - across[0]) / (up[1] - up[9]), 2.0, 0.01);
}

TEST(Plots, SeriesPlotHasOneLinePerSeriesLabelsAndLegend) {
  const std::vector<Series> series = {
      {"MOTA <1 m>", {{0.1, 0.5}, {0.2, 0.7}, {0.3, std::nan("")}, {0.4, 0.9}}},
      {"IDF1", {{0.1, 0.4}, {0.2, 0.6}}},
  };
  SeriesPlotOptions options;
  options.title = "Scores against the gate";
  options.x_label = "gate (m)";
  options.y_label = "score";
  options.y_range = {{0.0, 1.0}};
  const std::string svg = plot_series(series, options);
  EXPECT_EQ(occurrences(svg, "<polyline"), 2U);
  EXPECT_EQ(polyline_points(svg, 0).size(), 6U);  // the NaN point left out
  EXPECT_NE(svg.find(">MOTA &lt;1 m&gt;</text>"), std::string::npos);
  EXPECT_NE(svg.find(">gate (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">score</text>"), std::string::npos);
  EXPECT_NE(svg.find(">1.0</text>"), std::string::npos);  // a y tick at the top of the range
  EXPECT_NE(plot_series({}, options).find("no data"), std::string::npos);
}

TEST(Detections, PairsOneToOneWithinTheThresholdWithoutIdentities) {
  // Frame 1: two people, detections at 0.1 m and 0.4 m from them, and one far away.
  // Frame 2: one person, two detections near them (one is a duplicate), ids repeated freely.
  const std::vector<Frame> frames{
      frame(0, {{1, 0, 0}, {2, 5, 0}}, {{0, 0.1, 0}, {0, 5.4, 0}, {0, 9, 9}}),
      frame(1, {{1, 0, 0}}, {{7, 0.05, 0}, {7, 0.2, 0}}),
  };
  const auto at_half = score_detections(frames, 0.5);
  EXPECT_EQ(at_half.frames, 2U);
  EXPECT_EQ(at_half.tp, 3U);  // 0.1, 0.4, 0.05
  EXPECT_EQ(at_half.fp, 2U);  // (9, 9) and the duplicate
  EXPECT_EQ(at_half.fn, 0U);
  EXPECT_DOUBLE_EQ(at_half.precision, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(at_half.recall, 1.0);
  // The pairs' errors: 0.1, 0.4 and 0.05 m (Hungarian keeps the nearer of the duplicates).
  EXPECT_NEAR(at_half.mean_error_m, 0.55 / 3, 1e-12);
  EXPECT_NEAR(at_half.rmse_m, std::sqrt((0.01 + 0.16 + 0.0025) / 3), 1e-12);
  const auto at_0_3 = score_detections(frames, 0.3);  // the 0.4 m one no longer counts
  EXPECT_EQ(at_0_3.tp, 2U);
  EXPECT_EQ(at_0_3.fp, 3U);
  EXPECT_EQ(at_0_3.fn, 1U);
  EXPECT_NE(to_table(at_0_3).find("within 0.3 m"), std::string::npos);
  EXPECT_NE(to_json(at_0_3).find("\"metric\":\"detections\""), std::string::npos)
      << to_json(at_0_3);
  EXPECT_NE(to_json(at_0_3).find("\"mean_error_m\":"), std::string::npos);
  EXPECT_TRUE(std::isnan(score_detections({}, 0.3).precision));
  EXPECT_TRUE(std::isnan(score_detections({}, 0.3).mean_error_m));
  EXPECT_THROW(score_detections(frames, 0), std::invalid_argument);
}

TEST(Align, InterpolatesTheTruthAtEachSampleAndSkipsSamplesFarFromIt) {
  std::vector<Sample> truth{{0, {{1, 0, 0}, {2, 4, 4}}}, {100, {{1, 1, 0}, {3, 8, 8}}}};
  std::vector<Sample> tracks{{25, {{9, 0, 0}}}, {90, {}}, {1000, {{9, 0, 0}}}};
  const auto frames = align(truth, tracks, 150);
  ASSERT_EQ(frames.size(), 2U);           // the sample at 1000 is 900 ns from any truth
  ASSERT_EQ(frames[0].truth.size(), 2U);  // 1 interpolated, 2 kept (its side of the midpoint)
  EXPECT_DOUBLE_EQ(frames[0].truth[0].x, 0.25);
  EXPECT_EQ(frames[0].truth[1].id, 2U);
  ASSERT_EQ(frames[1].truth.size(), 2U);  // 1 interpolated, 3 from the later sample
  EXPECT_DOUBLE_EQ(frames[1].truth[0].x, 0.9);
  EXPECT_EQ(frames[1].truth[1].id, 3U);
  EXPECT_EQ(frames[0].hypotheses.size(), 1U);
}

}  // namespace
}  // namespace ptg::eval
