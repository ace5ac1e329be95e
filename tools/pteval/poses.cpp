// pteval poses: estimated poses against the truth at their own stamps.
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

#include "components/eval/convert.hpp"
#include "components/eval/core/json_writer.hpp"
#include "components/eval/core/report.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "tools/pteval/common.hpp"

namespace ptg::pteval {

namespace {

// ---- pteval poses: estimated poses against the truth at their own stamps ----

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
  out.reserve(nearest.size());
  for (const auto& [camera, m] : nearest) out.push_back(m->tags);
  return out;
}

// A camera on the robot (`mount: robot`) has no fixed position to measure a distance from.
bool rides_on_robot(const ptg::sim::Camera& camera) {
  return camera.mount == ptg::sim::Mount::kRobot;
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

}  // namespace

int poses_command(const PosesOptions& keys, const cli::ParsedArgs& args) {
  if (args.operands().size() != 1) return usage("poses", "expected one RECORDING.mcap");
  std::optional<PoseFrame> forced;
  if (const auto f = args.get(keys.frame))
    forced = *f == "base" ? PoseFrame::kBase : PoseFrame::kCube;
  const double max_gap_s = args.value(keys.max_gap);
  const double tolerance_s = args.value(keys.stamp_tolerance);
  std::optional<double> cube_height = args.get(keys.cube_height);
  const std::optional<double> max_position = args.get(keys.max_position_rmse);
  const std::optional<double> max_orientation = args.get(keys.max_orientation_rmse);

  std::optional<ptg::sim::Scenario> scenario;
  const std::string scenario_file = args.get(keys.scenario).value_or("").string();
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

  Recording rec{args.operands()[0]};
  const auto estimate_topic =
      rec.topic_for("PoseWithCovariance", args.get(keys.estimate).value_or(""));
  const auto truth_topic = rec.topic_for("GroundTruth", args.get(keys.truth).value_or(""));
  const auto recorded_tags = rec.topics_of("TagDetections");
  std::vector<std::string> tag_topics;
  for (const auto& asked : args.all(keys.tags)) {
    if (std::find(recorded_tags.begin(), recorded_tags.end(), asked) == recorded_tags.end()) {
      throw std::invalid_argument(
          rec.file + ": no TagDetections topic '" + asked + "'" +
          (recorded_tags.empty() ? "" : " (there is " + joined(recorded_tags) + ")"));
    }
    if (std::find(tag_topics.begin(), tag_topics.end(), asked) == tag_topics.end()) {
      tag_topics.push_back(asked);
    }
  }
  if (!args.has(keys.tags)) tag_topics = recorded_tags;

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
    return exit_status::pteval::kUnusableInput;
  }
  if (truth.empty()) {
    std::cerr << "pteval: " << rec.file << ": no GroundTruth message on " << truth_topic
              << " has the robot\n";
    return exit_status::pteval::kUnusableInput;
  }
  const auto by_stamp = [](const auto& x, const auto& y) { return x.stamp_ns < y.stamp_ns; };
  std::stable_sort(truth.begin(), truth.end(), by_stamp);
  std::stable_sort(tags.begin(), tags.end(), by_stamp);

  std::map<std::string, std::size_t> children;  // child_frame_id -> estimates
  for (const auto& e : estimates) ++children[e.child];
  if (!forced) {
    for (const auto& [child, count] : children) {
      if (!frame_named(child)) {
        std::string message = estimate_topic + ": child_frame_id '" + child;
        message += "' is neither robot_base (or base) nor cube: say --frame base or --frame cube";
        return usage("poses", message);
      }
    }
  }
  const auto frame_of = [&](const PoseEstimate& e) {
    return forced ? *forced : *frame_named(e.child);
  };
  const bool any_cube = std::any_of(estimates.begin(), estimates.end(),
                                    [&](const auto& e) { return frame_of(e) == PoseFrame::kCube; });
  if (any_cube && !cube_height) {
    return usage("poses",
                 "the cube's truth needs its centre's height above the robot base: "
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
      ids.reserve(cube_ids.size());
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

  // The goals hold on the poses they are set for: while a face is seen by two cameras (all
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

  if (const auto f = args.get(keys.json)) {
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
    if (!write_file(*f, w.str() + "\n")) return exit_status::pteval::kWriteFailed;
  }
  if (results.empty()) {
    std::cerr << "pteval: " << rec.file << ": no pose has truth at its stamp\n";
    return exit_status::pteval::kUnusableInput;
  }
  return met ? exit_status::kSuccess : exit_status::pteval::kGoalMissed;
}

}  // namespace ptg::pteval
