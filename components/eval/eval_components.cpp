// eval.tracks: pteval on live topics. Tracks and the truth in, the tracker's accuracy so far in
// the log every `log_every_s`, and the full tables and JSON in a file when the run stops.
#include <fstream>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/eval/convert.hpp"
#include "components/eval/core/report.hpp"

namespace ptg::component {
namespace {

struct TrackScorerParams {
  double threshold_m = 1.0;
  eval::TrackStates states = eval::TrackStates::kConfirmed;
  double log_every_s = 10.0;
  std::string report;
};

const ParamTable<TrackScorerParams>& track_scorer_params() {
  using P = TrackScorerParams;
  static const auto table =
      ParamTable<P>()
          .param("threshold_m", &P::threshold_m, "m", {0.05, 10},
                 "match distance; the report also scores at half of it")
          .choice("states", &P::states,
                  {{"confirmed", eval::TrackStates::kConfirmed},
                   {"lost", eval::TrackStates::kConfirmedAndLost},
                   {"all", eval::TrackStates::kAll}},
                  "which tracks count: confirmed, also lost, or every track")
          .param("log_every_s", &P::log_every_s, "s", {0.5, 3600},
                 "how often the scores so far are logged")
          .text("report", &P::report, {},
                "file for the tables when the run stops (and FILE.json); empty: log only")
          .writes_file();
  return table;
}

constexpr In<msg::GroundTruth> kTruth{"truth"};
constexpr In<msg::Tracks> kTracks{"tracks"};

class TrackScorer final : public Component {
 public:
  explicit TrackScorer(Setup& setup)
      : TrackScorer(setup, track_scorer_params().from(setup.params())) {}
  TrackScorer(Setup& setup, const TrackScorerParams& p)
      : states_(p.states), threshold_m_(p.threshold_m), report_(p.report) {
    setup.on(kTruth, [this](const msg::GroundTruth& t, Context&) {
      truth_.push_back(eval::truth_sample(t));
    });
    setup.on(kTracks, [this](const msg::Tracks& t, Context&) {
      tracks_.push_back(eval::track_sample(t, states_));
    });
    setup.every(period_of(1.0 / p.log_every_s), [this](TimeNs, Context& ctx) { log_so_far(ctx); });
  }

  void stop(Context& ctx) override {
    log_so_far(ctx);
    if (report_.empty()) return;
    const auto frames = eval::align(truth_, tracks_, eval::kTruthGapNs);
    std::ofstream out(report_);
    std::vector<eval::TrackingScores> scores;
    for (const double t : {threshold_m_, threshold_m_ / 2}) {
      scores.push_back(eval::score_tracking(frames, t));
      out << eval::to_table(scores.back()) << "\n";
    }
    std::ofstream(report_ + ".json") << eval::to_json(scores) << "\n";
    if (!out) ctx.log(LogLevel::kError, "cannot write " + report_);
  }

 private:
  void log_so_far(Context& ctx) const {
    const auto frames = eval::align(truth_, tracks_, eval::kTruthGapNs);
    if (frames.empty()) {
      ctx.log(LogLevel::kInfo, "no tracks with truth yet (" + std::to_string(truth_.size()) +
                                   " truth, " + std::to_string(tracks_.size()) +
                                   " tracks messages)");
      return;
    }
    const auto mot = eval::score_clear_mot(frames, threshold_m_);
    const auto idf1 = eval::score_idf1(frames, threshold_m_);
    ctx.log(LogLevel::kInfo, std::to_string(frames.size()) + " frames: MOTA " +
                                 std::to_string(mot.mota) + ", IDF1 " + std::to_string(idf1.idf1) +
                                 ", ID switches " + std::to_string(mot.id_switches) + " (within " +
                                 std::to_string(threshold_m_).substr(0, 4) + " m)");
  }

  eval::TrackStates states_;
  double threshold_m_;
  std::string report_;
  std::vector<eval::Sample> truth_;
  std::vector<eval::Sample> tracks_;
};

Contract tracks() {
  return Contract("eval.tracks",
                  "pteval on live topics: the tracker's CLEAR MOT, IDF1 and HOTA against the truth")
      .input(kTruth, "from sim.truth (or labelled truth played back)")
      .input(kTracks, "from tracker.people")
      .params(track_scorer_params())
      .implementation<TrackScorer>();
}

}  // namespace

PTG_REGISTER_COMPONENT(tracks)

}  // namespace ptg::component
