#include "components/eval/core/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "components/eval/core/json_writer.hpp"

namespace ptg::eval {
namespace {

// ---- text ----

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "n/a";
  char buffer[64];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
  return error == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string shortest(double value) {
  if (std::isnan(value)) return "n/a";
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return error == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string score(double value) {
  return fixed(value, 4);
}  // a ratio in [0, 1] (MOTA <= 1)
std::string metres(double value) {
  return fixed(value, 3);
}
std::string degrees(double value) {
  return fixed(value, 2);
}
std::string whole(std::uint64_t value) {
  return std::to_string(value);
}

// Rows of cells printed in columns two spaces apart; the first column is left-aligned and the
// others right-aligned, except those marked as text (units and notes).
class TextGrid {
 public:
  explicit TextGrid(std::vector<bool> left_aligned, std::size_t indent = 2)
      : left_(std::move(left_aligned)), indent_(indent) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str(const std::string& title) const;

 private:
  std::vector<bool> left_;
  std::size_t indent_;
  std::vector<std::vector<std::string>> rows_;
};

std::string TextGrid::str(const std::string& title) const {
  std::vector<std::size_t> width(left_.size(), 0);
  for (const auto& cells : rows_) {
    for (std::size_t c = 0; c < cells.size() && c < width.size(); ++c) {
      width[c] = std::max(width[c], cells[c].size());
    }
  }
  std::string out = title + "\n";
  for (const auto& cells : rows_) {
    std::string line(indent_, ' ');
    for (std::size_t c = 0; c < cells.size() && c < width.size(); ++c) {
      const std::string pad(width[c] - cells[c].size(), ' ');
      line += (c == 0 ? "" : "  ") + (left_[c] ? cells[c] + pad : pad + cells[c]);
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out += line + "\n";
  }
  return out;
}

// name | value | unit | note: the shape of most results.
TextGrid metric_grid() {
  return TextGrid({true, false, true, true});
}

// ---- JSON ----

void write_scores(JsonWriter& w, const FlowScores& s) {
  w.begin_object();
  w.key("tp").count(s.tp).key("fn").count(s.fn).key("fp").count(s.fp);
  w.key("precision").number(s.precision).key("recall").number(s.recall);
  w.key("accuracy").number(s.accuracy);
  w.end_object();
}

void write_summary(JsonWriter& w, const ErrorSummary& s) {
  w.begin_object();
  w.key("count").count(s.count).key("mean").number(s.mean).key("median").number(s.median);
  w.key("rmse").number(s.rmse).key("max").number(s.max);
  w.end_object();
}

// One JSON array of a field of each element.
template <typename T, typename Field>
void write_column(JsonWriter& w, std::string_view name, const std::vector<T>& items, Field field) {
  w.key(name).begin_array();
  for (const T& item : items) field(w, item);
  w.end_array();
}

}  // namespace

// ---- CLEAR MOT ----

std::string to_table(const ClearMot& r) {
  TextGrid g = metric_grid();
  g.row({"MOTA", score(r.mota), "", "higher is better, at most 1; n/a without truth"});
  g.row({"MOTP", metres(r.motp_m), "m", "mean distance of the matches: lower is better"});
  g.row({"matches (TP)", whole(r.matches)});
  g.row({"misses (FN)", whole(r.misses)});
  g.row({"false positives (FP)", whole(r.false_positives)});
  g.row({"ID switches", whole(r.id_switches)});
  g.row({"fragmentations", whole(r.fragmentations)});
  g.row({"truth objects", whole(r.truth_objects), "", "over all frames"});
  g.row({"hypotheses", whole(r.hypothesis_objects), "", "over all frames"});
  g.row({"frames", whole(r.frames)});
  g.row({"truth ids", whole(r.truth_ids)});
  g.row({"hypothesis ids", whole(r.hypothesis_ids)});
  g.row({"mostly tracked", whole(r.mostly_tracked), "", "truth ids matched >= 80 % of frames"});
  g.row({"partially tracked", whole(r.partially_tracked), "", "20 % to 80 %"});
  g.row({"mostly lost", whole(r.mostly_lost), "", "< 20 %"});
  return g.str("CLEAR MOT, match within " + shortest(r.threshold_m) +
               " m (Bernardin & Stiefelhagen 2008)");
}

std::string to_json(const ClearMot& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("clear_mot").key("threshold_m").number(r.threshold_m);
  w.key("mota").number(r.mota).key("motp_m").number(r.motp_m);
  w.key("matches").count(r.matches).key("misses").count(r.misses);
  w.key("false_positives").count(r.false_positives).key("id_switches").count(r.id_switches);
  w.key("fragmentations").count(r.fragmentations);
  w.key("truth_objects").count(r.truth_objects);
  w.key("hypothesis_objects").count(r.hypothesis_objects).key("frames").count(r.frames);
  w.key("truth_ids").count(r.truth_ids).key("hypothesis_ids").count(r.hypothesis_ids);
  w.key("mostly_tracked").count(r.mostly_tracked);
  w.key("partially_tracked").count(r.partially_tracked);
  w.key("mostly_lost").count(r.mostly_lost);
  return w.end_object().str();
}

// ---- IDF1 ----

std::string to_table(const Idf1& r) {
  TextGrid g = metric_grid();
  g.row({"IDF1", score(r.idf1), "", "2 IDTP / (2 IDTP + IDFP + IDFN)"});
  g.row({"IDP", score(r.idp), "", "identity precision"});
  g.row({"IDR", score(r.idr), "", "identity recall"});
  g.row({"IDTP", whole(r.idtp)});
  g.row({"IDFP", whole(r.idfp)});
  g.row({"IDFN", whole(r.idfn)});
  g.row({"matched identities", whole(r.matches.size()), "", "truth id <-> hypothesis id"});
  return g.str("IDF1, match within " + shortest(r.threshold_m) + " m (Ristani et al. 2016)");
}

std::string to_json(const Idf1& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("idf1").key("threshold_m").number(r.threshold_m);
  w.key("idf1").number(r.idf1).key("idp").number(r.idp).key("idr").number(r.idr);
  w.key("idtp").count(r.idtp).key("idfp").count(r.idfp).key("idfn").count(r.idfn);
  w.key("matches").begin_array();
  for (const IdentityMatch& m : r.matches) {
    w.begin_object().key("truth_id").count(m.truth_id).key("hypothesis_id").count(m.hypothesis_id);
    w.key("frames").count(m.frames).end_object();
  }
  w.end_array();
  return w.end_object().str();
}

// ---- HOTA ----

std::string to_table(const Hota& r) {
  TextGrid g = metric_grid();
  g.row({"HOTA", score(r.hota), "", "sqrt(DetA * AssA), mean over alpha 0.05 .. 0.95"});
  g.row({"DetA", score(r.det_a), "", "detection accuracy"});
  g.row({"AssA", score(r.ass_a), "", "association accuracy"});
  g.row({"LocA", score(r.loc_a), "", "mean similarity 1 - d / threshold of the matches"});
  TextGrid per_alpha({false, false, false, false, false, false, false, false}, 4);
  per_alpha.row({"alpha", "HOTA", "DetA", "AssA", "LocA", "TP", "FN", "FP"});
  for (const HotaAtAlpha& a : r.per_alpha) {
    per_alpha.row({fixed(a.alpha, 2), score(a.hota), score(a.det_a), score(a.ass_a), score(a.loc_a),
                   whole(a.tp), whole(a.fn), whole(a.fp)});
  }
  return g.str("HOTA, similarity 0 at " + shortest(r.threshold_m) + " m (Luiten et al. 2021)") +
         per_alpha.str("  per alpha:");
}

std::string to_json(const Hota& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("hota").key("threshold_m").number(r.threshold_m);
  w.key("hota").number(r.hota).key("det_a").number(r.det_a);
  w.key("ass_a").number(r.ass_a).key("loc_a").number(r.loc_a);
  w.key("per_alpha").begin_object();
  const auto& a = r.per_alpha;
  write_column(w, "alpha", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.number(x.alpha); });
  write_column(w, "hota", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.number(x.hota); });
  write_column(w, "det_a", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.number(x.det_a); });
  write_column(w, "ass_a", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.number(x.ass_a); });
  write_column(w, "loc_a", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.number(x.loc_a); });
  write_column(w, "tp", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.count(x.tp); });
  write_column(w, "fn", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.count(x.fn); });
  write_column(w, "fp", a, [](JsonWriter& j, const HotaAtAlpha& x) { j.count(x.fp); });
  w.end_object();
  return w.end_object().str();
}

