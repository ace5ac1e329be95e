// ptfloor: find the floor in a camera's cloud (seed 003 section 2.6, seed 004's ground plane
// modes): the candidate planes by RANSAC, the one the detectors would choose, the camera's height
// and tilt above it, and the plane written for detector.ground_based's ground_plane param.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "components/detector/core/ground_plane.hpp"
#include "components/source/readers.hpp"
#include "graph/loader/calibration.hpp"
#include "idl/fastdds/sensors.h"
#include "tools/cli/exit_codes.hpp"
#include "tools/cli/options.hpp"
#include "tools/ptfloor/command_line.hpp"

namespace {

namespace exit_status = ptg::cli::exit_status;

int usage(const std::string& message) {
  std::cerr << "ptfloor: " << message << "\nTry 'ptfloor --help'.\n";
  return exit_status::kUsage;
}

// Adds or replaces FRAME's line under ground_planes in a calibration file's text, then keeps
// the result only if the graph's calibration reader accepts it. Returns "added" / "replaced",
// or nullopt with `error` set (the file untouched).
std::optional<std::string> store_in_calibration(const std::filesystem::path& path,
                                                const std::string& frame, const std::string& entry,
                                                std::string& error) {
  std::vector<std::string> lines;
  {
    std::ifstream in(path);
    if (!in && std::filesystem::exists(path)) {
      error = "cannot read it";
      return std::nullopt;
    }
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  const auto is_top_level = [](const std::string& l) {
    return !l.empty() && l[0] != ' ' && l[0] != '#' && l[0] != '-';
  };
  const auto header = std::find_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.rfind("ground_planes:", 0) == 0;
  });
  std::string what = "added";
  if (header == lines.end()) {
    if (std::filesystem::exists(path)) {
      lines.emplace_back(
          "# Floors of the cameras, a x + b y + c z + d = 0 in each frame: "
          "ptfloor --calibration.");
    }
    lines.emplace_back("ground_planes:");
    lines.push_back(entry);
  } else {
    if (header->find_first_not_of(' ', 14) != std::string::npos &&
        (*header)[header->find_first_not_of(' ', 14)] != '#') {
      error =
          "its ground_planes is not a block list ('ground_planes:' alone on its line, one "
          "'- { frame, plane }' per line below): edit it by hand";
      return std::nullopt;
    }
    auto end = std::find_if(header + 1, lines.end(), is_top_level);
    // Our own lines only: "- { frame: NAME, ...". A block-style entry for the frame stays, and
    // the reader then refuses the duplicate.
    const auto names_frame = [&](const std::string& l) {
      std::istringstream in(l);
      std::string dash, brace, key, name;
      in >> dash >> brace >> key >> name;
      if (!name.empty() && name.back() == ',') name.pop_back();
      return dash == "-" && brace == "{" && key == "frame:" && name == frame;
    };
    const auto old = std::find_if(header + 1, end, names_frame);
    if (old != end) {
      *old = entry;
      what = "replaced";
    } else {
      auto last = end;
      while (last != header + 1 && (last - 1)->find_first_not_of(' ') == std::string::npos) --last;
      lines.insert(last, entry);
    }
  }
  auto temporary = path;
  temporary += ".ptfloor.tmp";
  {
    std::ofstream o(temporary);
    for (const auto& l : lines) o << l << "\n";
    if (!o.flush()) {
      error = "cannot write " + temporary.string();
      return std::nullopt;
    }
  }
  ptg::files::Diagnostics diagnostics;
  ptg::graph::load_calibration_file(temporary, {path.string(), 0, 0}, diagnostics);
  if (diagnostics.errors() > 0) {
    std::filesystem::remove(temporary);
    error = "the result would not load:\n" + diagnostics.format();
    return std::nullopt;
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    error = "cannot replace it: " + ec.message();
    return std::nullopt;
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const ptg::ptfloor::CommandLine cli;
  std::optional<ptg::cli::ParsedArgs> parsed;
  try {
    parsed = cli.table.parse(args);
  } catch (const ptg::cli::UsageError& e) {
    return usage(e.what());
  }
  if (parsed->help_requested()) {
    std::cout << ptg::ptfloor::manual(cli);
    return exit_status::kSuccess;
  }
  const auto& operands = parsed->operands();
  if (operands.empty()) return usage("expected a CLOUD.pcd");
  if (operands.size() > 1)
    return usage("expected one CLOUD.pcd, got a second: '" + operands[1] + "'");
  const std::string& file = operands[0];
  const std::string out = parsed->get(cli.out).value_or("").string();
  const std::string up = parsed->value(cli.up);
  const std::string calibration = parsed->get(cli.calibration).value_or("").string();
  const std::string frame = parsed->get(cli.frame).value_or("");
  const std::optional<std::int64_t> pick = parsed->get(cli.pick);
  ptg::detection::PlaneSearchConfig search;
  search.inlier_m = parsed->value(cli.inlier);
  search.max_planes = static_cast<std::size_t>(parsed->value(cli.planes));
  if (calibration.empty() != frame.empty()) {
    return usage("--calibration and --frame go together");
  }

  ptg::msg::PointCloud cloud;
  try {
    cloud = ptg::source::read_pcd(file);
  } catch (const std::exception& e) {
    std::cerr << "ptfloor: " << e.what() << "\n";
    return exit_status::ptfloor::kCannotRead;
  }
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.points().x().size());
  for (std::size_t i = 0; i < cloud.points().x().size(); ++i) {
    points.emplace_back(cloud.points().x()[i], cloud.points().y()[i], cloud.points().z()[i]);
  }
  const auto planes = ptg::detection::find_planes(points, search);
  ptg::detection::GroundChoice choice;
  choice.up_hint = up == "y" ? -Eigen::Vector3d::UnitY() : -Eigen::Vector3d::UnitZ();
  const auto automatic = ptg::detection::choose_ground(planes, choice);

