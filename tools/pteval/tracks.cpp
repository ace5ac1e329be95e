// pteval tracks, flow, detections, masks, em and sweep: what was said against what was true,
// read from recordings.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "components/counter/zones_file.hpp"
#include "components/eval/convert.hpp"
#include "components/eval/core/detection_metrics.hpp"
#include "components/eval/core/json_writer.hpp"
#include "components/eval/core/mask_metrics.hpp"
#include "components/eval/core/plots.hpp"
#include "components/eval/core/report.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "components/tracker/core/em.hpp"
#include "tools/pteval/common.hpp"

namespace ptg::pteval {

namespace {

struct TrackStreams {
  std::vector<ptg::eval::Sample> truth;
  std::vector<ptg::eval::Sample> tracks;
};

// The truth and the tracks of a recording; `truth` and `tracks` empty: the only topic of the type.
TrackStreams read_tracks(Recording& rec, const std::string& asked_truth,
                         const std::string& asked_tracks, const std::string& states_text) {
  const auto truth_topic = rec.topic_for("GroundTruth", asked_truth);
  const auto tracks_topic = rec.topic_for("Tracks", asked_tracks);
  const auto states = ptg::eval::parse_track_states(states_text);
  TrackStreams s;
  rec.each([&](const std::string& topic, std::span<const std::byte> payload) {
    if (topic == truth_topic) {
      s.truth.push_back(ptg::eval::truth_sample(decode<ptg::msg::GroundTruth>(payload)));
    } else if (topic == tracks_topic) {
      s.tracks.push_back(ptg::eval::track_sample(decode<ptg::msg::Tracks>(payload), states));
    }
  });
  return s;
}

// The pieces of one run read as one (a recorder restarted with `numbered: true` writes one file
// per start). A restarted tracker numbers its tracks afresh: each piece's track ids are moved past
// the earlier pieces', so that its tracks count as new ones. Pieces must follow each other in
// time; a piece that starts before the previous one ends is refused with both names.
struct RunPieces {
  TrackStreams streams;
  std::string files;  // "a.mcap" or "a.mcap + b.mcap"
  std::uint64_t malformed = 0;
  std::string error;
};

RunPieces read_run(const std::vector<std::string>& files, const std::string& asked_truth,
                   const std::string& asked_tracks, const std::string& states) {
  RunPieces run;
  std::uint32_t id_offset = 0;
  std::int64_t previous_end = std::numeric_limits<std::int64_t>::min();
  std::string previous_file;
  for (const auto& file : files) {
    Recording rec{file};
    auto piece = read_tracks(rec, asked_truth, asked_tracks, states);
    run.files += (run.files.empty() ? "" : " + ") + file;
    run.malformed += rec.malformed;
    std::int64_t first = std::numeric_limits<std::int64_t>::max();
    std::int64_t last = std::numeric_limits<std::int64_t>::min();
    std::uint32_t max_id = 0;
    for (const auto* stream : {&piece.truth, &piece.tracks}) {
      for (const auto& sample : *stream) {
        first = std::min(first, sample.stamp_ns);
        last = std::max(last, sample.stamp_ns);
      }
    }
    for (auto& sample : piece.tracks) {
      for (auto& object : sample.objects) {
        object.id += id_offset;
        max_id = std::max(max_id, object.id);
      }
    }
    if (first < previous_end) {
      run.error = file;
      run.error += " starts before " + previous_file;
      run.error += " ends: give the pieces of a run in the order they were recorded";
      return run;
    }
    if (last != std::numeric_limits<std::int64_t>::min()) previous_end = last;
    previous_file = file;
    id_offset = std::max(id_offset, max_id);
    for (auto& sample : piece.truth) run.streams.truth.push_back(std::move(sample));
    for (auto& sample : piece.tracks) run.streams.tracks.push_back(std::move(sample));
  }
  return run;
}

std::vector<ptg::eval::Frame> frames_of(TrackStreams s) {
  return ptg::eval::align(std::move(s.truth), std::move(s.tracks), ptg::eval::kTruthGapNs);
}

std::string seconds_text(const std::vector<ptg::eval::Frame>& frames) {
  if (frames.empty()) return "0 s";
  std::ostringstream o;
  o.precision(1);
  o << std::fixed << static_cast<double>(frames.back().stamp_ns - frames.front().stamp_ns) / 1e9
    << " s";
  return o.str();
}

// "HH:MM:SS[.mmm]" as seconds of the day; nullopt when malformed.
std::optional<double> time_of_day(const std::string& text) {
  int h = 0;
  int m = 0;
  double s = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d:%d:%lf%c", &h, &m, &s, &tail) != 3) return std::nullopt;
  if (h < 0 || h > 23 || m < 0 || m > 59 || s < 0 || s >= 60) return std::nullopt;
  return h * 3600.0 + m * 60.0 + s;
}

// The local time of day of a stamp, in seconds.
double local_seconds(std::int64_t stamp_ns) {
  const std::time_t t = static_cast<std::time_t>(stamp_ns / 1'000'000'000);
  std::tm local{};
  localtime_r(&t, &local);
  return local.tm_hour * 3600.0 + local.tm_min * 60.0 + local.tm_sec +
         static_cast<double>(stamp_ns % 1'000'000'000) / 1e9;
}

}  // namespace

int tracks_command(const TracksOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().empty()) return usage("tracks", "expected a RECORDING.mcap");
  std::vector<std::pair<double, double>> excluded;
  for (const auto& window : args.all(keys.exclude)) {
    const auto dash = window.find('-');
    const auto from = time_of_day(window.substr(0, dash));
    const auto to = dash == std::string::npos ? std::nullopt : time_of_day(window.substr(dash + 1));
    if (!from || !to || *to < *from) {
      return usage("tracks", "--exclude " + window +
                                 ": expected FROM-TO as HH:MM:SS[.mmm]-HH:MM:SS[.mmm], FROM "
                                 "before TO");
    }
    excluded.emplace_back(*from, *to);
  }
  const std::string states = args.value(keys.states);
  auto run = read_run(args.operands(), args.get(keys.truth).value_or(""),
                      args.get(keys.tracks).value_or(""), states);
  if (!run.error.empty()) {
    std::cerr << "pteval: " << run.error << "\n";
    return exit_status::pteval::kUnusableInput;
  }
  const std::string& files = run.files;
  auto frames = frames_of(std::move(run.streams));
  if (!excluded.empty()) {
    const auto before = frames.size();
    std::erase_if(frames, [&](const ptg::eval::Frame& f) {
      const double t = local_seconds(f.stamp_ns);
      return std::any_of(excluded.begin(), excluded.end(),
                         [&](const auto& w) { return t >= w.first && t <= w.second; });
    });
    std::cout << files << ": " << before - frames.size() << " of " << before
              << " frames left out (--exclude)\n";
  }
  if (frames.empty()) {
    std::cerr << "pteval: " << files << ": no tracks message has truth within "
              << ptg::eval::kTruthGapNs / 1'000'000 << " ms\n";
    return exit_status::pteval::kUnusableInput;
  }
  auto thresholds = args.all(keys.thresholds);
  if (thresholds.empty()) thresholds = {1.0, 0.5};
  std::cout << files << ": " << frames.size() << " frames of tracks against the truth over "
            << seconds_text(frames) << " (" << states << " tracks)\n";
  std::vector<ptg::eval::TrackingScores> scores;
  for (const double t : thresholds) {
    scores.push_back(ptg::eval::score_tracking(frames, t));
    std::cout << "\n" << ptg::eval::to_table(scores.back());
  }
  if (run.malformed > 0) std::cout << "\n" << run.malformed << " messages did not decode\n";
  if (const auto f = args.get(keys.json); f && !write_file(*f, ptg::eval::to_json(scores) + "\n")) {
    return exit_status::pteval::kWriteFailed;
  }
  const auto& first_mot = scores.front().clear_mot;
  const auto& first_idf1 = scores.front().idf1;
  if (const auto f = args.get(keys.svg)) {
    ptg::eval::TrackPlotOptions options;
    options.title = "Tracks (solid) against truth (dashed): " + files;
    for (const auto& m : first_idf1.matches) {
      options.hypothesis_to_truth[m.hypothesis_id] = m.truth_id;
    }
    if (!write_file(*f, ptg::eval::plot_tracks(frames, options))) {
      return exit_status::pteval::kWriteFailed;
    }
  }
  const double min_mota = args.get(keys.min_mota).value_or(-1e300);
  const double min_idf1 = args.get(keys.min_idf1).value_or(-1e300);
  if (!(first_mot.mota >= min_mota) || !(first_idf1.idf1 >= min_idf1)) {
    std::cerr << "pteval: below the goal at " << thresholds[0] << " m: MOTA " << first_mot.mota
              << " (min " << min_mota << "), IDF1 " << first_idf1.idf1 << " (min " << min_idf1
              << ")\n";
    return exit_status::pteval::kGoalMissed;
  }
  return exit_status::kSuccess;
}

int flow_command(const FlowOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().size() != 1) return usage("flow", "expected one RECORDING.mcap");
  const std::string zones_file = args.value(keys.zones).string();
  const auto zones = ptg::counting::load_zones_or_throw(zones_file);
  Recording rec{args.operands()[0]};
  const auto truth_topic = rec.topic_for("GroundTruth", args.get(keys.truth).value_or(""));
  const auto events_topic = rec.topic_for("FlowEvent", args.get(keys.events).value_or(""));
  std::map<std::uint32_t, std::vector<ptg::counting::TrajectoryPoint>> paths;
  std::vector<ptg::eval::FlowEvent> counted;
  rec.each([&](const std::string& topic, std::span<const std::byte> payload) {
    if (topic == truth_topic) {
      const auto g = decode<ptg::msg::GroundTruth>(payload);
      for (const auto& p : g.people()) {
        paths[p.id()].push_back({g.header().stamp_ns(), p.position().x(), p.position().y()});
      }
    } else if (topic == events_topic) {
      counted.push_back(ptg::eval::flow_event(decode<ptg::msg::FlowEvent>(payload)));
    }
  });
  std::vector<ptg::eval::FlowEvent> truth;
  for (auto& [id, path] : paths) {
    std::stable_sort(path.begin(), path.end(),
                     [](const auto& x, const auto& y) { return x.stamp_ns < y.stamp_ns; });
    for (const auto& e : ptg::counting::zone_crossings(zones, id, path)) {
      truth.push_back(ptg::eval::flow_event(e));
    }
  }
  const auto tolerance = static_cast<std::int64_t>(args.value(keys.tolerance) * 1e9);
  const auto m = ptg::eval::score_flow(truth, counted, tolerance);
  std::cout << rec.file << ": " << counted.size() << " counted events against " << truth.size()
            << " real crossings of " << paths.size() << " people (zones " << zones_file << ")\n\n"
            << ptg::eval::to_table(m);
  if (const auto f = args.get(keys.json); f && !write_file(*f, ptg::eval::to_json(m) + "\n")) {
    return exit_status::pteval::kWriteFailed;
  }
  const double goal = args.get(keys.min_accuracy).value_or(-1e300);
  if (!(m.both.accuracy >= goal)) {
    std::cerr << "pteval: flow accuracy " << m.both.accuracy << " is below " << goal << "\n";
    return exit_status::pteval::kGoalMissed;
  }
  return exit_status::kSuccess;
}

namespace {

// Recall (TP, FN) from the people seen, precision (FP) from everyone: equal without --scenario.
ptg::eval::DetectionScores merged(ptg::eval::DetectionScores seen,
                                  const ptg::eval::DetectionScores& everyone) {
  seen.fp = everyone.fp;
  seen.precision = everyone.precision;
  return seen;
}

}  // namespace

int detections_command(const DetectionsOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().size() != 1) return usage("detections", "expected one RECORDING.mcap");
  Recording rec{args.operands()[0]};
  const auto truth_topic = rec.topic_for("GroundTruth", args.get(keys.truth).value_or(""));
  const auto detections_topic = rec.topic_for("Detections", args.get(keys.detections).value_or(""));
  std::vector<ptg::eval::Sample> truth;
  std::map<std::uint32_t, double> height_of;  // person id -> height, m
  std::map<std::string, std::vector<ptg::eval::Sample>> per_camera;
  rec.each([&](const std::string& topic, std::span<const std::byte> payload) {
    if (topic == truth_topic) {
      const auto g = decode<ptg::msg::GroundTruth>(payload);
      for (const auto& p : g.people()) height_of[p.id()] = p.height_m();
      truth.push_back(ptg::eval::truth_sample(g));
    } else if (topic == detections_topic) {
      const auto d = decode<ptg::msg::Detections>(payload);
      ptg::eval::Sample s{d.header().stamp_ns(), {}};
      for (const auto& det : d.items()) {
        s.objects.push_back({det.index(), det.centroid().x(), det.centroid().y()});
      }
      per_camera[d.camera().to_string()].push_back(std::move(s));
    }
  });
  const double threshold = args.value(keys.threshold);
  std::optional<ptg::sim::Scenario> scenario;
  if (const auto file = args.get(keys.scenario)) {
    scenario = ptg::sim::load_scenario_or_throw(file->string());
  }
  const double max_range = args.value(keys.max_range);
  const std::string seen_at = args.value(keys.seen_at);
  std::vector<ptg::eval::Frame> all, all_everyone;
  std::string json = "[";
  std::cout << rec.file << ": " << per_camera.size() << " cameras\n";
  for (auto& [camera, samples] : per_camera) {
    const ptg::sim::Camera* cam = scenario ? scenario->camera(camera) : nullptr;
    if (scenario && cam == nullptr) {
      std::cerr << "pteval: camera '" << camera
                << "' is not in the scenario: all its truth counts\n";
    }
    std::vector<ptg::eval::Sample> seen = truth;
    if (cam != nullptr) {
      const Eigen::Vector2d at = cam->pose.translation().head<2>();
      const auto near = [&](const ptg::eval::Object& o) {
        return (Eigen::Vector2d(o.x, o.y) - at).norm() <= max_range;
      };
      for (auto& s : seen) {
        std::erase_if(s.objects, [&](const ptg::eval::Object& o) {
          const double h = height_of.count(o.id) != 0 ? height_of.at(o.id) : 1.75;
          const double z = seen_at == "head" ? h - 0.1 : h / 2;
          return !near(o) || !ptg::sim::camera_sees(*cam, Eigen::Vector3d(o.x, o.y, z));
        });
      }
      for (auto& s : samples) std::erase_if(s.objects, [&](const auto& o) { return !near(o); });
    }
    // Recall against the people the camera sees; precision against everyone, so that a person
    // at the edge of the view, found though counted unseen, is not a false detection.
    const auto frames = ptg::eval::align(seen, samples, ptg::eval::kTruthGapNs);
    const auto everyone = ptg::eval::align(truth, std::move(samples), ptg::eval::kTruthGapNs);
    const auto scores = merged(ptg::eval::score_detections(frames, threshold),
                               ptg::eval::score_detections(everyone, threshold));
    std::cout << "\n" << camera << ": " << ptg::eval::to_table(scores);
    json += (json.size() > 1 ? "," : "") + ptg::eval::to_json(scores);
    all.insert(all.end(), frames.begin(), frames.end());
    all_everyone.insert(all_everyone.end(), everyone.begin(), everyone.end());
  }
  const auto total = merged(ptg::eval::score_detections(all, threshold),
                            ptg::eval::score_detections(all_everyone, threshold));
  std::cout << "\nall cameras: " << ptg::eval::to_table(total);
  json += (json.size() > 1 ? "," : "") + ptg::eval::to_json(total) + "]\n";
  if (const auto f = args.get(keys.json); f && !write_file(*f, json)) {
    return exit_status::pteval::kWriteFailed;
  }
  return exit_status::kSuccess;
}