// ---- flow ----

std::string to_table(const TrackingScores& r) {
  return to_table(r.clear_mot) + "\n" + to_table(r.idf1) + "\n" + to_table(r.hota);
}

std::string to_json(std::span<const TrackingScores> results) {
  JsonWriter w;
  w.begin_array();
  for (const auto& r : results) {
    w.raw(to_json(r.clear_mot)).raw(to_json(r.idf1)).raw(to_json(r.hota));
  }
  return w.end_array().str();
}

std::string to_table(const DetectionScores& r) {
  TextGrid g = metric_grid();
  g.row({"precision", score(r.precision), "", "TP / (TP + FP)"});
  g.row({"recall", score(r.recall), "", "TP / (TP + FN)"});
  g.row({"true positives", whole(r.tp), "", "detections paired with a person"});
  g.row({"false positives", whole(r.fp), "", "detections of nobody"});
  g.row({"false negatives", whole(r.fn), "", "people not detected"});
  g.row(
      {"mean error", metres(r.mean_error_m), "m", "floor distance of the pairs: lower is better"});
  g.row({"RMSE", metres(r.rmse_m), "m", "root mean square of the same"});
  g.row({"frames", whole(r.frames)});
  return g.str("Detections, paired with people within " + shortest(r.threshold_m) + " m");
}

