// pteval tof: the ToF propagator replayed on a simulated scenario at each delay.
#include <algorithm>
#include <charconv>
#include <cmath>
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

#include "components/eval/core/json_writer.hpp"
#include "components/eval/core/mask_metrics.hpp"
#include "components/eval/core/plots.hpp"
#include "components/eval/core/report.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "tools/pteval/common.hpp"
#include "tools/pteval/tof_replay.hpp"

namespace ptg::pteval {

namespace {

// pteval tof: the ToF propagator replayed on a simulated scenario at each delay.
struct ToFRun {
  double delay_s = 0;
  double buffer_s = 0;  // the ring buffer's max_delay_s for this delay
  std::size_t buffer_frames = 0;
  ptg::tof::ReplayResult result;
  std::size_t subset2_frames = 0;
  ptg::eval::PixelCounts tracked;  // the paper's A2: only the frames with a true positive
  std::size_t tracked_frames = 0;
  double frame_ms_mean = std::nan("");
  double frame_ms_p95 = std::nan("");
  double frame_ms_max = std::nan("");
  double truth_ms_mean = std::nan("");
};

ToFRun summarise(double delay_s, ptg::tof::ReplayResult result) {
  ToFRun run;
  run.delay_s = delay_s;
  std::vector<double> ms;
  for (const auto& f : result.frames) {
    ms.push_back(static_cast<double>(f.processing_ns) / 1e6);
    if (f.after_first_ground_truth) ++run.subset2_frames;
    if (f.counts.tp == 0) continue;
    ++run.tracked_frames;
    run.tracked.tp += f.counts.tp;
    run.tracked.fp += f.counts.fp;
    run.tracked.fn += f.counts.fn;
  }
  if (!ms.empty()) {
    std::sort(ms.begin(), ms.end());
    double sum = 0;
    for (const double m : ms) sum += m;
    run.frame_ms_mean = sum / static_cast<double>(ms.size());
    // Nearest rank: the smallest time that at least 95% of the frames do not exceed.
    const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(ms.size())));
    run.frame_ms_p95 = ms[std::max<std::size_t>(rank, 1) - 1];
    run.frame_ms_max = ms.back();
  }
  if (!result.ground_truth_ns.empty()) {
    double sum = 0;
    for (const auto ns : result.ground_truth_ns) sum += static_cast<double>(ns) / 1e6;
    run.truth_ms_mean = sum / static_cast<double>(result.ground_truth_ns.size());
  }
  run.result = std::move(result);
  return run;
}

// The counters that say something was refused or lost, those that are not zero.
std::vector<std::pair<std::string, std::uint64_t>> refusals(const ptg::tof::PropagatorStats& s) {
  const std::vector<std::pair<std::string, std::uint64_t>> all{
      {"frames out of order", s.frames_out_of_order},
      {"frames of another size", s.frames_refused},
      {"ground truths older than the buffer", s.ground_truth_too_old},
      {"ground truths from the future", s.ground_truth_future},
      {"ground truths matching no frame", s.ground_truth_unmatched},
  };
  std::vector<std::pair<std::string, std::uint64_t>> out;
  for (const auto& r : all) {
    if (r.second > 0) out.push_back(r);
  }
  return out;
}

void write_counts(ptg::eval::JsonWriter& w, const ptg::eval::PixelCounts& c, std::size_t frames) {
  w.begin_object();
  w.key("frames").count(frames);
  w.key("tp").count(c.tp);
  w.key("fp").count(c.fp);
  w.key("fn").count(c.fn);
  w.key("precision").number(c.precision());
  w.key("recall").number(c.recall());
  w.end_object();
}

void write_stats(ptg::eval::JsonWriter& w, const ptg::tof::PropagatorStats& s) {
  w.begin_object();
  w.key("frames").count(s.frames);
  w.key("frames_out_of_order").count(s.frames_out_of_order);
  w.key("frames_refused").count(s.frames_refused);
  w.key("invalid_pixels").count(s.invalid_pixels);
  w.key("saturated_pixels").count(s.saturated_pixels);
  w.key("frame_gaps").count(s.frame_gaps);
  w.key("ground_truths").count(s.ground_truths);
  w.key("ground_truth_applied").count(s.ground_truth_applied);
  w.key("ground_truth_too_old").count(s.ground_truth_too_old);
  w.key("ground_truth_future").count(s.ground_truth_future);
  w.key("ground_truth_unmatched").count(s.ground_truth_unmatched);
  w.key("ground_truth_empty").count(s.ground_truth_empty);
  w.key("ground_truth_thinned").count(s.ground_truth_thinned);
  w.key("propagated_frames").count(s.propagated_frames);
  w.key("regions_rejected").count(s.regions_rejected);
  w.key("last_ground_truth_skew_s").number(s.last_ground_truth_skew_s);
  w.end_object();
}