namespace {

ptg::eval::MaskView view_of(const ptg::msg::HumanSegmentation& s) {
  return {s.width(), s.height(),
          std::span(reinterpret_cast<const std::uint8_t*>(s.mask().data()), s.mask().size())};
}

}  // namespace

int masks_command(const MasksOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().size() != 1) return usage("masks", "expected one RECORDING.mcap");
  // sink.record takes one topic per type: the truth masks may come from a second recording.
  Recording rec{args.operands()[0]};
  Recording truth_rec{args.get(keys.truth_file).value_or(args.operands()[0]).string()};
  const auto truth_topic = truth_rec.topic_for("HumanSegmentation", args.value(keys.truth));
  const auto estimate_topic = rec.topic_for("HumanSegmentation", args.value(keys.estimate));
  std::map<std::int64_t, ptg::msg::HumanSegmentation> truth, estimate;
  const auto collect = [](const std::string& wanted, auto& into) {
    return [&wanted, &into](const std::string& topic, std::span<const std::byte> payload) {
      if (topic != wanted) return;
      auto s = decode<ptg::msg::HumanSegmentation>(payload);
      into[s.header().stamp_ns()] = std::move(s);
    };
  };
  rec.each(collect(estimate_topic, estimate));
  truth_rec.each(collect(truth_topic, truth));
  ptg::eval::MaskScorer scorer;
  std::size_t unpaired = 0;
  for (const auto& [stamp, e] : estimate) {
    const auto t = truth.find(stamp);
    if (t == truth.end()) {
      ++unpaired;
      continue;
    }
    scorer.add(stamp, view_of(e), view_of(t->second));
  }
  std::cout << rec.file << ": " << scorer.metrics().per_frame.size() << " masks paired by stamp, "
            << unpaired << " without truth\n\n"
            << ptg::eval::to_table(scorer.metrics());
  if (const auto f = args.get(keys.json);
      f && !write_file(*f, ptg::eval::to_json(scorer.metrics()) + "\n")) {
    return exit_status::pteval::kWriteFailed;
  }
  return exit_status::kSuccess;
}