std::string to_json(const DetectionScores& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("detections").key("threshold_m").number(r.threshold_m);
  w.key("frames").count(r.frames).key("tp").count(r.tp).key("fp").count(r.fp);
  w.key("fn").count(r.fn).key("precision").number(r.precision).key("recall").number(r.recall);
  w.key("mean_error_m").number(r.mean_error_m).key("rmse_m").number(r.rmse_m);
  return w.end_object().str();
}

std::string to_table(const FlowMetrics& r) {
  TextGrid g({true, false, false, false});
  g.row({"", "A->B", "B->A", "both"});
  const auto add = [&](const char* name, auto cell) {
    g.row({name, cell(r.a_to_b), cell(r.b_to_a), cell(r.both)});
  };
  add("true positives", [](const FlowScores& s) { return whole(s.tp); });
  add("false negatives", [](const FlowScores& s) { return whole(s.fn); });
  add("false positives", [](const FlowScores& s) { return whole(s.fp); });
  add("precision", [](const FlowScores& s) { return score(s.precision); });
  add("recall", [](const FlowScores& s) { return score(s.recall); });
  add("accuracy", [](const FlowScores& s) { return score(s.accuracy); });
  const double tolerance_s = static_cast<double>(r.tolerance_ns) * 1e-9;
  return g.str("Flow counting, events paired within " + shortest(tolerance_s) +
               " s (seed 003, section 2.8.2; accuracy = TP / (TP + FN + FP))");
}

std::string to_json(const FlowMetrics& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("flow").key("tolerance_ns").integer(r.tolerance_ns);
  w.key("a_to_b");
  write_scores(w, r.a_to_b);
  w.key("b_to_a");
  write_scores(w, r.b_to_a);
  w.key("both");
  write_scores(w, r.both);
  return w.end_object().str();
}

// ---- masks ----

std::string to_table(const MaskMetrics& r) {
  TextGrid g = metric_grid();
  g.row({"precision", score(r.total.precision()), "", "TP / (TP + FP), all pixels together"});
  g.row({"recall", score(r.total.recall()), "", "TP / (TP + FN), all pixels together"});
  g.row({"true positives", whole(r.total.tp), "px", "human in both"});
  g.row({"false positives", whole(r.total.fp), "px", "human in the estimate only"});
  g.row({"false negatives", whole(r.total.fn), "px", "human in the truth only"});
  g.row({"frames", whole(r.per_frame.size())});
  return g.str("Segmentation, human vs background per pixel");
}

std::string to_json(const MaskMetrics& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("mask").key("frames").count(r.per_frame.size());
  w.key("precision").number(r.total.precision()).key("recall").number(r.total.recall());
  w.key("tp").count(r.total.tp).key("fp").count(r.total.fp).key("fn").count(r.total.fn);
  w.key("per_frame").begin_object();
  const auto& f = r.per_frame;
  using F = MaskFrameScore;
  write_column(w, "stamp_ns", f, [](JsonWriter& j, const F& x) { j.integer(x.stamp_ns); });
  write_column(w, "tp", f, [](JsonWriter& j, const F& x) { j.count(x.counts.tp); });
  write_column(w, "fp", f, [](JsonWriter& j, const F& x) { j.count(x.counts.fp); });
  write_column(w, "fn", f, [](JsonWriter& j, const F& x) { j.count(x.counts.fn); });
  write_column(w, "precision", f,
               [](JsonWriter& j, const F& x) { j.number(x.counts.precision()); });
  write_column(w, "recall", f, [](JsonWriter& j, const F& x) { j.number(x.counts.recall()); });
  w.end_object();
  return w.end_object().str();
}

// ---- poses ----

std::string to_table(const PoseErrors& r) {
  TextGrid g({true, false, true, false, true});
  g.row({"", "position", "", "orientation"});
  const auto add = [&](const char* name, double ErrorSummary::*field) {
    g.row({name, metres(r.position.*field), "m", degrees(r.orientation.*field), "deg"});
  };
  g.row({"pairs", whole(r.position.count), "", whole(r.orientation.count)});
  add("mean", &ErrorSummary::mean);
  add("median", &ErrorSummary::median);
  add("RMSE", &ErrorSummary::rmse);
  add("max", &ErrorSummary::max);
  return g.str("Pose error (orientation: angle of the relative rotation)");
}

std::string to_json(const PoseErrors& r) {
  JsonWriter w;
  w.begin_object().key("metric").string("pose");
  w.key("position_m");
  write_summary(w, r.position);
  w.key("orientation_deg");
  write_summary(w, r.orientation);
  w.key("per_pair").begin_object();
  w.key("position_m").numbers(r.position_errors_m);
  w.key("orientation_deg").numbers(r.orientation_errors_deg);
  w.end_object();
  return w.end_object().str();
}

}  // namespace ptg::eval
