#include "tools/ptsim/command_line.hpp"

#include "tools/cli/exit_codes.hpp"
#include "tools/cli/manual.hpp"
#include "tools/cli/text.hpp"

namespace ptg::ptsim {

namespace {

constexpr const char* kProgram = "ptsim";

constexpr const char* kDescription =
    R"(A scenario (configs/scenarios/*.yaml) is a room with boxes, cameras (kinect1, kinect2,
tof_p100, pmd_s3, rgb_fullhd) fixed in the room or riding on the robot, people walking
paths, and optionally a robot carrying the AprilTag cube and a static arm. Everything is
deterministic from the seeds: the same file renders the same bytes. The sim.* components
render the same scenes inside a graph; configs/scenarios/README.md describes every key.)";

constexpr const char* kCheck =
    R"(Parses and checks the file; every problem is printed as FILE:LINE:COLUMN: error: KEY:
MESSAGE with a hint. Prints a one-line summary when the file is valid.)";

constexpr const char* kPreview =
    R"(A top-down map: the room with a metre grid, boxes, each camera with the floor area it
sees, every person's path from their start (numbered), the robot's path, a legend.
Writes SVG to OUT (default: stdout).)";

constexpr const char* kRender =
    R"(One frame of camera NAME at scenario time SECONDS (default 0), as a PNG, with the
device's noise and invalid pixels. W: depth (colour-mapped, near red to far blue,
invalid black; the default for depth cameras), rgb (the default for rgb_fullhd),
amplitude (ToF cameras, grey), labels (ground truth: each person's id in its own
colour, the robot grey, the room dark). Images narrower than 640 px are enlarged by
an integer factor unless --scale is given.)";

constexpr const char* kCalibration =
    R"(The cameras' poses as a calibration file for a graph's frames.calibration: one static
transform world -> NAME_optical per camera (optical frame: x right, y down, z forward);
for a camera on the robot (mount: robot) robot_base -> NAME_optical, its mount on the
base, since the base itself is placed in the world at run time (marker fusion).)";

constexpr const char* kReport =
    R"(What a run recorded (sink.record) drawn over the scenario's map: each person's true
path (GroundTruth topics, solid) and each track (Tracks topics, dashed), as
DIR/top.svg and DIR/top.png, and DIR/report.md with the topics, message counts and time
span of the recording. Accuracy metrics against the truth: `pteval tracks`.)";

constexpr const char* kExamples =
    R"(ptsim preview configs/scenarios/demo.yaml -o /tmp/top.svg
ptsim render configs/scenarios/demo.yaml --camera kinect_a --t 3.5 -o /tmp/depth.png
ptsim render configs/scenarios/demo.yaml --camera marker_cam --t 10 -o /tmp/rgb.png)";

}  // namespace

CheckOptions::CheckOptions()
    : table({.program = kProgram,
             .command = "check",
             .operands = "SCENARIO",
             .summary = "check a scenario file",
             .description = kCheck}) {}

PreviewOptions::PreviewOptions()
    : table({.program = kProgram,
             .command = "preview",
             .operands = "SCENARIO",
             .summary = "a scenario's top-down map as SVG",
             .description = kPreview}),
      out(table.path("-o", "OUT.svg")
              .help("write the SVG to OUT.svg (-: stdout)")
              .default_text("stdout")) {}

RenderOptions::RenderOptions()
    : table({.program = kProgram,
             .command = "render",
             .operands = "SCENARIO",
             .summary = "one frame of a camera as a PNG",
             .description = kRender}),
      camera(table.text("--camera", "NAME").help("the camera of the scenario").required()),
      time(table.number("--t", "SECONDS", cli::NumberRange::at_least(0), "s")
               .help("the scenario time of the frame")
               .default_value(0)),
      what(table.choice("--what", {"depth", "rgb", "amplitude", "labels"})
               .value_name("W")
               .help("what to draw: depth (colour-mapped, near red to far blue, invalid black), "
                     "rgb, amplitude (ToF cameras, grey), or labels (ground truth: each "
                     "person's id in its own colour, the robot grey, the room dark)")
               .default_text("depth; rgb for a camera without depth (rgb_fullhd)")),
      scale(table.integer("--scale", "N", {1, 16})
                .help("enlarge the image N times")
                .default_text("the integer factor that makes an image narrower than 640 px at "
                              "least 640 px wide")),
      out(table.path("-o", "OUT.png").help("the PNG to write").required()) {}

CalibrationOptions::CalibrationOptions()
    : table({.program = kProgram,
             .command = "calibration",
             .operands = "SCENARIO",
             .summary = "the cameras' poses as a calibration file",
             .description = kCalibration}),
      out(table.path("-o", "OUT.yaml")
              .help("write the calibration to OUT.yaml (-: stdout)")
              .default_text("stdout")) {}

ReportOptions::ReportOptions()
    : table({.program = kProgram,
             .command = "report",
             .operands = "SCENARIO RECORDING.mcap",
             .summary = "what a run recorded, drawn over the scenario's map",
             .description = kReport}),
      out(table.path("-o", "DIR")
              .help("the folder to write top.svg, top.png and report.md to")
              .required()) {}

std::vector<const cli::OptionTable*> CommandLine::commands() const {
  return {&check.table, &preview.table, &render.table, &calibration.table, &report.table};
}

std::string manual(const CommandLine& command_line) {
  std::string page =
      "NAME\n    ptsim - check, draw and render ptgraph's simulated rigs\n\nSYNOPSIS\n";
  for (const auto* command : command_line.commands()) page += command->synopsis(4, cli::kPageWidth);
  page += "    ptsim --help\n    ptsim COMMAND --help\n";
  page += "\nDESCRIPTION\n" + cli::indented(kDescription, 4) + "\nCOMMANDS\n";
  for (const auto* command : command_line.commands())
    page += cli::command_entry(*command, 4) + "\n";
  page += "EXIT STATUS\n" + cli::exit_status_text(cli::exit_status::ptsim::kManual, 4);
  page += "\nEXAMPLES\n" + cli::indented(kExamples, 4);
  return page;
}

std::string command_page(const cli::OptionTable& table) {
  return cli::command_page(table, cli::exit_status::ptsim::kManual, "ptsim --help: every command");
}

}  // namespace ptg::ptsim