int em_command(const EmOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().size() != 1) return usage("em", "expected one RECORDING.mcap");
  Recording rec{args.operands()[0]};
  const auto truth_topic = rec.topic_for("GroundTruth", args.get(keys.truth).value_or(""));
  const auto detections_topic = rec.topic_for("Detections", args.get(keys.detections).value_or(""));
  const double radius = args.value(keys.radius);
  std::vector<ptg::eval::Sample> truth;
  std::vector<ptg::msg::Detections> detections;
  rec.each([&](const std::string& topic, std::span<const std::byte> payload) {
    if (topic == truth_topic) {
      truth.push_back(ptg::eval::truth_sample(decode<ptg::msg::GroundTruth>(payload)));
    } else if (topic == detections_topic) {
      detections.push_back(decode<ptg::msg::Detections>(payload));
    }
  });
  // Each detection joins the one person within `radius` (the truth at its stamp); ambiguous
  // ones, near two people, are left out. One sample per person and stamp: the first camera's.
  std::vector<ptg::eval::Sample> measured;
  for (const auto& d : detections) {
    ptg::eval::Sample s{d.header().stamp_ns(), {}};
    for (const auto& det : d.items())
      s.objects.push_back({0, det.centroid().x(), det.centroid().y()});
    measured.push_back(std::move(s));
  }
  const auto frames = ptg::eval::align(truth, measured, ptg::eval::kTruthGapNs);
  std::map<std::uint32_t, std::map<std::int64_t, Eigen::Vector2d>> by_person;
  for (const auto& f : frames) {
    for (const auto& m : f.hypotheses) {
      std::vector<std::uint32_t> near;
      for (const auto& t : f.truth) {
        if (std::hypot(t.x - m.x, t.y - m.y) <= radius) near.push_back(t.id);
      }
      if (near.size() == 1) by_person[near[0]].emplace(f.stamp_ns, Eigen::Vector2d(m.x, m.y));
    }
  }
  std::vector<ptg::tracking::Trajectory> trajectories;
  for (const auto& [id, samples] : by_person) {
    // A gap of a second or more is another appearance of the person: another trajectory.
    ptg::tracking::Trajectory t;
    std::int64_t previous = 0;
    for (const auto& [stamp, p] : samples) {
      if (!t.stamps_ns.empty() && stamp - previous > 1'000'000'000) {
        trajectories.push_back(std::move(t));
        t = {};
      }
      t.stamps_ns.push_back(stamp);
      t.positions.push_back(p);
      previous = stamp;
    }
    if (!t.stamps_ns.empty()) trajectories.push_back(std::move(t));
  }
  ptg::tracking::EmOptions options;
  // The table's range keeps the count within int.
  options.max_iterations = static_cast<int>(args.value(keys.iterations));
  // On a terminal one line rewritten in place; in a log, every tenth iteration.
  const bool terminal = isatty(STDERR_FILENO) != 0;
  options.on_iteration = [terminal](int i, double ll) {
    if (terminal) {
      std::cerr << "\rpteval em: iteration " << i << ", log-likelihood " << ll << "   "
                << std::flush;
    } else if (i % 10 == 0) {
      std::cerr << "pteval em: iteration " << i << ", log-likelihood " << ll << "\n";
    }
  };
  std::cout << rec.file << ": " << trajectories.size() << " trajectories of " << by_person.size()
            << " people from " << detections.size() << " detection messages\n";
  const auto r = ptg::tracking::estimate_noise(trajectories, options);
  if (terminal) std::cerr << "\n";
  const auto& R = r.model.measurement_cov;
  std::cout << "EM: " << r.iterations << " iterations, "
            << (r.converged ? "converged" : "not converged") << ", " << r.samples << " samples, "
            << r.skipped_trajectories << " trajectories too short\n"
            << "q = " << r.model.accel_density << " m^2/s^3, R = [[" << R(0, 0) << ", " << R(0, 1)
            << "], [" << R(1, 0) << ", " << R(1, 1) << "]] m^2 (sigma " << std::sqrt(R(0, 0))
            << " m, " << std::sqrt(R(1, 1)) << " m)\n\n"
            << "tracker.people params:\n  params: { accel_density: " << r.model.accel_density
            << ", r_xx: " << R(0, 0) << ", r_yy: " << R(1, 1) << ", r_xy: " << R(0, 1) << " }\n";
  return r.samples > 0 ? exit_status::kSuccess : exit_status::pteval::kUnusableInput;
}

