#include "tools/ptfloor/command_line.hpp"

#include <cstdint>
#include <limits>

#include "tools/cli/exit_codes.hpp"
#include "tools/cli/manual.hpp"
#include "tools/cli/text.hpp"

namespace ptg::ptfloor {

namespace {

constexpr const char* kDescription =
    R"(Reads one PCD file (organized or not, in the camera's optical frame: x right, y down,
z forward), finds up to --planes (default 5) planes by sequential RANSAC with a
least-squares refit, and lists them, largest first: index, inlier share, the plane
a x + b y + c z + d = 0 (unit normal towards the camera, d = the camera's height above it),
the camera's tilt (0 degrees: looking straight down at it; 90: parallel to it) and the
inliers' centroid.

Automatic choice (marked *): of the planes whose normal is within 45 degrees of "up" in the
camera frame, the lowest (the floor, not a table top). --up y (default): an upright camera,
up is -y; --up z: a ceiling camera looking down, up is -z.

Semi-automatic: --pick N takes candidate N instead (from the listing of a first run).

The chosen plane is printed as the param line of detector.ground_based
(ground: plane, ground_plane: "a b c d") and, with -o, written to OUT.yaml with the
camera's height and tilt.

Stored with the calibration: --calibration RIG.yaml --frame FRAME adds (or replaces) the
line "- { frame: FRAME, plane: [a, b, c, d] }" under the file's ground_planes (created when
missing; the transforms and comments are kept). detector.ground_based with
ground: calibration (its default) then uses this plane for clouds in FRAME. The file is
rewritten only when the result loads cleanly (checked with the graph's own calibration
reader); otherwise it stays as it was and the error names the line.)";

constexpr const char* kExample =
    R"(ptfloor ../shared/data/pcl/grabber_sequences/frame_20121214T142255.814212.pcd
ptfloor kinect_a.pcd --calibration configs/calibration/lab.yaml --frame kinect_a_optical)";

}  // namespace

CommandLine::CommandLine()
    : table({.program = "ptfloor",
             .command = "",
             .operands = "CLOUD.pcd",
             .summary = "the floor plane in a depth camera's cloud: candidates, choice, height "
                        "and tilt",
             .description = kDescription}),
      up(table.choice("--up", {"y", "z"})
             .help("which way is up in the camera frame, roughly")
             .default_value("y")),
      pick(table.integer("--pick", "N", {0, std::numeric_limits<std::int64_t>::max()})
               .help("use candidate N (0-based)")),
      inlier(table.number("--inlier-m", "M", cli::NumberRange::above(0), "m")
                 .help("RANSAC inlier distance")
                 .default_value(0.03)),
      planes(table.integer("--planes", "N", {1, 20}).help("at most N candidates").default_value(5)),
      out(table.path("-o", "OUT.yaml").help("write the chosen plane")),
      calibration(table.path("--calibration", "RIG.yaml")
                      .help("store the chosen plane in the rig's calibration file (needs "
                            "--frame)")),
      frame(table.text("--frame", "FRAME")
                .help("the cloud's camera frame in the calibration, e.g. kinect_a_optical")) {}

std::string manual(const CommandLine& command_line) {
  const auto& table = command_line.table;
  std::string page = "NAME\n    ptfloor - " + table.info().summary + "\n\n";
  page += "SYNOPSIS\n" + table.synopsis(4, cli::kPageWidth) + "    ptfloor --help\n\n";
  page += "DESCRIPTION\n" + cli::indented(table.info().description, 4) + "\n";
  page += "OPTIONS\n" + table.options_text(4, cli::kPageWidth) + "\n";
  page += "EXIT STATUS\n" + cli::exit_status_text(cli::exit_status::ptfloor::kManual, 4);
  page += "\nEXAMPLE\n" + cli::indented(kExample, 4);
  return page;
}

}  // namespace ptg::ptfloor