constexpr double kMaxToFDelayS = 30;

// --delays 1,2,5 (repeatable), then --delay S (repeatable, as the scenarios' comments write it,
// checked by the table), each in the order given.
std::vector<double> tof_delays(const TofOptions& keys, const cli::ParsedArgs& args) {
  std::vector<std::string> texts;
  for (const auto& text : args.all(keys.delays)) {
    std::string_view list = text;
    while (true) {
      const auto comma = list.find(',');
      texts.emplace_back(list.substr(0, comma));
      if (comma == std::string_view::npos) break;
      list.remove_prefix(comma + 1);
    }
  }
  const auto single = args.all(keys.delay);
  if (texts.empty() && single.empty()) texts = {"1", "2", "5", "10"};
  std::vector<double> out;
  for (const auto& t : texts) {
    const double d = parse_number(t, "--delays");
    if (!(d > 0 && d <= kMaxToFDelayS)) {
      throw std::invalid_argument("--delays '" + t + "': each delay must be in (0, " +
                                  number_text(kMaxToFDelayS) + "] s");
    }
    out.push_back(d);
  }
  out.insert(out.end(), single.begin(), single.end());
  return out;
}

}  // namespace

int tof_command(const TofOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().size() != 1) return usage("tof", "expected one SCENARIO.yaml");
  ptg::tof::ReplayOptions base;
  std::vector<double> delays;
  try {
    delays = tof_delays(keys, args);
  } catch (const std::invalid_argument& e) {
    return usage("tof", e.what());
  }
  base.camera = args.value(keys.camera);
  base.truth_camera = args.get(keys.truth_camera).value_or("");
  base.start_s = args.value(keys.start);
  base.duration_s = args.get(keys.duration).value_or(0);  // 0: to the end
  base.ground_truth_hz = args.value(keys.ground_truth_hz);
  // The table knows each method by the name flow_method_from reads.
  base.propagator.flow = ptg::tof::flow_method_from(args.value(keys.flow)).value();
  const std::optional<double> min_precision = args.get(keys.min_precision);
  const std::optional<double> min_recall = args.get(keys.min_recall);

  const std::string& file = args.operands()[0];
  ptg::files::Diagnostics diagnostics;
  const auto scenario = ptg::sim::load_scenario(file, diagnostics);
  if (!diagnostics.all().empty()) std::cerr << diagnostics.format();
  if (diagnostics.has_errors()) return exit_status::pteval::kUnusableInput;
  if (base.start_s >= scenario.duration_s) {
    return usage("tof", "--start " + number_text(base.start_s) + " s is past the end of " + file +
                            " (" + number_text(scenario.duration_s) + " s)");
  }
  const double end = base.duration_s > 0
                         ? std::min(base.start_s + base.duration_s, scenario.duration_s)
                         : scenario.duration_s;
  base.duration_s = end - base.start_s;

  // The buffer holds the component's default max_delay_s; a longer delay needs a longer one.
  const ptg::tof::PropagatorConfig defaults = base.propagator;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  std::vector<ToFRun> runs;
  for (const double delay : delays) {
    ptg::tof::ReplayOptions options = base;
    options.delay_s = delay;
    if (delay > defaults.max_delay_s) {
      options.propagator.max_delay_s = delay + 0.5;
      if (const auto* cam = scenario.camera(options.camera)) {
        options.propagator.max_frames = std::max(
            defaults.max_frames,
            static_cast<std::size_t>(std::ceil(cam->fps * options.propagator.max_delay_s)) + 2);
      }
    }
    int shown = -1;
    const auto progress = [&](double share) {
      const int percent = static_cast<int>(std::floor(std::clamp(share, 0.0, 1.0) * 100));
      if (percent == shown) return;
      shown = percent;
      std::cerr << "\rpteval tof: delay " << delay << " s: " << percent << "%   " << std::flush;
    };
    auto run = summarise(delay, terminal ? ptg::tof::replay(scenario, options, progress)
                                         : ptg::tof::replay(scenario, options));
    run.buffer_s = options.propagator.max_delay_s;
    run.buffer_frames = options.propagator.max_frames;
    runs.push_back(std::move(run));
  }
  if (terminal) std::cerr << "\r" << std::string(40, ' ') << "\r" << std::flush;

  // What the figures were computed from.
  const ptg::sim::Camera& cam = *scenario.camera(base.camera);
  const std::string truth_source = base.truth_camera.empty()
                                       ? "whole bodies (sim.truth)"
                                       : "what camera " + base.truth_camera + " sees";
  const std::string flow{ptg::tof::flow_method_name(base.propagator.flow)};
  std::string delay_list;
  for (std::size_t i = 0; i < delays.size(); ++i) {
    delay_list += (i == 0 ? "" : i + 1 == delays.size() ? " and " : ", ") + number_text(delays[i]);
  }
  std::cout << scenario.name << " (" << file << "): camera " << cam.name << ", "
            << ptg::sim::model_name(cam.model) << " " << cam.depth.width << "x" << cam.depth.height
            << " at " << number_text(cam.fps) << " fps, " << number_text(base.start_s) << " s to "
            << number_text(end) << " s\n"
            << "ground truth: " << truth_source << ", taken at "
            << number_text(base.ground_truth_hz) << " Hz, applied at most "
            << number_text(defaults.max_ground_truth_hz) << " Hz, delayed " << delay_list << " s\n"
            << "propagator: flow " << flow << ", ring buffer " << number_text(defaults.max_delay_s)
            << " s";
  for (const auto& r : runs) {
    if (r.buffer_s != defaults.max_delay_s) {
      std::cout << ", " << number_text(r.buffer_s) << " s for the delay of "
                << number_text(r.delay_s) << " s";
    }
  }
  std::cout << "\n\n";

  std::cout << "accuracy: pixels of people against the simulator's labels, summed over the frames\n"
            << "         subset 1: all frames      subset 2: after the first   tracked: frames with"
               " tp > 0\n"
            << "                                   ground truth applied\n"
            << "delay s  frames precision  recall  frames precision  recall    frames precision  "
               "recall\n";
  const auto cells = [](std::size_t frames, const ptg::eval::PixelCounts& c) {
    std::ostringstream o;
    o << std::setw(6) << frames << std::setw(10) << fixed(c.precision(), 3) << std::setw(8)
      << fixed(c.recall(), 3);
    return o.str();
  };
  for (const auto& r : runs) {
    std::cout << std::left << std::setw(7) << number_text(r.delay_s) << std::right << "  "
              << cells(r.result.frames.size(), r.result.all) << "  "
              << cells(r.subset2_frames, r.result.after_first_truth) << "    "
              << cells(r.tracked_frames, r.tracked) << "\n";
  }
  std::cout << "\ncost: wall clock on this machine\n"
            << "         ToF frame ms        ground truth ms      ring buffer max\n"
            << "delay s    mean     p95       mean   applied        MB   frames\n";
  for (const auto& r : runs) {
    const auto& s = r.result.stats;
    std::cout << std::left << std::setw(7) << number_text(r.delay_s) << std::right << std::setw(8)
              << fixed(r.frame_ms_mean, 2) << std::setw(8) << fixed(r.frame_ms_p95, 2)
              << std::setw(11) << fixed(r.truth_ms_mean, 2) << std::setw(10)
              << (std::to_string(s.ground_truth_applied) + "/" + std::to_string(s.ground_truths))
              << std::setw(10) << fixed(static_cast<double>(r.result.max_buffer_bytes) / 1e6, 1)
              << std::setw(9) << r.result.max_buffered_frames << "\n";
  }
  bool any_refused = false;
  for (const auto& r : runs) {
    const auto list = refusals(r.result.stats);
    if (list.empty()) continue;
    if (!any_refused) std::cout << "\nrefused:\n";
    any_refused = true;
    std::cout << "  delay " << number_text(r.delay_s) << " s:";
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::cout << (i == 0 ? " " : ", ") << list[i].second << " " << list[i].first;
    }
    std::cout << "\n";
  }
  if (!any_refused) std::cout << "\nrefused: nothing\n";

  if (const auto f = args.get(keys.json)) {
    ptg::eval::JsonWriter w;
    w.begin_object();
    w.key("metric").string("tof_propagator");
    w.key("scenario").string(scenario.name);
    w.key("scenario_file").string(file);
    w.key("camera").begin_object();
    w.key("name").string(cam.name);
    w.key("model").string(ptg::sim::model_name(cam.model));
    w.key("width").integer(cam.depth.width);
    w.key("height").integer(cam.depth.height);
    w.key("fps").number(cam.fps);
    w.end_object();
    w.key("truth").begin_object();
    w.key("source").string(truth_source);
    w.key("camera");
    if (base.truth_camera.empty()) {
      w.null();
    } else {
      w.string(base.truth_camera);
    }
    w.key("hz").number(base.ground_truth_hz);
    w.key("voxel_m").number(base.truth_voxel_m);
    w.end_object();
    w.key("flow").string(flow);
    w.key("max_ground_truth_hz").number(defaults.max_ground_truth_hz);
    w.key("start_s").number(base.start_s);
    w.key("end_s").number(end);
    w.key("delays").begin_array();
    for (const auto& r : runs) {
      w.begin_object();
      w.key("delay_s").number(r.delay_s);
      w.key("all");
      write_counts(w, r.result.all, r.result.frames.size());
      w.key("after_first_truth");
      write_counts(w, r.result.after_first_truth, r.subset2_frames);
      w.key("tracked");
      write_counts(w, r.tracked, r.tracked_frames);
      w.key("frame_ms").begin_object();
      w.key("mean").number(r.frame_ms_mean);
      w.key("p95").number(r.frame_ms_p95);
      w.key("max").number(r.frame_ms_max);
      w.end_object();
      w.key("ground_truth_ms_mean").number(r.truth_ms_mean);
      w.key("buffer_s").number(r.buffer_s);
      w.key("buffer_max_frames").count(r.buffer_frames);
      w.key("max_buffer_mb").number(static_cast<double>(r.result.max_buffer_bytes) / 1e6);
      w.key("max_buffer_bytes").count(r.result.max_buffer_bytes);
      w.key("max_buffered_frames").count(r.result.max_buffered_frames);
      w.key("stats");
      write_stats(w, r.result.stats);
      w.end_object();
    }
    w.end_array();
    w.end_object();
    if (!write_file(*f, w.str() + "\n")) return exit_status::pteval::kWriteFailed;
  }
  if (const auto f = args.get(keys.svg)) {
    // plot_series has no dashes: the subsets are told apart by name (the legend is narrow).
    std::vector<ptg::eval::Series> series{{"precision, subset 1", {}},
                                          {"recall, subset 1", {}},
                                          {"precision, subset 2", {}},
                                          {"recall, subset 2", {}}};
    for (const auto& r : runs) {
      series[0].points.push_back({r.delay_s, r.result.all.precision()});
      series[1].points.push_back({r.delay_s, r.result.all.recall()});
      series[2].points.push_back({r.delay_s, r.result.after_first_truth.precision()});
      series[3].points.push_back({r.delay_s, r.result.after_first_truth.recall()});
    }
    ptg::eval::SeriesPlotOptions options;
    options.title = "ToF propagator: " + scenario.name + ", " + cam.name + " (" + flow +
                    "), truth: " + truth_source;
    options.x_label =
        "ground-truth delay, s (subset 1: all frames; 2: after the first ground truth)";
    options.y_label = "per-pixel precision and recall";
    options.y_range = std::pair{0.0, 1.0};
    if (!write_file(*f, ptg::eval::plot_series(series, options))) {
      return exit_status::pteval::kWriteFailed;
    }
  }

  // The goals hold at every delay, on subset 2 (the frames the propagator can answer). No
  // figure (no frame of subset 2, or nothing segmented) meets no goal.
  bool below = false;
  for (const auto& r : runs) {
    const auto& c = r.result.after_first_truth;
    for (const auto& [name, value, goal] :
         {std::tuple{"precision", c.precision(), min_precision.value_or(-1.0)},
          std::tuple{"recall", c.recall(), min_recall.value_or(-1.0)}}) {
      if (goal < 0 || value >= goal) continue;
      std::cerr << "pteval: below the goal at delay " << number_text(r.delay_s) << " s: subset 2 "
                << name << " " << (std::isfinite(value) ? fixed(value, 4) : "none") << " (min "
                << number_text(goal) << ", " << r.subset2_frames << " frames)\n";
      below = true;
    }
  }
  if (below) return exit_status::pteval::kGoalMissed;
  return exit_status::kSuccess;
}

}  // namespace ptg::pteval