int sweep_command(const SweepOptions& keys, const cli::ParsedArgs& args) {
  const auto& operands = args.operands();
  if (operands.size() < 2) return usage("sweep", "expected PARAM and VALUE=RECORDING...");
  const std::string& param = operands[0];
  const double threshold = args.value(keys.threshold);
  const std::string truth = args.get(keys.truth).value_or("");
  const std::string tracks = args.get(keys.tracks).value_or("");
  const std::string states = args.value(keys.states);
  std::vector<ptg::eval::Series> series{{"MOTA", {}}, {"IDF1", {}}, {"HOTA", {}}};
  std::cout << param << "  MOTA  IDF1  HOTA  (at " << threshold << " m)\n";
  for (std::size_t i = 1; i < operands.size(); ++i) {
    const auto& pair = operands[i];
    const auto eq = pair.find('=');
    if (eq == std::string::npos) return usage("sweep", "'" + pair + "': expected VALUE=RECORDING");
    const double x = parse_number(pair.substr(0, eq), "sweep value");
    Recording rec{pair.substr(eq + 1)};
    const auto r =
        ptg::eval::score_tracking(frames_of(read_tracks(rec, truth, tracks, states)), threshold);
    series[0].points.push_back({x, r.clear_mot.mota});
    series[1].points.push_back({x, r.idf1.idf1});
    series[2].points.push_back({x, r.hota.hota});
    std::cout << x << "  " << r.clear_mot.mota << "  " << r.idf1.idf1 << "  " << r.hota.hota
              << "\n";
  }
  ptg::eval::SeriesPlotOptions options;
  options.title = "Tracking accuracy against " + param;
  options.x_label = param;
  options.y_label = "score at " + std::to_string(threshold).substr(0, 4) + " m";
  return write_file(args.value(keys.out), ptg::eval::plot_series(series, options))
             ? exit_status::kSuccess
             : exit_status::pteval::kWriteFailed;
}

}  // namespace ptg::pteval