  std::printf("%s: %zu points, %zu candidate planes (RANSAC, inliers within %.3f m)\n",
              file.c_str(), points.size(), planes.size(), search.inlier_m);
  std::size_t searched = 0;
  for (const auto& p : planes) searched += p.inliers;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const auto& p = planes[i];
    std::printf(
        "%c %zu  %5.1f %%  plane %+.5f %+.5f %+.5f %+.4f  height %.3f m  tilt %5.1f deg  "
        "centroid (%.2f, %.2f, %.2f)\n",
        automatic && *automatic == i ? '*' : ' ', i,
        100.0 * static_cast<double>(p.inliers) /
            static_cast<double>(std::max<std::size_t>(searched, 1)),
        p.plane.normal.x(), p.plane.normal.y(), p.plane.normal.z(), p.plane.d, p.camera_height_m,
        p.tilt_deg, p.centroid.x(), p.centroid.y(), p.centroid.z());
  }
  std::optional<std::size_t> chosen = automatic;
  if (pick) {
    if (static_cast<std::size_t>(*pick) >= planes.size()) {
      std::cerr << "ptfloor: --pick " << *pick << ": there are " << planes.size()
                << " candidates (0.." << static_cast<long>(planes.size()) - 1 << ")\n";
      return exit_status::ptfloor::kNoFloor;
    }
    chosen = static_cast<std::size_t>(*pick);
  }
  if (!chosen) {
    std::cerr << "ptfloor: no plane within 45 degrees of up (-" << up << "): try --up "
              << (up == "y" ? "z" : "y") << " or --pick N\n";
    return exit_status::ptfloor::kNoFloor;
  }
  const auto& floor = planes[*chosen];
  const auto& n = floor.plane.normal;
  char line[160];
  std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f", n.x(), n.y(), n.z(), floor.plane.d);
  std::printf("\nfloor: candidate %zu%s; camera %.3f m above it, tilted %.1f degrees\n", *chosen,
              pick ? " (picked)" : " (automatic)", floor.camera_height_m, floor.tilt_deg);
  std::printf("detector.ground_based params: { ground: plane, ground_plane: \"%s\" }\n", line);
  if (!out.empty()) {
    std::ofstream o(out);
    o << "# Floor of " << std::filesystem::path(file).filename().string()
      << ", written by ptfloor: a x + b y + c z + d = 0 in the camera's optical frame.\n"
      << "ground_plane: \"" << line << "\"\ncamera_height_m: " << floor.camera_height_m
      << "\ntilt_deg: " << floor.tilt_deg << "\n";
    if (!o) {
      std::cerr << "ptfloor: cannot write " << out << "\n";
      return exit_status::ptfloor::kCannotWrite;
    }
  }
  if (!calibration.empty()) {
    char entry[320];
    std::snprintf(entry, sizeof entry,
                  "  - { frame: %s, plane: [%.6f, %.6f, %.6f, %.6f] }  # ptfloor %s: %.3f m, "
                  "%.1f deg",
                  frame.c_str(), n.x(), n.y(), n.z(), floor.plane.d,
                  std::filesystem::path(file).filename().string().c_str(), floor.camera_height_m,
                  floor.tilt_deg);
    std::string error;
    const auto done = store_in_calibration(calibration, frame, entry, error);
    if (!done) {
      std::cerr << "ptfloor: " << calibration << " left as it was: " << error << "\n";
      return exit_status::ptfloor::kCannotWrite;
    }
    std::printf("stored in %s: ground_planes entry for frame %s %s\n", calibration.c_str(),
                frame.c_str(), done->c_str());
  }
  return exit_status::kSuccess;
}
