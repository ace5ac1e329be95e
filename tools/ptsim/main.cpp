// ptsim: look at a scenario before running it, render any camera at any instant.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <span>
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
#include "tools/cli/exit_codes.hpp"
#include "tools/cli/options.hpp"
#include "tools/ptsim/command_line.hpp"

namespace {

namespace exit_status = ptg::cli::exit_status;

int usage(const std::string& command, const std::string& what) {
  std::cerr << "ptsim: " << (command.empty() ? "" : command + ": ") << what << "\nTry 'ptsim "
            << (command.empty() ? "" : command + " ") << "--help'.\n";
  return exit_status::kUsage;
}

std::optional<ptg::sim::Scenario> load(const std::string& file) {
  ptg::files::Diagnostics diagnostics;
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

int render(const ptg::ptsim::RenderOptions& o, const ptg::cli::ParsedArgs& args,
           const std::string& file) {
  const auto s = load(file);
  if (!s) return exit_status::ptsim::kInvalidScenario;
  const std::string out = args.value(o.out).string();
  const double t = args.value(o.time);
  std::optional<ptg::sim::CameraSimulator> sim;
  try {
    sim.emplace(*s, args.value(o.camera));
  } catch (const std::invalid_argument& e) {
    std::cerr << "ptsim: " << e.what() << "\n";
    return exit_status::ptsim::kInvalidScenario;
  }
  const std::string what = args.get(o.what).value_or(sim->has_depth() ? "depth" : "rgb");
  const auto& cam = sim->camera();
  cv::Mat image;
  if (what == "depth" || what == "amplitude" || what == "labels") {
    if (!sim->has_depth() && what != "labels")
      return usage("render", cam.name + " has no depth sensor; use --what rgb");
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
      return usage("render", "amplitude is only for ToF cameras (tof_p100, pmd_s3)");
    }
  } else {
    if (!sim->has_colour()) return usage("render", cam.name + " has no colour sensor");
    const auto rgb = sim->colour(t);
    cv::Mat m(cam.rgb.height, cam.rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    cv::cvtColor(m, image, cv::COLOR_RGB2BGR);
  }
  // The table's range (1..16) keeps the factor within int.
  const int scale = args.has(o.scale)
                        ? static_cast<int>(args.value(o.scale))
                        : (image.cols < 640 ? (640 + image.cols - 1) / image.cols : 1);
  if (scale > 1) cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  if (!cv::imwrite(out, image)) {
    std::cerr << "ptsim: cannot write " << out << "\n";
    return exit_status::ptsim::kWriteFailed;
  }
  std::cerr << "ptsim: " << cam.name << " (" << ptg::sim::model_name(cam.model) << ") " << what
            << " at t = " << t << " s -> " << out << "\n";
  return exit_status::kSuccess;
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
  if (!s) return exit_status::ptsim::kInvalidScenario;
  std::optional<ptg::record::McapCursor> cursor;
  try {
    cursor.emplace(recording);
  } catch (const std::exception& e) {
    std::cerr << "ptsim: " << e.what() << "\n";
    return exit_status::ptsim::kUnreadableRecording;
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
    return exit_status::ptsim::kUnreadableRecording;
  }
  std::vector<ptg::sim::Trail> trails;
  trails.reserve(truth.size() + tracks.size());
  for (auto& [id, t] : truth) trails.push_back(std::move(t));
  for (auto& [id, t] : tracks) trails.push_back(std::move(t));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const auto base = std::filesystem::path(dir);
  if (!write_text((base / "top.svg").string(), ptg::sim::preview_svg(*s, trails))) {
    return exit_status::ptsim::kWriteFailed;
  }
  auto top = ptg::sim::preview_image(*s, trails);
  cv::Mat rgb(top.height, top.width, CV_8UC3, top.rgb.data());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite((base / "top.png").string(), bgr)) {
    std::cerr << "ptsim: cannot write " << (base / "top.png").string() << "\n";
    return exit_status::ptsim::kWriteFailed;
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
  if (!write_text((base / "report.md").string(), md.str())) {
    return exit_status::ptsim::kWriteFailed;
  }
  std::cerr << "ptsim: report of " << recording << " in " << dir
            << " (top.svg, top.png, report.md)\n";
  return exit_status::kSuccess;
}

// The one SCENARIO operand of `command`, or the usage error that says what is missing.
std::optional<std::string> scenario_operand(const std::string& command,
                                            const ptg::cli::ParsedArgs& args, int& status) {
  const auto& operands = args.operands();
  if (operands.empty()) {
    status = usage(command, "expected a SCENARIO file");
    return std::nullopt;
  }
  if (operands.size() > 1) {
    status = usage(command, "unexpected argument '" + operands[1] + "'");
    return std::nullopt;
  }
  return operands[0];
}

int check(const ptg::cli::ParsedArgs& args) {
  int status = exit_status::kSuccess;
  const auto file = scenario_operand("check", args, status);
  if (!file) return status;
  const auto s = load(*file);
  if (!s) return exit_status::ptsim::kInvalidScenario;
  std::cout << *file << ": valid: " << s->cameras.size() << " cameras, " << s->people.size()
            << " people" << (s->robot ? ", a robot" : "") << ", " << s->duration_s << " s\n";
  return exit_status::kSuccess;
}

// preview and calibration: the scenario drawn or described, to -o or stdout.
int write_command(const std::string& command, const ptg::cli::ParsedArgs& args,
                  const ptg::cli::PathOption& out,
                  std::string (*text)(const ptg::sim::Scenario& scenario)) {
  int status = exit_status::kSuccess;
  const auto file = scenario_operand(command, args, status);
  if (!file) return status;
  const auto s = load(*file);
  if (!s) return exit_status::ptsim::kInvalidScenario;
  return write_text(args.get(out).value_or("").string(), text(*s))
             ? exit_status::kSuccess
             : exit_status::ptsim::kWriteFailed;
}

std::string preview_text(const ptg::sim::Scenario& s) {
  return ptg::sim::preview_svg(s);
}

// Parses a command's arguments with its table: its page on --help, else the command's result.
template <class Options, class Command>
int dispatch(const Options& options, std::span<const std::string> args, Command command) {
  const auto parsed = options.table.parse(args);
  if (parsed.help_requested()) {
    std::cout << ptg::ptsim::command_page(options.table);
    return exit_status::kSuccess;
  }
  return command(options, parsed);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const ptg::ptsim::CommandLine cli;
  if (args.empty()) {
    return usage("", "expected a command: check, preview, render, calibration or report");
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << ptg::ptsim::manual(cli);
    return exit_status::kSuccess;
  }
  const std::string& command = args[0];
  const std::span<const std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "check") {
      return dispatch(cli.check, rest,
                      [](const auto&, const auto& parsed) { return check(parsed); });
    }
    if (command == "preview") {
      return dispatch(cli.preview, rest, [](const auto& o, const auto& parsed) {
        return write_command("preview", parsed, o.out, preview_text);
      });
    }
    if (command == "calibration") {
      return dispatch(cli.calibration, rest, [](const auto& o, const auto& parsed) {
        return write_command("calibration", parsed, o.out, calibration_yaml);
      });
    }
    if (command == "render") {
      return dispatch(cli.render, rest, [](const auto& o, const auto& parsed) {
        int status = exit_status::kSuccess;
        const auto file = scenario_operand("render", parsed, status);
        return file ? render(o, parsed, *file) : status;
      });
    }
    if (command == "report") {
      return dispatch(cli.report, rest, [](const auto& o, const auto& parsed) {
        const auto& operands = parsed.operands();
        if (operands.size() != 2) {
          return usage("report", "expected SCENARIO RECORDING.mcap -o DIR");
        }
        return report(operands[0], operands[1], parsed.value(o.out).string());
      });
    }
  } catch (const ptg::cli::UsageError& e) {
    std::cerr << "ptsim: " << e.what() << "\nTry 'ptsim " << command << " --help'.\n";
    return exit_status::kUsage;
  }
  std::vector<std::string> names;
  for (const auto* table : cli.commands()) names.push_back(table->info().command);
  const std::string near = ptg::cli::closest_name(command, names);
  return usage("", "unknown command '" + command + "'" +
                       (near.empty() ? "" : "; did you mean '" + near + "'?"));
}
