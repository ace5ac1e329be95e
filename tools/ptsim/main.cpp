// ptsim: look at a scenario before running it, render any camera at any instant.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "components/record/core/mcap.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/preview.hpp"
#include "components/sim/core/scenario.hpp"
#include "components/sim/scenario_file.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/serialize.hpp"

namespace {

constexpr int kOk = 0;
constexpr int kUsage = 1;
constexpr int kInvalid = 2;
constexpr int kFailed = 3;

constexpr std::string_view kHelp = R"(NAME
    ptsim - check, draw and render ptgraph's simulated rigs

SYNOPSIS
    ptsim check SCENARIO
    ptsim preview SCENARIO [-o OUT.svg]
    ptsim render SCENARIO --camera NAME [--t SECONDS] [--what depth|rgb|amplitude|labels]
                 [--scale N] -o OUT.png
    ptsim calibration SCENARIO [-o OUT.yaml]
    ptsim report SCENARIO RECORDING.mcap -o DIR
    ptsim --help

DESCRIPTION
    A scenario (configs/scenarios/*.yaml) is a room with boxes, cameras (kinect1, kinect2,
    tof_p100, pmd_s3, rgb_fullhd) fixed in the room or riding on the robot, people walking
    paths, and optionally a robot carrying the AprilTag cube and a static arm. Everything is
    deterministic from the seeds: the same file renders the same bytes. The sim.* components
    render the same scenes inside a graph; configs/scenarios/README.md describes every key.

COMMANDS
    check SCENARIO
        Parses and checks the file; every problem is printed as FILE:LINE:COLUMN: error: KEY:
        MESSAGE with a hint. Prints a one-line summary when the file is valid.

    preview SCENARIO [-o OUT.svg]
        A top-down map: the room with a metre grid, boxes, each camera with the floor area it
        sees, every person's path from their start (numbered), the robot's path, a legend.
        Writes SVG to OUT (default: stdout).

    render SCENARIO --camera NAME [--t SECONDS] [--what W] [--scale N] -o OUT.png
        One frame of camera NAME at scenario time SECONDS (default 0), as a PNG, with the
        device's noise and invalid pixels. W: depth (colour-mapped, near red to far blue,
        invalid black; the default for depth cameras), rgb (the default for rgb_fullhd),
        amplitude (ToF cameras, grey), labels (ground truth: each person's id in its own
        colour, the robot grey, the room dark). Images narrower than 640 px are enlarged by
        an integer factor unless --scale is given.

    calibration SCENARIO [-o OUT.yaml]
        The cameras' poses as a calibration file for a graph's frames.calibration: one static
        transform world -> NAME_optical per camera (optical frame: x right, y down, z forward);
        for a camera on the robot (mount: robot) robot_base -> NAME_optical, its mount on the
        base, since the base itself is placed in the world at run time (marker fusion).

    report SCENARIO RECORDING.mcap -o DIR
        What a run recorded (sink.record) drawn over the scenario's map: each person's true
        path (GroundTruth topics, solid) and each track (Tracks topics, dashed), as
        DIR/top.svg and DIR/top.png, and DIR/report.md with the topics, message counts and time
        span of the recording. Accuracy metrics against the truth: `pteval tracks`.

EXIT STATUS
    0 done; 1 usage error; 2 the scenario is invalid; 3 a file could not be written.

EXAMPLES
    ptsim preview configs/scenarios/demo.yaml -o /tmp/top.svg
    ptsim render configs/scenarios/demo.yaml --camera kinect_a --t 3.5 -o /tmp/depth.png
    ptsim render configs/scenarios/demo.yaml --camera marker_cam --t 10 -o /tmp/rgb.png
)";

int usage(const std::string& message) {
  std::cerr << "ptsim: " << message << "\nTry 'ptsim --help'.\n";
  return kUsage;
}

std::optional<ptg::sim::Scenario> load(const std::string& file) {
  ptg::graph::Diagnostics diagnostics;
  auto s = ptg::sim::load_scenario(file, diagnostics);
  if (!diagnostics.all().empty()) std::cerr << diagnostics.format();
  if (diagnostics.has_errors()) return std::nullopt;
  return s;
}

bool write_text(const std::string& out, const std::string& text) {
  if (out.empty() || out == "-") {
    std::cout << text;
    return true;
  }
  std::ofstream f(out);
  f << text;
  if (!f) {
    std::cerr << "ptsim: cannot write " << out << "\n";
    return false;
  }
  return true;
}

cv::Mat colour_map_depth(const std::vector<float>& metres, int w, int h, double near, double far) {
  cv::Mat grey(h, w, CV_8UC1);
  cv::Mat invalid(h, w, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < w * h; ++i) {
    const float z = metres[static_cast<std::size_t>(i)];
    const bool ok = std::isfinite(z) && z > 0;
    grey.data[i] =
        ok ? static_cast<std::uint8_t>(std::clamp(255.0 * (z - near) / (far - near), 0.0, 255.0))
           : 0;
    invalid.data[i] = ok ? 0 : 255;
  }
  cv::Mat colour;
  cv::applyColorMap(255 - grey, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), invalid);
  return colour;
}

cv::Mat colour_labels(const std::vector<std::uint16_t>& labels, int w, int h) {
  cv::Mat out(h, w, CV_8UC3);
  for (int i = 0; i < w * h; ++i) {
    const auto l = labels[static_cast<std::size_t>(i)];
    cv::Vec3b c(40, 40, 40);
    if (ptg::sim::label::is_person(l)) {
      const auto k = static_cast<unsigned>(l) * 2654435761U;
      c = cv::Vec3b(static_cast<std::uint8_t>(80 + (k >> 8U) % 176),
                    static_cast<std::uint8_t>(80 + (k >> 16U) % 176),
                    static_cast<std::uint8_t>(80 + (k >> 24U) % 176));
    } else if (l == ptg::sim::label::kRobot || l == ptg::sim::label::kMarker) {
      c = cv::Vec3b(170, 170, 170);
    } else if (l >= ptg::sim::label::kFirstBox || l == ptg::sim::label::kArm) {
      c = cv::Vec3b(90, 70, 60);
    }
    out.at<cv::Vec3b>(i / w, i % w) = c;
  }
  return out;
}

int render(const std::string& file, const std::map<std::string, std::string>& opts) {
  const auto s = load(file);
  if (!s) return kInvalid;
  const auto camera = opts.find("--camera");
  const auto out = opts.find("-o");
  if (camera == opts.end()) return usage("render: --camera NAME is required");
  if (out == opts.end()) return usage("render: -o OUT.png is required");
  double t = 0;
  if (const auto it = opts.find("--t"); it != opts.end()) {
    const auto& v = it->second;
    if (std::from_chars(v.data(), v.data() + v.size(), t).ec != std::errc{} || t < 0) {
      return usage("render: --t expects seconds >= 0, got '" + v + "'");
    }
  }
  std::optional<ptg::sim::CameraSimulator> sim;
  try {
    sim.emplace(*s, camera->second);
  } catch (const std::invalid_argument& e) {
    std::cerr << "ptsim: " << e.what() << "\n";
    return kInvalid;
  }
  std::string what = sim->has_depth() ? "depth" : "rgb";
  if (const auto it = opts.find("--what"); it != opts.end()) what = it->second;
  const auto& cam = sim->camera();
  cv::Mat image;
  if (what == "depth" || what == "amplitude" || what == "labels") {
    if (!sim->has_depth() && what != "labels")
      return usage("render: " + cam.name + " has no depth sensor; use --what rgb");
    const int w = sim->has_depth() ? cam.depth.width : cam.rgb.width;
    const int h = sim->has_depth() ? cam.depth.height : cam.rgb.height;
    if (what == "labels") {
      if (sim->has_depth()) {
        (void)sim->depth(t);
        image = colour_labels(sim->last_depth_rendering().labels, w, h);
      } else {
        (void)sim->colour(t);
        image = colour_labels(sim->last_colour_rendering().labels, w, h);
      }
    } else if (sim->is_tof()) {
      const auto f = sim->tof(t);
      if (what == "depth") {
        image = colour_map_depth(f.depth, w, h, cam.min_range_m, cam.max_range_m);
      } else {
        cv::Mat a(h, w, CV_16UC1, const_cast<std::uint16_t*>(f.amplitude.data()));
        // Scaled to the 99th percentile: amplitude falls with the square of the range.
        std::vector<std::uint16_t> sorted = f.amplitude;
        std::nth_element(sorted.begin(),
                         sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() * 99 / 100),
                         sorted.end());
        const double top = std::max<double>(1, sorted[sorted.size() * 99 / 100]);
        cv::Mat a8;
        a.convertTo(a8, CV_8UC1, 255.0 / top);
        cv::cvtColor(a8, image, cv::COLOR_GRAY2BGR);
      }
    } else if (what == "depth") {
      const auto f = sim->depth(t);
      std::vector<float> m(f.mm.size());
      for (std::size_t i = 0; i < m.size(); ++i)
        m[i] = f.mm[i] == 0 ? NAN : static_cast<float>(f.mm[i]) / 1000.0F;
      image = colour_map_depth(m, w, h, cam.min_range_m, cam.max_range_m);
    } else {
      return usage("render: amplitude is only for ToF cameras (tof_p100, pmd_s3)");
    }
  } else if (what == "rgb") {
    if (!sim->has_colour()) return usage("render: " + cam.name + " has no colour sensor");
    const auto rgb = sim->colour(t);
    cv::Mat m(cam.rgb.height, cam.rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    cv::cvtColor(m, image, cv::COLOR_RGB2BGR);
  } else {
    return usage("render: --what expects depth, rgb, amplitude or labels, got '" + what + "'");
  }
  int scale = image.cols < 640 ? (640 + image.cols - 1) / image.cols : 1;
  if (const auto it = opts.find("--scale"); it != opts.end()) {
    const auto& v = it->second;
    if (std::from_chars(v.data(), v.data() + v.size(), scale).ec != std::errc{} || scale < 1 ||
        scale > 16) {
      return usage("render: --scale expects 1..16, got '" + v + "'");
    }
  }
  if (scale > 1) cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  if (!cv::imwrite(out->second, image)) {
    std::cerr << "ptsim: cannot write " << out->second << "\n";
    return kFailed;
  }
  std::cerr << "ptsim: " << cam.name << " (" << ptg::sim::model_name(cam.model) << ") " << what
            << " at t = " << t << " s -> " << out->second << "\n";
  return kOk;
}

std::string calibration_yaml(const ptg::sim::Scenario& s) {
  std::ostringstream o;
  o.precision(9);
  o << "# Camera poses of scenario '" << s.name << "' (" << s.file.string()
    << "), written by ptsim calibration.\ntransforms:\n";
  for (const auto& c : s.cameras) {
    // A camera on the robot is fixed to its base, not to the room: the base itself is placed in
    // the world at run time (marker fusion), so its transform's parent is robot_base.
    const bool on_robot = c.mount == ptg::sim::Mount::kRobot;
    const Eigen::Isometry3d& pose = on_robot ? c.base_T_camera : c.pose;
    const Eigen::Quaterniond q(pose.linear());
    const auto& t = pose.translation();
    o << "  - { parent: " << (on_robot ? "robot_base" : "world") << ", child: " << c.name
      << "_optical, translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "], rotation: ["
      << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "] }\n";
  }
  return o.str();
}

int report(const std::string& scenario_file, const std::string& recording, const std::string& dir) {
  const auto s = load(scenario_file);
  if (!s) return kInvalid;
  std::optional<ptg::record::McapCursor> cursor;
  try {
    cursor.emplace(recording);
  } catch (const std::exception& e) {
    std::cerr << "ptsim: " << e.what() << "\n";
    return kInvalid;
  }
  std::map<std::uint32_t, ptg::sim::Trail> truth, tracks;
  std::map<std::string, std::uint64_t> per_topic;
  std::int64_t first = 0, last = 0;
  std::uint64_t malformed = 0;
  try {
    while (const auto m = cursor->next()) {
      const auto& channel = cursor->channels().at(m->channel_id);
      ++per_topic[channel.topic];
      const auto schema = cursor->schemas().find(channel.schema_id);
      if (schema == cursor->schemas().end()) continue;
      try {
        if (schema->second.name == "ptg::msg::GroundTruth") {
          ptg::msg::GroundTruth g;
          ptg::msgs::deserialize(m->payload, g);
          first = first == 0 ? g.header().stamp_ns() : std::min(first, g.header().stamp_ns());
          last = std::max(last, g.header().stamp_ns());
          for (const auto& p : g.people()) {
            auto& t = truth[p.id()];
            t.label = "person " + std::to_string(p.id()) + " (truth)";
            t.colour = ptg::sim::palette_colour(p.id());
            t.points.emplace_back(p.position().x(), p.position().y());
          }
        } else if (schema->second.name == "ptg::msg::Tracks") {
          ptg::msg::Tracks ts;
          ptg::msgs::deserialize(m->payload, ts);
          for (const auto& tr : ts.items()) {
            auto& t = tracks[tr.id()];
            t.label = "track " + std::to_string(tr.id());
            t.colour = ptg::sim::palette_colour(tr.id() + 3);
            t.dashed = true;
            t.points.emplace_back(tr.position().x(), tr.position().y());
          }
        }
      } catch (const ptg::msgs::MalformedMessage&) {
        ++malformed;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "ptsim: " << recording << ": " << e.what() << "\n";
    return kInvalid;
  }
  std::vector<ptg::sim::Trail> trails;
  trails.reserve(truth.size() + tracks.size());
  for (auto& [id, t] : truth) trails.push_back(std::move(t));
  for (auto& [id, t] : tracks) trails.push_back(std::move(t));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const auto base = std::filesystem::path(dir);
  if (!write_text((base / "top.svg").string(), ptg::sim::preview_svg(*s, trails))) return kFailed;
  auto top = ptg::sim::preview_image(*s, trails);
  cv::Mat rgb(top.height, top.width, CV_8UC3, top.rgb.data());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite((base / "top.png").string(), bgr)) {
    std::cerr << "ptsim: cannot write " << (base / "top.png").string() << "\n";
    return kFailed;
  }
  std::ostringstream md;
  md << "# Run report: scenario " << s->name << "\n\n"
     << "Recording `" << recording << "`"
     << (cursor->truncated() ? " (cut: " + cursor->truncation_reason() + ")" : "") << ", "
     << std::fixed << std::setprecision(1)
     << (last > first ? static_cast<double>(last - first) / 1e9 : 0.0) << " s of ground truth.\n\n"
     << "![top view](top.png)\n\n| topic | messages |\n|---|---|\n";
  for (const auto& [topic, count] : per_topic) md << "| " << topic << " | " << count << " |\n";
  md << "\nPeople in the truth: " << truth.size() << "; tracks: " << tracks.size() << ".\n";
  if (tracks.empty()) {
    md << "\nNo Tracks topic was recorded: there is nothing to compare with the truth.\n";
  }
  md << "Accuracy metrics (MOTA, IDF1, HOTA, identity switches): `pteval tracks " << recording
     << "`.\n";
  if (malformed > 0) md << "\n" << malformed << " messages did not decode and were skipped.\n";
  if (!write_text((base / "report.md").string(), md.str())) return kFailed;
  std::cerr << "ptsim: report of " << recording << " in " << dir
            << " (top.svg, top.png, report.md)\n";
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty())
    return usage("expected a command: check, preview, render, calibration or report");
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kHelp;
    return kOk;
  }
  const std::string& command = args[0];
  if (command == "report") {
    if (args.size() != 5 || args[3] != "-o") {
      return usage("report: expected SCENARIO RECORDING.mcap -o DIR");
    }
    return report(args[1], args[2], args[4]);
  }
  if (command != "check" && command != "preview" && command != "render" &&
      command != "calibration") {
    return usage("unknown command '" + command + "'");
  }
  if (args.size() < 2 || args[1].starts_with("-"))
    return usage(command + ": expected a SCENARIO file");
  const std::string& file = args[1];
  std::map<std::string, std::string> opts;
  const std::vector<std::string> with_value = {"--camera", "--t", "--what", "--scale", "-o"};
  for (std::size_t i = 2; i < args.size(); i += 2) {  // OPTION VALUE pairs
    if (std::find(with_value.begin(), with_value.end(), args[i]) == with_value.end()) {
      return usage(command + ": unknown option '" + args[i] + "'");
    }
    if (i + 1 >= args.size()) return usage(command + ": " + args[i] + " expects a value");
    opts[args[i]] = args[i + 1];
  }
  const auto out = opts.count("-o") != 0U ? opts["-o"] : std::string();
  if (command == "render") return render(file, opts);
  const auto s = load(file);
  if (!s) return kInvalid;
  if (command == "check") {
    std::cout << file << ": valid: " << s->cameras.size() << " cameras, " << s->people.size()
              << " people" << (s->robot ? ", a robot" : "") << ", " << s->duration_s << " s\n";
    return kOk;
  }
  if (command == "preview") return write_text(out, ptg::sim::preview_svg(*s)) ? kOk : kFailed;
  return write_text(out, calibration_yaml(*s)) ? kOk : kFailed;
}
