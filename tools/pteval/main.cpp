// pteval: how good is it? Tracks against the truth (CLEAR MOT, IDF1, HOTA), flow counts against
// the real crossings, segmentation masks and poses against theirs, read from recordings; and the
// EM estimate of the tracker's noise from recorded detections.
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

#include <unistd.h>

#include "components/counter/zones_file.hpp"
#include "components/eval/convert.hpp"
#include "components/eval/core/detection_metrics.hpp"
#include "components/eval/core/json_writer.hpp"
#include "components/eval/core/mask_metrics.hpp"
#include "components/eval/core/plots.hpp"
#include "components/eval/core/report.hpp"
#include "components/record/core/mcap.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "components/tof/sim_replay.hpp"
#include "components/tracker/core/em.hpp"
#include "idl/msgs/serialize.hpp"

namespace {

constexpr int kOk = 0;
constexpr int kUsage = 1;
constexpr int kInvalid = 2;
constexpr int kBelowGoal = 4;

constexpr std::string_view kHelp = R"(NAME
    pteval - ptgraph's measuring stick: accuracy of tracks, flow counts, masks and poses

SYNOPSIS
    pteval tracks RECORDING.mcap [--truth TOPIC] [--tracks TOPIC] [--states confirmed|lost|all]
                  [--threshold M]... [--json FILE] [--svg FILE] [--min-mota X] [--min-idf1 X]
    pteval flow RECORDING.mcap --zones FILE [--truth TOPIC] [--events TOPIC] [--tolerance-s S]
                  [--json FILE] [--min-accuracy X]
    pteval detections RECORDING.mcap [--truth TOPIC] [--detections TOPIC] [--threshold M]
                      [--scenario FILE [--max-range M] [--seen-at middle|head]]
                  [--json FILE]
    pteval masks RECORDING.mcap --truth TOPIC --estimate TOPIC [--truth-file REC] [--json FILE]
    pteval poses RECORDING.mcap [--estimate TOPIC] [--truth TOPIC] [--max-gap-s S]
                 [--frame base|cube] [--scenario FILE] [--cube-height M] [--tags TOPIC]...
                 [--stamp-tolerance-s S] [--max-position-rmse M] [--max-orientation-rmse DEG]
                 [--json FILE]
    pteval em RECORDING.mcap [--truth TOPIC] [--detections TOPIC] [--radius M] [--iterations N]
    pteval sweep PARAM VALUE=RECORDING.mcap... -o OUT.svg [--threshold M] [--states S]
    pteval tof SCENARIO.yaml --camera NAME [--delays 1,2,5,10] [--truth-camera NAME]
               [--flow dis|tvl1|farneback] [--duration S] [--start S] [--ground-truth-hz HZ]
               [--json FILE] [--svg FILE] [--min-precision P] [--min-recall R]
    pteval --help

DESCRIPTION
    pteval reads what sink.record wrote (MCAP with the catalog's CDR payloads) and compares
    what the components said with what was true: the simulator's GroundTruth (sim.truth), the
    simulated ToF truth masks (sim.tof truth_mask), or labels recorded from a real rig. Topics
    default to the only topic of the needed type in the recording; name one when there are
    several. pteval tof reads a scenario instead and runs the ToF propagator on it. Every
    figure it prints says what it was computed from.

COMMANDS
    tracks RECORDING [options]
        Tracks (Tracks) against the truth (GroundTruth) on the floor. Each tracks message is
        compared with the truth interpolated at its stamp. Prints CLEAR MOT (MOTA, MOTP in
        metres, ID switches, fragmentations, mostly tracked / partially / mostly lost), IDF1
        (IDP, IDR) and HOTA (DetA, AssA, LocA) at each --threshold (default 1.0 and 0.5 m).
        --states: which tracks count: confirmed (default), lost (confirmed and lost), all.
        --json FILE: every result as one JSON array. --svg FILE: tracks against the truth from
        above, each track in the colour of the person IDF1 matched it to.
        --min-mota X, --min-idf1 X: exit 4 when the first threshold's value is below X.

    flow RECORDING --zones FILE [options]
        Counted crossings (FlowEvent, from counter.flow) against the real ones: every time a
        person of the GroundTruth goes from zone A to zone B or back (the zones file of the
        counter; a U-turn is no crossing). A counted event stands for the instant halfway
        between its first point in its first zone and its last point in the other; it matches
        a real crossing of the same direction within --tolerance-s (default 2 s), one to one.
        Prints TP, FN, FP, precision, recall and accuracy = TP / (TP + FN + FP) (seed 003
        section 2.8.2) for A->B, B->A and both. --min-accuracy X: exit 4 below X.

    detections RECORDING [options]
        A detector's Detections against the people of the GroundTruth interpolated at each
        message's stamp, per camera (the messages' camera field) and for all together: each
        frame's detections paired one to one with people within --threshold (default 0.3 m)
        on the floor; precision and recall. Without --scenario every person of the truth
        counts, seen by the camera or not. --scenario FILE: a camera of that name in the
        scenario (set the detector's camera param to it) counts only the people whose middle
        (--seen-at middle, the default: half their height) or head (--seen-at head, 0.1 m
        below its top: for a top-view camera) is inside its image and range, and, with the
        detections, only those within
        --max-range (default 6 m) of it on the floor; occlusion is not known, so people hidden
        behind others still count as missed.

    masks RECORDING --truth TOPIC --estimate TOPIC
        Per-pixel precision and recall of HumanSegmentation masks (any label > 0 is human)
        against the truth masks of the same stamp, summed over the frames. --truth-file: the
        truth masks are in another recording (sink.record keeps one topic per type).

    poses RECORDING [options]
        Position error (m) and orientation error (degrees, the angle of the relative rotation)
        of PoseWithCovariance messages (marker.fusion's robot pose) against the GroundTruth
        robot pose (world -> robot base) at each estimate's own stamp: interpolated between
        the two truth messages around it, linearly in position and by slerp in orientation (a
        truth message at that very stamp is taken as it is). An estimate before the first or
        after the last truth message, or farther than --max-gap-s (default 0.05) from the
        nearer of the two, is left out and counted; so is one whose parent frame (header
        frame_id) is neither world nor empty.
        --frame base|cube: what the estimates are the pose of, for all of them. By default
        each one's child_frame_id says: robot_base or base is the base, cube the cube; any
        other name needs --frame. The cube's truth is the base's moved up its own z axis by
        the height of the cube's centre above the base (where the simulator puts it):
        --cube-height M, else the robot.marker.centre_height_m of --scenario FILE; without
        either, estimates of the cube are a usage error.
        --tags TOPIC (repeatable; default every TagDetections topic recorded): for each
        estimate, each camera's TagDetections (told apart by their camera field) nearest to
        its stamp within --stamp-tolerance-s (default 0.005). With --scenario only the cube's
        tag ids (robot.marker.tag_ids) count. Rows: all poses; "face in 2+ cameras" (one tag
        id, a face of the cube, detected by two or more cameras at that stamp: issue 9's
        condition); "no face in 2 cameras" (tags seen, by one camera or each camera its own
        face); "no tag" (no camera saw a tag: the pose was predicted or came from odometry).
        Without a tags topic there is the first row only. Per row: poses; position RMSE in m
        and cm, mean, median and max in cm; orientation RMSE, mean and max in degrees.
        --scenario FILE: also per distance from the truth cube centre to the nearest camera
        of the scenario that saw a tag at the stamp, in bins [0, 1), [1, 2), ... [4, 5) and
        [5, inf) m: poses and RMSE, for "face in 2+ cameras" and for every pose with a
        distance. A camera that is not in the scenario, or rides on the robot (mount: robot),
        is left out with a warning: it has no fixed position.
        --max-position-rmse M, --max-orientation-rmse DEG: exit 4, naming the goal missed,
        when the RMSE of "face in 2+ cameras" (of all poses when no tags topic was recorded)
        is above; a row with no pose misses every goal.
        --json FILE: every row, the distance bins and each pose's errors as one JSON object.

    em RECORDING [--truth TOPIC] [--detections TOPIC] [--radius M] [--iterations N]
        Estimates the tracker's process noise q (white acceleration, m^2/s^3) and measurement
        noise R (m^2) by expectation-maximisation (seed 003 section 2.5) from recorded
        detections: each detection within --radius (default 0.5 m) of exactly one person of
        the truth joins that person's trajectory (one detection per person and stamp). Prints
        progress per iteration and the tracker.people params to use.

    sweep PARAM VALUE=RECORDING... -o OUT.svg
        MOTA, IDF1 and HOTA of several recordings made with different values of one
        parameter, drawn against it, with the table on stdout.

    tof SCENARIO.yaml --camera NAME [options]
        The ToF propagator (tof.propagator, seed 000) replayed offline on a simulated
        scenario, once per delay of --delays (seconds, comma-separated, each in (0, 30];
        default 1,2,5,10; --delay S, repeatable, adds one): the frames of the ToF camera
        NAME at its own rate, and the ground truth, taken at --ground-truth-hz (default 30;
        the propagator applies at most 5 a second), delivered that many seconds late. Each
        frame's segmentation is scored per pixel against the simulator's person labels of
        that very frame. The ground truth is every person's whole body (sim.truth's human
        clouds), or with --truth-camera NAME only what that depth camera sees of each person
        (as a Kinect's user clouds). --flow: the optical flow on the amplitude images, dis
        (the propagator's default), tvl1 (seed 000's) or farneback. --start S and
        --duration S: the part of the scenario replayed (default all of it). The time is
        simulated: the scores do not depend on the machine, the timings do.
        Prints, per delay, the precision and recall of subset 1 (every frame), subset 2 (the
        frames after the first ground truth was applied: those the propagator can answer)
        and "tracked" (the frames with at least one true positive pixel, seed 000's A2); the
        wall-clock time of a ToF frame (mean, 95th percentile) and of a ground truth (mean),
        the largest ring buffer (MB, frames), and the frames or ground truths the propagator
        refused. A delay beyond its 10 s ring buffer lengthens the buffer to hold it.
        --json FILE: every figure as one JSON object, per delay. --svg FILE: precision and
        recall of subsets 1 and 2 against the delay (seed 000 figures 8 and 9).
        --min-precision P, --min-recall R (0 to 1): exit 4 when subset 2's value at any
        delay is below. A camera that is not in the scenario or is no ToF camera exits 2.

EXIT STATUS
    0 done; 1 usage error; 2 a file, recording or scenario could not be read or lacks what is
    needed;
    4 a --min-... or --max-... goal was not met.
)";

int usage(const std::string& message) {
  std::cerr << "pteval: " << message << "\nTry 'pteval --help'.\n";
  return kUsage;
}

// A finite number, or std::invalid_argument naming `what` (an option, a sweep value).
double parse_number(const std::string& text, const std::string& what) {
  double out = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(out)) {
    throw std::invalid_argument(what + " '" + text + "': expected a number");
  }
  return out;
}

// A command's arguments: positionals, and --name value options (repeatable).
struct Args {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> options;

  std::optional<std::string> get(const std::string& name) const {
    const auto it = options.find(name);
    if (it == options.end()) return std::nullopt;
    return it->second;
  }
  std::string text(const std::string& name, const std::string& fallback = {}) const {
    return get(name).value_or(fallback);
  }
  double number(const std::string& name, double fallback) const {
    const auto v = get(name);
    return v ? parse_number(*v, "--" + name) : fallback;
  }
  std::vector<double> numbers(const std::string& name) const {
    std::vector<double> out;
    for (auto [it, end] = options.equal_range(name); it != end; ++it) {
      out.push_back(parse_number(it->second, "--" + name));
    }
    return out;
  }
};

Args parse(const std::vector<std::string>& args, std::size_t from,
           const std::set<std::string>& known) {
  Args a;
  for (std::size_t i = from; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (s.rfind("--", 0) == 0 || s == "-o") {
      const std::string name = s == "-o" ? "o" : s.substr(2);
      if (known.count(name) == 0) throw std::invalid_argument("unknown option '" + s + "'");
      if (i + 1 >= args.size()) throw std::invalid_argument(s + " needs a value");
      a.options.emplace(name, args[++i]);
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

// Every message of a recording, decoded by the caller per schema ("ptg::msg::Tracks").
struct Recording {
  explicit Recording(std::string path) : file(std::move(path)) {}

  std::string file;
  std::map<std::string, std::string> topic_types;  // topic -> schema name
  std::uint64_t malformed = 0;

  using Handler = std::function<void(const std::string& topic, std::span<const std::byte>)>;
  // A complete file lists its channels in its summary; only a cut one needs a pass to find them.
  void learn_topics() {
    ptg::record::McapCursor cursor(file);
    if (!cursor.summary()) {
      while (cursor.next()) {
      }
    }
    for (const auto& [id, channel] : cursor.channels()) {
      const auto schema = cursor.schemas().find(channel.schema_id);
      if (schema != cursor.schemas().end()) topic_types[channel.topic] = schema->second.name;
    }
  }

  void each(const Handler& handler) {
    ptg::record::McapCursor cursor(file);
    while (const auto m = cursor.next()) {
      const auto& channel = cursor.channels().at(m->channel_id);
      const auto schema = cursor.schemas().find(channel.schema_id);
      if (schema == cursor.schemas().end()) continue;
      topic_types[channel.topic] = schema->second.name;
      try {
        handler(channel.topic, m->payload);
      } catch (const ptg::msgs::MalformedMessage&) {
        ++malformed;
      }
    }
  }

  // Every topic of `type` ("Tracks"), in name order.
  std::vector<std::string> topics_of(const std::string& type) {
    if (topic_types.empty()) learn_topics();
    std::vector<std::string> found;
    for (const auto& [topic, t] : topic_types) {
      if (t == "ptg::msg::" + type) found.push_back(topic);
    }
    return found;
  }

  // The topic to read for `type`: the one asked for, else the only one of that type.
  std::string topic_for(const std::string& type, const std::string& asked) {
    const auto found = topics_of(type);
    if (!asked.empty()) {
      if (std::find(found.begin(), found.end(), asked) == found.end()) {
        throw std::invalid_argument(file + ": no " + type + " topic '" + asked + "'" +
                                    (found.empty() ? "" : " (there is '" + found[0] + "')"));
      }
      return asked;
    }
    if (found.size() == 1) return found[0];
    if (found.empty()) throw std::invalid_argument(file + ": no " + type + " topic recorded");
    std::string list;
    for (const auto& t : found) list += " " + t;
    throw std::invalid_argument(file + ": several " + type + " topics (" + list.substr(1) +
                                "): name one");
  }
};

template <class T>
T decode(std::span<const std::byte> payload) {
  T m;
  ptg::msgs::deserialize(payload, m);
  return m;
}

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (out) return true;
  std::cerr << "pteval: cannot write " << path << "\n";
  return false;
}

// A figure for the tables: `digits` decimals, "-" when there is none (NaN).
std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  std::ostringstream o;
  o.precision(digits);
  o << std::fixed << value;
  return o.str();
}

std::string number_text(double value) {
  std::ostringstream o;
  o << value;
  return o.str();
}

struct TrackStreams {
  std::vector<ptg::eval::Sample> truth;
  std::vector<ptg::eval::Sample> tracks;
};

TrackStreams read_tracks(Recording& rec, const Args& a) {
  const auto truth_topic = rec.topic_for("GroundTruth", a.text("truth"));
  const auto tracks_topic = rec.topic_for("Tracks", a.text("tracks"));
  const auto states = ptg::eval::parse_track_states(a.text("states", "confirmed"));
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

int tracks_command(const Args& a) {
  if (a.positional.size() != 1) return usage("tracks: expected one RECORDING.mcap");
  Recording rec{a.positional[0]};
  const auto frames = frames_of(read_tracks(rec, a));
  if (frames.empty()) {
    std::cerr << "pteval: " << rec.file << ": no tracks message has truth within "
              << ptg::eval::kTruthGapNs / 1'000'000 << " ms\n";
    return kInvalid;
  }
  auto thresholds = a.numbers("threshold");
  if (thresholds.empty()) thresholds = {1.0, 0.5};
  std::cout << rec.file << ": " << frames.size() << " frames of tracks against the truth over "
            << seconds_text(frames) << " (" << a.text("states", "confirmed") << " tracks)\n";
  std::vector<ptg::eval::TrackingScores> scores;
  for (const double t : thresholds) {
    scores.push_back(ptg::eval::score_tracking(frames, t));
    std::cout << "\n" << ptg::eval::to_table(scores.back());
  }
  if (rec.malformed > 0) std::cout << "\n" << rec.malformed << " messages did not decode\n";
  if (const auto f = a.get("json"); f && !write_file(*f, ptg::eval::to_json(scores) + "\n")) {
    return kInvalid;
  }
  const auto& first_mot = scores.front().clear_mot;
  const auto& first_idf1 = scores.front().idf1;
  if (const auto f = a.get("svg")) {
    ptg::eval::TrackPlotOptions options;
    options.title = "Tracks (solid) against truth (dashed): " + rec.file;
    for (const auto& m : first_idf1.matches) {
      options.hypothesis_to_truth[m.hypothesis_id] = m.truth_id;
    }
    if (!write_file(*f, ptg::eval::plot_tracks(frames, options))) return kInvalid;
  }
  const double min_mota = a.number("min-mota", -1e300);
  const double min_idf1 = a.number("min-idf1", -1e300);
  if (!(first_mot.mota >= min_mota) || !(first_idf1.idf1 >= min_idf1)) {
    std::cerr << "pteval: below the goal at " << thresholds[0] << " m: MOTA " << first_mot.mota
              << " (min " << min_mota << "), IDF1 " << first_idf1.idf1 << " (min " << min_idf1
              << ")\n";
    return kBelowGoal;
  }
  return kOk;
}

int flow_command(const Args& a) {
  if (a.positional.size() != 1) return usage("flow: expected one RECORDING.mcap");
  if (!a.get("zones")) return usage("flow: --zones FILE is required (the counter's zones)");
  const auto zones = ptg::counting::load_zones_or_throw(a.text("zones"));
  Recording rec{a.positional[0]};
  const auto truth_topic = rec.topic_for("GroundTruth", a.text("truth"));
  const auto events_topic = rec.topic_for("FlowEvent", a.text("events"));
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
  const auto tolerance = static_cast<std::int64_t>(a.number("tolerance-s", 2.0) * 1e9);
  const auto m = ptg::eval::score_flow(truth, counted, tolerance);
  std::cout << rec.file << ": " << counted.size() << " counted events against " << truth.size()
            << " real crossings of " << paths.size() << " people (zones " << a.text("zones")
            << ")\n\n"
            << ptg::eval::to_table(m);
  if (const auto f = a.get("json"); f && !write_file(*f, ptg::eval::to_json(m) + "\n")) {
    return kInvalid;
  }
  const double goal = a.number("min-accuracy", -1e300);
  if (!(m.both.accuracy >= goal)) {
    std::cerr << "pteval: flow accuracy " << m.both.accuracy << " is below " << goal << "\n";
    return kBelowGoal;
  }
  return kOk;
}

// Recall (TP, FN) from the people seen, precision (FP) from everyone: equal without --scenario.
ptg::eval::DetectionScores merged(ptg::eval::DetectionScores seen,
                                  const ptg::eval::DetectionScores& everyone) {
  seen.fp = everyone.fp;
  seen.precision = everyone.precision;
  return seen;
}

int detections_command(const Args& a) {
  if (a.positional.size() != 1) return usage("detections: expected one RECORDING.mcap");
  Recording rec{a.positional[0]};
  const auto truth_topic = rec.topic_for("GroundTruth", a.text("truth"));
  const auto detections_topic = rec.topic_for("Detections", a.text("detections"));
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
  const double threshold = a.number("threshold", 0.3);
  std::optional<ptg::sim::Scenario> scenario;
  if (const auto file = a.get("scenario")) scenario = ptg::sim::load_scenario_or_throw(*file);
  const double max_range = a.number("max-range", 6.0);
  const std::string seen_at = a.text("seen-at", "middle");
  if (seen_at != "middle" && seen_at != "head") {
    return usage("detections: --seen-at expects middle or head, got '" + seen_at + "'");
  }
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
  if (const auto f = a.get("json"); f && !write_file(*f, json)) return kInvalid;
  return kOk;
}

ptg::eval::MaskView view_of(const ptg::msg::HumanSegmentation& s) {
  return {s.width(), s.height(),
          std::span(reinterpret_cast<const std::uint8_t*>(s.mask().data()), s.mask().size())};
}

int masks_command(const Args& a) {
  if (a.positional.size() != 1) return usage("masks: expected one RECORDING.mcap");
  if (!a.get("truth") || !a.get("estimate")) return usage("masks: --truth and --estimate needed");
  // sink.record takes one topic per type: the truth masks may come from a second recording.
  Recording rec{a.positional[0]};
  Recording truth_rec{a.text("truth-file", a.positional[0])};
  const auto truth_topic = truth_rec.topic_for("HumanSegmentation", a.text("truth"));
  const auto estimate_topic = rec.topic_for("HumanSegmentation", a.text("estimate"));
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
  if (const auto f = a.get("json");
      f && !write_file(*f, ptg::eval::to_json(scorer.metrics()) + "\n")) {
    return kInvalid;
  }
  return kOk;
}

// ---- pteval poses: estimated poses against the truth at their own stamps (issue 9) ----

enum class PoseFrame { kBase, kCube };

// What an estimate is the pose of, from its child_frame_id: the robot's chassis or its marker
// cube. Another name is not guessed: the user says which with --frame.
std::optional<PoseFrame> frame_named(std::string_view name) {
  if (name == "robot_base" || name == "base") return PoseFrame::kBase;
  if (name == "cube") return PoseFrame::kCube;
  return std::nullopt;
}

std::string_view frame_name(PoseFrame f) {
  return f == PoseFrame::kBase ? "base" : "cube";
}

struct PoseEstimate {
  std::int64_t stamp_ns = 0;
  ptg::eval::Pose pose;
  std::string parent;  // header.frame_id
  std::string child;   // child_frame_id
};

struct TagMessage {
  std::int64_t stamp_ns = 0;
  ptg::eval::CameraTags tags;
};

// One estimate that had truth.
struct PoseResult {
  std::int64_t stamp_ns = 0;
  double position_m = 0;
  double orientation_deg = 0;
  ptg::eval::TagCoverage coverage;
  double distance_m = std::nan("");  // to the nearest scenario camera that saw a tag; NaN: none
  std::string nearest_camera;
};

// A subset of the scored estimates.
struct PoseRow {
  std::string key;    // in the JSON
  std::string label;  // in the table
  std::vector<double> position_m;
  std::vector<double> orientation_deg;

  void add(const PoseResult& r) {
    position_m.push_back(r.position_m);
    orientation_deg.push_back(r.orientation_deg);
  }
  std::size_t size() const { return position_m.size(); }
  ptg::eval::ErrorSummary position() const { return ptg::eval::summarize_errors(position_m); }
  ptg::eval::ErrorSummary orientation() const {
    return ptg::eval::summarize_errors(orientation_deg);
  }
};

// Per camera, its tag message nearest to stamp_ns within tolerance_ns (`messages` by stamp): one
// image per camera, so that a fast camera's two frames around the stamp do not count twice.
std::vector<ptg::eval::CameraTags> tags_at(const std::vector<TagMessage>& messages,
                                           std::int64_t stamp_ns, std::int64_t tolerance_ns) {
  auto it =
      std::lower_bound(messages.begin(), messages.end(), stamp_ns - tolerance_ns,
                       [](const TagMessage& m, std::int64_t stamp) { return m.stamp_ns < stamp; });
  std::map<std::string, const TagMessage*> nearest;
  for (; it != messages.end() && it->stamp_ns <= stamp_ns + tolerance_ns; ++it) {
    const TagMessage*& n = nearest[it->tags.camera];
    if (n == nullptr || std::llabs(it->stamp_ns - stamp_ns) < std::llabs(n->stamp_ns - stamp_ns)) {
      n = &*it;
    }
  }
  std::vector<ptg::eval::CameraTags> out;
  for (const auto& [camera, m] : nearest) out.push_back(m->tags);
  return out;
}

// A camera on the robot (`mount: robot`) has no fixed position to measure a distance from. The
// scenario's Camera gains its `mount` while this is written: the check compiles to "fixed" for
// a Camera without one, so pteval builds against either.
template <class Camera>
bool rides_on_robot(const Camera& camera) {
  if constexpr (requires { camera.mount == decltype(camera.mount)::kRobot; }) {
    return camera.mount == decltype(camera.mount)::kRobot;
  } else {
    return false;
  }
}

std::string_view view_key(ptg::eval::TagView v) {
  switch (v) {
    case ptg::eval::TagView::kTwoCameras:
      return "face_in_two_cameras";
    case ptg::eval::TagView::kOneCamera:
      return "no_face_in_two_cameras";
    case ptg::eval::TagView::kNone:
      break;
  }
  return "no_tag";
}

std::string bin_label(std::size_t bin) {
  const auto from = static_cast<double>(bin) * ptg::eval::kDistanceBinWidthM;
  if (bin + 1 == ptg::eval::kDistanceBins) return "[" + number_text(from) + ", inf)";
  return "[" + number_text(from) + ", " + number_text(from + ptg::eval::kDistanceBinWidthM) + ")";
}

std::string joined(const std::vector<std::string>& items, std::string_view separator = ", ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : std::string(separator)) + item;
  return out;
}

std::string pose_table(const std::vector<PoseRow>& rows) {
  std::ostringstream o;
  o << std::setw(33) << ""
    << "position" << std::setw(38) << ""
    << "orientation\n"
    << std::left << std::setw(24) << "" << std::right << std::setw(7) << "poses" << std::setw(9)
    << "RMSE m" << std::setw(9) << "RMSE cm" << std::setw(9) << "mean cm" << std::setw(11)
    << "median cm" << std::setw(8) << "max cm" << std::setw(11) << "RMSE deg" << std::setw(10)
    << "mean deg" << std::setw(9) << "max deg\n";
  for (const PoseRow& r : rows) {
    const auto p = r.position();
    const auto q = r.orientation();
    o << std::left << std::setw(24) << r.label << std::right << std::setw(7) << r.size()
      << std::setw(9) << fixed(p.rmse, 4) << std::setw(9) << fixed(p.rmse * 100, 2) << std::setw(9)
      << fixed(p.mean * 100, 2) << std::setw(11) << fixed(p.median * 100, 2) << std::setw(8)
      << fixed(p.max * 100, 2) << std::setw(11) << fixed(q.rmse, 3) << std::setw(10)
      << fixed(q.mean, 3) << std::setw(9) << fixed(q.max, 3) << "\n";
  }
  return o.str();
}

using DistanceRows = std::array<PoseRow, ptg::eval::kDistanceBins>;

std::string distance_table(const DistanceRows& two, const DistanceRows& all) {
  std::ostringstream o;
  o << std::left << std::setw(12) << "distance m" << std::right << std::setw(8) << "poses"
    << std::setw(10) << "RMSE cm" << std::setw(10) << "RMSE deg"
    << "    " << std::setw(8) << "poses" << std::setw(10) << "RMSE cm" << std::setw(10)
    << "RMSE deg"
    << "\n";
  const auto cells = [](const PoseRow& r) {
    std::ostringstream c;
    c << std::setw(8) << r.size() << std::setw(10) << fixed(r.position().rmse * 100, 2)
      << std::setw(10) << fixed(r.orientation().rmse, 3);
    return c.str();
  };
  for (std::size_t b = 0; b < ptg::eval::kDistanceBins; ++b) {
    o << std::left << std::setw(12) << bin_label(b) << std::right << cells(two[b]) << "    "
      << cells(all[b]) << "\n";
  }
  return o.str();
}

void write_summary(ptg::eval::JsonWriter& w, const ptg::eval::ErrorSummary& s) {
  w.begin_object();
  w.key("count").count(s.count).key("mean").number(s.mean).key("median").number(s.median);
  w.key("rmse").number(s.rmse).key("max").number(s.max);
  w.end_object();
}

void write_row(ptg::eval::JsonWriter& w, const PoseRow& r) {
  w.begin_object();
  w.key("poses").count(r.size());
  w.key("position_m");
  write_summary(w, r.position());
  w.key("orientation_deg");
  write_summary(w, r.orientation());
  w.end_object();
}

void write_strings(ptg::eval::JsonWriter& w, const std::vector<std::string>& items) {
  w.begin_array();
  for (const auto& s : items) w.string(s);
  w.end_array();
}

template <class T>
void write_optional(ptg::eval::JsonWriter& w, const std::optional<T>& value) {
  if (value) {
    w.number(*value);
  } else {
    w.null();
  }
}

int poses_command(const Args& a) {
  if (a.positional.size() != 1) return usage("poses: expected one RECORDING.mcap");
  std::optional<PoseFrame> forced;
  std::optional<double> cube_height, max_position, max_orientation;
  double max_gap_s = 0;
  double tolerance_s = 0;
  try {
    if (const auto f = a.get("frame")) {
      if (*f != "base" && *f != "cube") {
        throw std::invalid_argument("--frame expects base or cube, got '" + *f + "'");
      }
      forced = *f == "base" ? PoseFrame::kBase : PoseFrame::kCube;
    }
    max_gap_s = a.number("max-gap-s", 0.05);
    tolerance_s = a.number("stamp-tolerance-s", 0.005);
    if (a.get("cube-height")) cube_height = a.number("cube-height", 0);
    if (a.get("max-position-rmse")) max_position = a.number("max-position-rmse", 0);
    if (a.get("max-orientation-rmse")) max_orientation = a.number("max-orientation-rmse", 0);
  } catch (const std::invalid_argument& e) {
    return usage(std::string("poses: ") + e.what());
  }
  if (!(max_gap_s >= 0)) return usage("poses: --max-gap-s must be >= 0 s");
  if (!(tolerance_s >= 0)) return usage("poses: --stamp-tolerance-s must be >= 0 s");
  if ((max_position && !(*max_position > 0)) || (max_orientation && !(*max_orientation > 0))) {
    return usage("poses: --max-position-rmse and --max-orientation-rmse must be > 0");
  }

  std::optional<ptg::sim::Scenario> scenario;
  const std::string scenario_file = a.text("scenario");
  if (!scenario_file.empty()) scenario = ptg::sim::load_scenario_or_throw(scenario_file);
  std::string height_from;
  if (cube_height) {
    height_from = "--cube-height";
  } else if (scenario && scenario->robot) {
    cube_height = scenario->robot->marker.centre_height_m;
    height_from = "robot.marker.centre_height_m of " + scenario_file;
  }
  // With the scenario, only the cube's own tags say that the cube was seen: a tag on a wall
  // seen by two cameras is no face of the cube.
  std::set<std::int32_t> cube_ids;
  if (scenario && scenario->robot) {
    cube_ids.insert(scenario->robot->marker.tag_ids.begin(), scenario->robot->marker.tag_ids.end());
  }

  Recording rec{a.positional[0]};
  const auto estimate_topic = rec.topic_for("PoseWithCovariance", a.text("estimate"));
  const auto truth_topic = rec.topic_for("GroundTruth", a.text("truth"));
  const auto recorded_tags = rec.topics_of("TagDetections");
  std::vector<std::string> tag_topics;
  for (auto [it, end] = a.options.equal_range("tags"); it != end; ++it) {
    if (std::find(recorded_tags.begin(), recorded_tags.end(), it->second) == recorded_tags.end()) {
      throw std::invalid_argument(
          rec.file + ": no TagDetections topic '" + it->second + "'" +
          (recorded_tags.empty() ? "" : " (there is " + joined(recorded_tags) + ")"));
    }
    if (std::find(tag_topics.begin(), tag_topics.end(), it->second) == tag_topics.end()) {
      tag_topics.push_back(it->second);
    }
  }
  if (!a.get("tags")) tag_topics = recorded_tags;

  std::vector<ptg::eval::StampedPose> truth;
  std::vector<PoseEstimate> estimates;
  std::vector<TagMessage> tags;
  std::set<std::string> tag_cameras;
  rec.each([&](const std::string& topic, std::span<const std::byte> payload) {
    if (topic == truth_topic) {
      const auto g = decode<ptg::msg::GroundTruth>(payload);
      if (g.has_robot()) {
        truth.push_back({g.header().stamp_ns(), ptg::eval::pose_of(g.robot_pose())});
      }
    } else if (topic == estimate_topic) {
      const auto p = decode<ptg::msg::PoseWithCovariance>(payload);
      estimates.push_back({p.header().stamp_ns(), ptg::eval::pose_of(p.pose()),
                           p.header().frame_id().to_string(), p.child_frame_id().to_string()});
    } else if (std::find(tag_topics.begin(), tag_topics.end(), topic) != tag_topics.end()) {
      const auto d = decode<ptg::msg::TagDetections>(payload);
      // The camera field names the camera; a detector that leaves it empty is told apart by
      // its optical frame, else by its topic.
      TagMessage m{d.header().stamp_ns(), {d.camera().to_string(), {}}};
      if (m.tags.camera.empty()) m.tags.camera = d.header().frame_id().to_string();
      if (m.tags.camera.empty()) m.tags.camera = topic;
      for (const auto& item : d.items()) {
        if (cube_ids.empty() || cube_ids.count(item.id()) != 0) m.tags.ids.push_back(item.id());
      }
      tag_cameras.insert(m.tags.camera);
      tags.push_back(std::move(m));
    }
  });
  if (estimates.empty()) {
    std::cerr << "pteval: " << rec.file << ": no pose on " << estimate_topic << "\n";
    return kInvalid;
  }
  if (truth.empty()) {
    std::cerr << "pteval: " << rec.file << ": no GroundTruth message on " << truth_topic
              << " has the robot\n";
    return kInvalid;
  }
  const auto by_stamp = [](const auto& x, const auto& y) { return x.stamp_ns < y.stamp_ns; };
  std::stable_sort(truth.begin(), truth.end(), by_stamp);
  std::stable_sort(tags.begin(), tags.end(), by_stamp);

  std::map<std::string, std::size_t> children;  // child_frame_id -> estimates
  for (const auto& e : estimates) ++children[e.child];
  if (!forced) {
    for (const auto& [child, count] : children) {
      if (!frame_named(child)) {
        return usage("poses: " + estimate_topic + ": child_frame_id '" + child +
                     "' is neither robot_base (or base) nor cube: say --frame base or --frame "
                     "cube");
      }
    }
  }
  const auto frame_of = [&](const PoseEstimate& e) {
    return forced ? *forced : *frame_named(e.child);
  };
  const bool any_cube = std::any_of(estimates.begin(), estimates.end(),
                                    [&](const auto& e) { return frame_of(e) == PoseFrame::kCube; });
  if (any_cube && !cube_height) {
    return usage(
        "poses: the cube's truth needs its centre's height above the robot base: "
        "--scenario FILE (its robot.marker.centre_height_m) or --cube-height M" +
        (scenario ? " (" + scenario_file + " has no robot)" : std::string()));
  }

  const auto gap_ns = static_cast<std::int64_t>(std::llround(max_gap_s * 1e9));
  const auto tolerance_ns = static_cast<std::int64_t>(std::llround(tolerance_s * 1e9));
  std::size_t outside = 0, too_far = 0, not_world = 0;
  std::set<std::string> skipped_cameras;  // not in the scenario or on the robot: warned once
  std::vector<PoseResult> results;
  for (const auto& e : estimates) {
    // An estimate in another parent frame (odom) cannot be compared with world truth.
    if (!e.parent.empty() && e.parent != "world") {
      ++not_world;
      continue;
    }
    const auto at = ptg::eval::truth_at(truth, e.stamp_ns, gap_ns);
    if (at.miss == ptg::eval::TruthMiss::kOutsideSpan) {
      ++outside;
      continue;
    }
    if (at.miss == ptg::eval::TruthMiss::kGapTooLarge) {
      ++too_far;
      continue;
    }
    const ptg::eval::Pose& base = *at.pose;
    const ptg::eval::Pose expected =
        frame_of(e) == PoseFrame::kCube ? ptg::eval::raised(base, *cube_height) : base;
    PoseResult r;
    r.stamp_ns = e.stamp_ns;
    r.position_m = ptg::eval::position_error_m(e.pose, expected);
    r.orientation_deg = ptg::eval::orientation_error_deg(e.pose.orientation, expected.orientation);
    const auto seen = tags_at(tags, e.stamp_ns, tolerance_ns);
    r.coverage = ptg::eval::tag_coverage(seen);
    if (scenario && cube_height) {
      const Eigen::Vector3d centre = ptg::eval::raised(base, *cube_height).position;
      for (const auto& c : seen) {
        if (c.ids.empty()) continue;
        const ptg::sim::Camera* cam = scenario->camera(c.camera);
        if (cam == nullptr || rides_on_robot(*cam)) {
          if (skipped_cameras.insert(c.camera).second) {
            std::cerr << "pteval: camera '" << c.camera << "' "
                      << (cam == nullptr ? "is not in " + scenario_file
                                         : "rides on the robot in " + scenario_file)
                      << ": left out of the distances\n";
          }
          continue;
        }
        const double d = (cam->pose.translation() - centre).norm();
        if (std::isnan(r.distance_m) || d < r.distance_m) {
          r.distance_m = d;
          r.nearest_camera = c.camera;
        }
      }
    }
    results.push_back(std::move(r));
  }

  const bool with_tags = !tag_topics.empty();
  std::vector<PoseRow> rows{{"all", "all poses", {}, {}}};
  if (with_tags) {
    rows.push_back({"face_in_two_cameras", "face in 2+ cameras", {}, {}});
    rows.push_back({"no_face_in_two_cameras", "no face in 2 cameras", {}, {}});
    rows.push_back({"no_tag", "no tag (predicted)", {}, {}});
  }
  const bool with_distances = with_tags && scenario && cube_height;
  DistanceRows two_bins, all_bins;
  std::size_t two_without_distance = 0, all_without_distance = 0;
  for (const auto& r : results) {
    rows[0].add(r);
    if (!with_tags) continue;
    const bool two = r.coverage.view == ptg::eval::TagView::kTwoCameras;
    rows[two ? 1 : r.coverage.view == ptg::eval::TagView::kOneCamera ? 2 : 3].add(r);
    if (!with_distances) continue;
    const std::size_t bin = ptg::eval::distance_bin(r.distance_m);
    if (bin == ptg::eval::kDistanceBins) {
      ++all_without_distance;
      if (two) ++two_without_distance;
      continue;
    }
    all_bins[bin].add(r);
    if (two) two_bins[bin].add(r);
  }

  // What the figures were computed from.
  std::cout << rec.file << ": " << results.size() << " of " << estimates.size() << " poses on "
            << estimate_topic << " against the robot truth on " << truth_topic
            << ", interpolated at each pose's stamp\n";
  std::vector<std::string> child_list;
  for (const auto& [child, count] : children) {
    const auto frame = forced ? forced : frame_named(child);
    child_list.push_back("the " + std::string(frame_name(*frame)) + " (child_frame_id '" + child +
                         "', " + std::to_string(count) + (count == 1 ? " pose" : " poses") +
                         (forced ? ", --frame" : "") + ")");
  }
  std::cout << "poses of: " << joined(child_list);
  if (any_cube) {
    std::cout << "; the cube's truth is the base's raised " << number_text(*cube_height) << " m ("
              << height_from << ")";
  }
  std::cout << "\nleft out: " << outside << " outside the truth's span, " << too_far
            << " more than " << number_text(max_gap_s) << " s from the nearer truth message, "
            << not_world << " not in the world frame\n";
  if (with_tags) {
    std::cout << "tags: " << joined(tag_topics) << " (cameras "
              << joined({tag_cameras.begin(), tag_cameras.end()}) << "), each camera's nearest "
              << "within " << number_text(tolerance_s) << " s of the pose";
    if (!cube_ids.empty()) {
      std::vector<std::string> ids;
      for (const auto id : cube_ids) ids.push_back(std::to_string(id));
      std::cout << "; only the cube's tag ids " << joined(ids, " ");
    }
    std::cout << "\n";
  } else {
    std::cout << "tags: no TagDetections topic recorded: no rows per camera count\n";
  }
  if (rec.malformed > 0) std::cout << rec.malformed << " messages did not decode\n";
  std::cout << "\n" << pose_table(rows);
  if (with_distances) {
    std::cout << "\nper distance from the truth cube centre to the nearest camera that saw a "
              << (cube_ids.empty() ? "tag" : "cube tag") << "\n"
              << std::setw(12) << ""
              << "  face in 2+ cameras" << std::setw(12) << ""
              << "  every pose with a tag\n"
              << distance_table(two_bins, all_bins) << "no distance: " << all_without_distance
              << " poses (no tag seen, or only by cameras not in the scenario or on the robot)\n";
  } else if (with_tags && !scenario) {
    std::cout << "\nper distance: needs --scenario FILE (the cameras' positions)\n";
  } else if (with_tags) {
    std::cout << "\nper distance: needs the cube's height: --cube-height M (" << scenario_file
              << " has no robot)\n";
  }

  // The goals hold on the poses issue 9 sets them for: while a face is seen by two cameras (all
  // poses when no tags were recorded). No pose meets no goal.
  const PoseRow& goal_row = rows[with_tags ? 1 : 0];
  bool met = true;
  const auto check = [&](const char* what, double value, std::optional<double> goal, double scale,
                         const char* unit, const char* option) {
    if (!goal || value <= *goal) return;
    met = false;
    std::cerr << "pteval: goal not met: " << goal_row.label << ": " << what << " RMSE "
              << (std::isfinite(value) ? fixed(value * scale, 3) + " " + unit : "none") << " > "
              << number_text(*goal * scale) << " " << unit << " (" << option << " "
              << number_text(*goal) << ", " << goal_row.size() << " poses)\n";
  };
  check("position", goal_row.position().rmse, max_position, 100, "cm", "--max-position-rmse");
  check("orientation", goal_row.orientation().rmse, max_orientation, 1, "deg",
        "--max-orientation-rmse");

  if (const auto f = a.get("json")) {
    ptg::eval::JsonWriter w;
    w.begin_object();
    w.key("metric").string("pose");
    w.key("recording").string(rec.file);
    w.key("estimate_topic").string(estimate_topic);
    w.key("truth_topic").string(truth_topic);
    w.key("tags_topics");
    write_strings(w, tag_topics);
    w.key("tag_cameras");
    write_strings(w, {tag_cameras.begin(), tag_cameras.end()});
    w.key("frame");
    if (forced) {
      w.string(frame_name(*forced));
    } else {
      w.null();
    }
    w.key("child_frames").begin_object();
    for (const auto& [child, count] : children) w.key(child).count(count);
    w.end_object();
    w.key("cube_height_m");
    write_optional(w, cube_height);
    w.key("cube_height_from");
    if (cube_height) {
      w.string(height_from);
    } else {
      w.null();
    }
    w.key("scenario_file");
    if (scenario) {
      w.string(scenario_file);
    } else {
      w.null();
    }
    w.key("cube_tag_ids").begin_array();
    for (const auto id : cube_ids) w.integer(id);
    w.end_array();
    w.key("max_gap_s").number(max_gap_s);
    w.key("stamp_tolerance_s").number(tolerance_s);
    w.key("estimates").count(estimates.size());
    w.key("scored").count(results.size());
    w.key("left_out").begin_object();
    w.key("outside_truth").count(outside);
    w.key("gap_too_large").count(too_far);
    w.key("not_world").count(not_world);
    w.end_object();
    w.key("rows").begin_object();
    for (const auto& r : rows) {
      w.key(r.key);
      write_row(w, r);
    }
    w.end_object();
    w.key("distance_bins").begin_array();
    for (std::size_t b = 0; with_distances && b < ptg::eval::kDistanceBins; ++b) {
      const double from = static_cast<double>(b) * ptg::eval::kDistanceBinWidthM;
      w.begin_object();
      w.key("from_m").number(from);
      w.key("to_m").number(b + 1 == ptg::eval::kDistanceBins
                               ? std::numeric_limits<double>::infinity()
                               : from + ptg::eval::kDistanceBinWidthM);
      w.key("face_in_two_cameras");
      write_row(w, two_bins[b]);
      w.key("all");
      write_row(w, all_bins[b]);
      w.end_object();
    }
    w.end_array();
    w.key("without_distance");
    if (with_distances) {
      w.begin_object();
      w.key("face_in_two_cameras").count(two_without_distance);
      w.key("all").count(all_without_distance);
      w.end_object();
    } else {
      w.null();
    }
    w.key("goals").begin_object();
    w.key("row").string(goal_row.key);
    w.key("max_position_rmse_m");
    write_optional(w, max_position);
    w.key("max_orientation_rmse_deg");
    write_optional(w, max_orientation);
    w.key("met").boolean(met);
    w.end_object();
    w.key("per_pose").begin_object();
    w.key("stamp_ns").begin_array();
    for (const auto& r : results) w.integer(r.stamp_ns);
    w.end_array();
    w.key("position_m").begin_array();
    for (const auto& r : results) w.number(r.position_m);
    w.end_array();
    w.key("orientation_deg").begin_array();
    for (const auto& r : results) w.number(r.orientation_deg);
    w.end_array();
    w.key("view").begin_array();
    for (const auto& r : results) w.string(with_tags ? view_key(r.coverage.view) : "unknown");
    w.end_array();
    w.key("cameras").begin_array();
    for (const auto& r : results) w.count(r.coverage.cameras);
    w.end_array();
    w.key("sharing_cameras").begin_array();
    for (const auto& r : results) w.count(r.coverage.sharing);
    w.end_array();
    w.key("distance_m").begin_array();
    for (const auto& r : results) w.number(r.distance_m);
    w.end_array();
    w.key("nearest_camera").begin_array();
    for (const auto& r : results) {
      if (r.nearest_camera.empty()) {
        w.null();
      } else {
        w.string(r.nearest_camera);
      }
    }
    w.end_array();
    w.end_object();
    w.end_object();
    if (!write_file(*f, w.str() + "\n")) return kInvalid;
  }
  if (results.empty()) {
    std::cerr << "pteval: " << rec.file << ": no pose has truth at its stamp\n";
    return kInvalid;
  }
  return met ? kOk : kBelowGoal;
}

int em_command(const Args& a) {
  if (a.positional.size() != 1) return usage("em: expected one RECORDING.mcap");
  Recording rec{a.positional[0]};
  const auto truth_topic = rec.topic_for("GroundTruth", a.text("truth"));
  const auto detections_topic = rec.topic_for("Detections", a.text("detections"));
  const double radius = a.number("radius", 0.5);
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
  options.max_iterations = static_cast<int>(a.number("iterations", 100));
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
  return r.samples > 0 ? kOk : kInvalid;
}

int sweep_command(const Args& a) {
  if (a.positional.size() < 2) return usage("sweep: expected PARAM and VALUE=RECORDING...");
  if (!a.get("o")) return usage("sweep: -o OUT.svg is required");
  const std::string& param = a.positional[0];
  const double threshold = a.number("threshold", 1.0);
  std::vector<ptg::eval::Series> series{{"MOTA", {}}, {"IDF1", {}}, {"HOTA", {}}};
  std::cout << param << "  MOTA  IDF1  HOTA  (at " << threshold << " m)\n";
  for (std::size_t i = 1; i < a.positional.size(); ++i) {
    const auto& pair = a.positional[i];
    const auto eq = pair.find('=');
    if (eq == std::string::npos) return usage("sweep: '" + pair + "': expected VALUE=RECORDING");
    const double x = parse_number(pair.substr(0, eq), "sweep value");
    Recording rec{pair.substr(eq + 1)};
    const auto r = ptg::eval::score_tracking(frames_of(read_tracks(rec, a)), threshold);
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
  return write_file(a.text("o"), ptg::eval::plot_series(series, options)) ? kOk : kInvalid;
}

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

// --delays 1,2,5 and --delay S (repeatable, as the scenarios' comments write it), in order given.
std::vector<double> tof_delays(const Args& a) {
  std::vector<std::string> texts;
  for (auto [it, end] = a.options.equal_range("delays"); it != end; ++it) {
    std::string_view list = it->second;
    while (true) {
      const auto comma = list.find(',');
      texts.emplace_back(list.substr(0, comma));
      if (comma == std::string_view::npos) break;
      list.remove_prefix(comma + 1);
    }
  }
  for (auto [it, end] = a.options.equal_range("delay"); it != end; ++it) {
    texts.push_back(it->second);
  }
  if (texts.empty()) texts = {"1", "2", "5", "10"};
  std::vector<double> out;
  for (const auto& t : texts) {
    const double d = parse_number(t, "--delays");
    if (!(d > 0 && d <= kMaxToFDelayS)) {
      throw std::invalid_argument("--delays '" + t + "': each delay must be in (0, " +
                                  number_text(kMaxToFDelayS) + "] s");
    }
    out.push_back(d);
  }
  return out;
}

int tof_command(const Args& a) {
  if (a.positional.size() != 1) return usage("tof: expected one SCENARIO.yaml");
  if (!a.get("camera")) {
    return usage("tof: --camera NAME is required (a ToF camera of the scenario)");
  }
  ptg::tof::ReplayOptions base;
  std::vector<double> delays;
  double min_precision = 0;
  double min_recall = 0;
  try {
    delays = tof_delays(a);
    base.camera = a.text("camera");
    base.truth_camera = a.text("truth-camera");
    base.start_s = a.number("start", 0);
    base.duration_s = a.number("duration", 0);
    base.ground_truth_hz = a.number("ground-truth-hz", 30);
    min_precision = a.number("min-precision", 0);
    min_recall = a.number("min-recall", 0);
    if (const auto f = a.get("flow")) {
      const auto method = ptg::tof::flow_method_from(*f);
      if (!method) {
        throw std::invalid_argument("--flow expects dis, tvl1 or farneback, got '" + *f + "'");
      }
      base.propagator.flow = *method;
    }
  } catch (const std::invalid_argument& e) {
    return usage(std::string("tof: ") + e.what());
  }
  if (a.get("duration") && !(base.duration_s > 0)) return usage("tof: --duration must be > 0 s");
  if (!(base.start_s >= 0)) return usage("tof: --start must be >= 0 s");
  if (!(base.ground_truth_hz > 0)) return usage("tof: --ground-truth-hz must be > 0");
  for (const auto& [name, goal] :
       {std::pair{"--min-precision", min_precision}, std::pair{"--min-recall", min_recall}}) {
    if (!(goal >= 0 && goal <= 1)) {
      return usage(std::string("tof: ") + name + " " + number_text(goal) + ": expected 0 to 1");
    }
  }

  const std::string& file = a.positional[0];
  ptg::graph::Diagnostics diagnostics;
  const auto scenario = ptg::sim::load_scenario(file, diagnostics);
  if (!diagnostics.all().empty()) std::cerr << diagnostics.format();
  if (diagnostics.has_errors()) return kInvalid;
  if (base.start_s >= scenario.duration_s) {
    return usage("tof: --start " + number_text(base.start_s) + " s is past the end of " + file +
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

  if (const auto f = a.get("json")) {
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
    if (!write_file(*f, w.str() + "\n")) return kInvalid;
  }
  if (const auto f = a.get("svg")) {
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
    if (!write_file(*f, ptg::eval::plot_series(series, options))) return kInvalid;
  }

  // The goals hold at every delay, on subset 2 (the frames the propagator can answer). No
  // figure (no frame of subset 2, or nothing segmented) meets no goal.
  bool below = false;
  for (const auto& r : runs) {
    const auto& c = r.result.after_first_truth;
    for (const auto& [name, value, goal] :
         {std::tuple{"precision", c.precision(), a.get("min-precision") ? min_precision : -1.0},
          std::tuple{"recall", c.recall(), a.get("min-recall") ? min_recall : -1.0}}) {
      if (goal < 0 || value >= goal) continue;
      std::cerr << "pteval: below the goal at delay " << number_text(r.delay_s) << " s: subset 2 "
                << name << " " << (std::isfinite(value) ? fixed(value, 4) : "none") << " (min "
                << number_text(goal) << ", " << r.subset2_frames << " frames)\n";
      below = true;
    }
  }
  if (below) return kBelowGoal;
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty())
    return usage("expected a command: tracks, flow, detections, masks, poses, em, sweep or tof");
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kHelp;
    return kOk;
  }
  const std::map<std::string, std::pair<std::set<std::string>, int (*)(const Args&)>> commands{
      {"tracks",
       {{"truth", "tracks", "states", "threshold", "json", "svg", "min-mota", "min-idf1"},
        tracks_command}},
      {"flow", {{"zones", "truth", "events", "tolerance-s", "json", "min-accuracy"}, flow_command}},
      {"masks", {{"truth", "estimate", "truth-file", "json"}, masks_command}},
      {"detections",
       {{"truth", "detections", "threshold", "json", "scenario", "max-range", "seen-at"},
        detections_command}},
      {"poses",
       {{"estimate", "truth", "max-gap-s", "frame", "scenario", "cube-height", "tags",
         "stamp-tolerance-s", "max-position-rmse", "max-orientation-rmse", "json"},
        poses_command}},
      {"em", {{"truth", "detections", "radius", "iterations"}, em_command}},
      {"sweep", {{"o", "threshold", "states", "truth", "tracks"}, sweep_command}},
      {"tof",
       {{"camera", "delays", "delay", "truth-camera", "flow", "duration", "start",
         "ground-truth-hz", "json", "svg", "min-precision", "min-recall"},
        tof_command}},
  };
  const auto command = commands.find(args[0]);
  if (command == commands.end()) return usage("unknown command '" + args[0] + "'");
  Args parsed;
  try {
    parsed = parse(args, 1, command->second.first);
  } catch (const std::invalid_argument& e) {
    return usage(args[0] + ": " + e.what());
  }
  try {
    return command->second.second(parsed);
  } catch (const std::invalid_argument& e) {
    std::cerr << "pteval: " << e.what() << "\n";
    return kInvalid;
  } catch (const std::exception& e) {
    std::cerr << "pteval: " << e.what() << "\n";
    return kInvalid;
  }
}
