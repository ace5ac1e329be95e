#include "tools/pteval/command_line.hpp"

#include "tools/cli/exit_codes.hpp"
#include "tools/cli/manual.hpp"
#include "tools/cli/text.hpp"

namespace ptg::pteval {

namespace {

constexpr const char* kProgram = "pteval";

constexpr const char* kDescription =
    R"(pteval reads what sink.record wrote (MCAP with the catalog's CDR payloads) and compares
what the components said with what was true: the simulator's GroundTruth (sim.truth), the
simulated ToF truth masks (sim.tof truth_mask), or labels recorded from a real rig. Topics
default to the only topic of the needed type in the recording; name one when there are
several. pteval tof reads a scenario instead and runs the ToF propagator on it. Every
figure it prints says what it was computed from.)";

constexpr const char* kTracks =
    R"(Tracks (Tracks) against the truth (GroundTruth) on the floor. Each tracks message is
compared with the truth interpolated at its stamp. Prints CLEAR MOT (MOTA, MOTP in
metres, ID switches, fragmentations, mostly tracked / partially / mostly lost), IDF1
(IDP, IDR) and HOTA (DetA, AssA, LocA) at each --threshold (default 1.0 and 0.5 m).
--states: which tracks count: confirmed (default), lost (confirmed and lost), all.
--json FILE: every result as one JSON array. --svg FILE: tracks against the truth from
above, each track in the colour of the person IDF1 matched it to.
--min-mota X, --min-idf1 X: exit 4 when the first threshold's value is below X.
Several recordings are the pieces of one run, in the order they were recorded (a
recorder with numbered: true that its host restarted: run.mcap run.1.mcap): read as
one, each piece's tracks counted as new tracks (a restarted tracker numbers afresh).)";

constexpr const char* kFlow =
    R"(Counted crossings (FlowEvent, from counter.flow) against the real ones: every time a
person of the GroundTruth goes from zone A to zone B or back (the zones file of the
counter; a U-turn is no crossing). A counted event stands for the instant halfway
between its first point in its first zone and its last point in the other; it matches
a real crossing of the same direction within --tolerance-s (default 2 s), one to one.
Prints TP, FN, FP, precision, recall and accuracy = TP / (TP + FN + FP) (seed 003
section 2.8.2) for A->B, B->A and both. --min-accuracy X: exit 4 below X.)";

constexpr const char* kDetections =
    R"(A detector's Detections against the people of the GroundTruth interpolated at each
message's stamp, per camera (the messages' camera field) and for all together: each
frame's detections paired one to one with people within --threshold (default 0.3 m)
on the floor; precision and recall. Without --scenario every person of the truth
counts, seen by the camera or not. --scenario FILE: a camera of that name in the
scenario (set the detector's camera param to it) counts only the people whose middle
(--seen-at middle, the default: half their height) or head (--seen-at head, 0.1 m
below its top: for a top-view camera) is inside its image and range, and, with the
detections, only those within
--max-range (default 6 m) of it on the floor; occlusion is not known, so people hidden
behind others still count as missed.)";

constexpr const char* kMasks =
    R"(Per-pixel precision and recall of HumanSegmentation masks (any label > 0 is human)
against the truth masks of the same stamp, summed over the frames. --truth-file: the
truth masks are in another recording (sink.record keeps one topic per type).)";

constexpr const char* kPoses =
    R"(Position error (m) and orientation error (degrees, the angle of the relative rotation)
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
id, a face of the cube, detected by two or more cameras at that stamp: the goals'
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
--json FILE: every row, the distance bins and each pose's errors as one JSON object.)";

constexpr const char* kEm =
    R"(Estimates the tracker's process noise q (white acceleration, m^2/s^3) and measurement
noise R (m^2) by expectation-maximisation (seed 003 section 2.5) from recorded
detections: each detection within --radius (default 0.5 m) of exactly one person of
the truth joins that person's trajectory (one detection per person and stamp). Prints
progress per iteration and the tracker.people params to use.)";

constexpr const char* kSweep =
    R"(MOTA, IDF1 and HOTA of several recordings made with different values of one
parameter, drawn against it, with the table on stdout.)";

constexpr const char* kTof =
    R"(The ToF propagator (tof.propagator, seed 000) replayed offline on a simulated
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
delay is below. A camera that is not in the scenario or is no ToF camera exits 2.)";

constexpr const char* kOnlyTopic = "the only one of its type recorded";

cli::TextOption truth_topic(cli::OptionTable& table) {
  return table.text("--truth", "TOPIC").help("the GroundTruth topic").default_text(kOnlyTopic);
}

// --json FILE, writing `what` ("every result as one JSON array").
cli::PathOption json_file(cli::OptionTable& table, const std::string& what) {
  return table.path("--json", "FILE").help("write FILE: " + what);
}

cli::TextOption track_states(cli::OptionTable& table) {
  return table.choice("--states", {"confirmed", "lost", "all"})
      .help("which tracks count: the confirmed ones, lost ones too, or all")
      .default_value("confirmed");
}

}  // namespace

TracksOptions::TracksOptions()
    : table({.program = kProgram,
             .command = "tracks",
             .operands = "RECORDING.mcap...",
             .summary = "tracks against the truth: CLEAR MOT, IDF1 and HOTA",
             .description = kTracks}),
      truth(truth_topic(table)),
      tracks(table.text("--tracks", "TOPIC").help("the Tracks topic").default_text(kOnlyTopic)),
      states(track_states(table)),
      thresholds(table.number("--threshold", "M", cli::NumberRange::any(), "m")
                     .help("the match distance on the floor to score at")
                     .default_text("1.0 and 0.5 m")
                     .repeatable()),
      json(json_file(table, "every result as one JSON array")),
      svg(table.path("--svg", "FILE")
              .help("draw the tracks against the truth from above to FILE, each track in the "
                    "colour of the person IDF1 matched it to")),
      min_mota(table.number("--min-mota", "X", cli::NumberRange::any())
                   .help("exit 4 when MOTA at the first threshold is below X")),
      min_idf1(table.number("--min-idf1", "X", cli::NumberRange::any())
                   .help("exit 4 when IDF1 at the first threshold is below X")),
      exclude(table.text("--exclude", "FROM-TO")
                  .help("leave out the tracks stamped between two local times of day, "
                        "HH:MM:SS[.mmm]-HH:MM:SS[.mmm] as the rig's logs print them (a fault's "
                        "seconds)")
                  .repeatable()) {}

FlowOptions::FlowOptions()
    : table({.program = kProgram,
             .command = "flow",
             .operands = "RECORDING.mcap",
             .summary = "counted crossings against the real ones",
             .description = kFlow}),
      zones(table.path("--zones", "FILE").help("the counter's zones file").required()),
      truth(truth_topic(table)),
      events(table.text("--events", "TOPIC").help("the FlowEvent topic").default_text(kOnlyTopic)),
      tolerance(table.number("--tolerance-s", "S", cli::NumberRange::any(), "s")
                    .help("how far apart a counted event and a real crossing may be to match")
                    .default_value(2)),
      json(json_file(table, "the scores as JSON")),
      min_accuracy(table.number("--min-accuracy", "X", cli::NumberRange::any())
                       .help("exit 4 when the accuracy of both directions is below X")) {}

DetectionsOptions::DetectionsOptions()
    : table({.program = kProgram,
             .command = "detections",
             .operands = "RECORDING.mcap",
             .summary = "a detector's detections against the truth",
             .description = kDetections}),
      truth(truth_topic(table)),
      detections(table.text("--detections", "TOPIC")
                     .help("the Detections topic")
                     .default_text(kOnlyTopic)),
      threshold(table.number("--threshold", "M", cli::NumberRange::any(), "m")
                    .help("the match distance on the floor")
                    .default_value(0.3)),
      json(json_file(table, "the scores per camera and for all together as one JSON array")),
      scenario(table.path("--scenario", "FILE")
                   .help("count only the people the scenario's camera of each camera's name "
                         "sees")),
      max_range(table.number("--max-range", "M", cli::NumberRange::any(), "m")
                    .help("with --scenario: count only the people and detections this near the "
                          "camera on the floor")
                    .default_value(6)),
      seen_at(table.choice("--seen-at", {"middle", "head"})
                  .help("with --scenario: what of a person the camera must see, their middle "
                        "(half their height) or head (0.1 m below its top: for a top-view "
                        "camera)")
                  .default_value("middle")) {}

MasksOptions::MasksOptions()
    : table({.program = kProgram,
             .command = "masks",
             .operands = "RECORDING.mcap",
             .summary = "segmentation masks against the truth masks",
             .description = kMasks}),
      truth(table.text("--truth", "TOPIC").help("the truth's HumanSegmentation topic").required()),
      estimate(table.text("--estimate", "TOPIC")
                   .help("the estimated HumanSegmentation topic")
                   .required()),
      truth_file(table.path("--truth-file", "REC")
                     .help("the recording that holds the truth masks")
                     .default_text("RECORDING.mcap")),
      json(json_file(table, "the scores as JSON")) {}

PosesOptions::PosesOptions()
    : table({.program = kProgram,
             .command = "poses",
             .operands = "RECORDING.mcap",
             .summary = "estimated robot poses against the truth at their own stamps",
             .description = kPoses}),
      estimate(table.text("--estimate", "TOPIC")
                   .help("the PoseWithCovariance topic")
                   .default_text(kOnlyTopic)),
      truth(truth_topic(table)),
      max_gap(table.number("--max-gap-s", "S", cli::NumberRange::at_least(0), "s")
                  .help("leave out an estimate farther than this from the nearer truth message")
                  .default_value(0.05)),
      frame(table.choice("--frame", {"base", "cube"})
                .help("what every estimate is the pose of")
                .default_text("what each one's child_frame_id says")),
      scenario(table.path("--scenario", "FILE")
                   .help("the scenario: the cube's height and tag ids, and the cameras to bin "
                         "the errors by distance from")),
      cube_height(table.number("--cube-height", "M", cli::NumberRange::any(), "m")
                      .help("the height of the cube's centre above the robot base")
                      .default_text("robot.marker.centre_height_m of --scenario")),
      tags(table.text("--tags", "TOPIC")
               .help("a TagDetections topic")
               .default_text("every TagDetections topic recorded")
               .repeatable()),
      stamp_tolerance(table.number("--stamp-tolerance-s", "S", cli::NumberRange::at_least(0), "s")
                          .help("how far from an estimate's stamp a camera's tags count")
                          .default_value(0.005)),
      max_position_rmse(table.number("--max-position-rmse", "M", cli::NumberRange::above(0), "m")
                            .help("exit 4 when the position RMSE of \"face in 2+ cameras\" (of "
                                  "all poses without a tags topic) is above M")),
      max_orientation_rmse(
          table.number("--max-orientation-rmse", "DEG", cli::NumberRange::above(0), "deg")
              .help("exit 4 when the orientation RMSE of that row is above DEG")),
      json(json_file(table,
                     "every row, the distance bins and each pose's errors as one JSON object")) {}

EmOptions::EmOptions()
    : table({.program = kProgram,
             .command = "em",
             .operands = "RECORDING.mcap",
             .summary = "the tracker's noise estimated from recorded detections",
             .description = kEm}),
      truth(truth_topic(table)),
      detections(table.text("--detections", "TOPIC")
                     .help("the Detections topic")
                     .default_text(kOnlyTopic)),
      radius(table.number("--radius", "M", cli::NumberRange::any(), "m")
                 .help("a detection this near exactly one person joins that person's trajectory")
                 .default_value(0.5)),
      iterations(table.integer("--iterations", "N", {1, 1000000})
                     .help("at most this many EM iterations")
                     .default_value(100)) {}

SweepOptions::SweepOptions()
    : table({.program = kProgram,
             .command = "sweep",
             .operands = "PARAM VALUE=RECORDING.mcap...",
             .summary = "tracking scores drawn against the values of one parameter",
             .description = kSweep}),
      out(table.path("-o", "OUT.svg").help("the picture to write").required()),
      threshold(table.number("--threshold", "M", cli::NumberRange::any(), "m")
                    .help("the match distance on the floor")
                    .default_value(1)),
      states(track_states(table)),
      truth(truth_topic(table)),
      tracks(table.text("--tracks", "TOPIC").help("the Tracks topic").default_text(kOnlyTopic)) {}

TofOptions::TofOptions()
    : table({.program = kProgram,
             .command = "tof",
             .operands = "SCENARIO.yaml",
             .summary = "the ToF propagator replayed on a scenario at each delay",
             .description = kTof}),
      camera(table.text("--camera", "NAME").help("the ToF camera of the scenario").required()),
      delays(table.text("--delays", "LIST")
                 .help("comma-separated delays of the ground truth in seconds, each above 0 and at "
                       "most 30")
                 .default_text("1,2,5,10")
                 .repeatable()),
      delay(table.number("--delay", "S", cli::NumberRange::above_up_to(0, 30), "s")
                .help("one more delay")
                .repeatable()),
      truth_camera(table.text("--truth-camera", "NAME")
                       .help("the ground truth is what this depth camera sees of each person")
                       .default_text("every person's whole body")),
      flow(table.choice("--flow", {"dis", "tvl1", "farneback"})
               .help("the optical flow on the amplitude images")
               .default_value("dis")),
      duration(table.number("--duration", "S", cli::NumberRange::above(0), "s")
                   .help("replay this long")
                   .default_text("to the end")),
      start(table.number("--start", "S", cli::NumberRange::at_least(0), "s")
                .help("replay from this scenario time")
                .default_value(0)),
      ground_truth_hz(table.number("--ground-truth-hz", "HZ", cli::NumberRange::above(0))
                          .help("how often the ground truth is taken")
                          .default_value(30)),
      json(json_file(table, "every figure as one JSON object, per delay")),
      svg(table.path("--svg", "FILE")
              .help("draw precision and recall of subsets 1 and 2 against the delay to FILE")),
      min_precision(table.number("--min-precision", "P", cli::NumberRange::closed(0, 1))
                        .help("exit 4 when subset 2's precision at any delay is below P")),
      min_recall(table.number("--min-recall", "R", cli::NumberRange::closed(0, 1))
                     .help("exit 4 when subset 2's recall at any delay is below R")) {}

std::vector<const cli::OptionTable*> CommandLine::commands() const {
  return {&tracks.table, &flow.table, &detections.table, &masks.table,
          &poses.table,  &em.table,   &sweep.table,      &tof.table};
}

std::string manual(const CommandLine& command_line) {
  std::string page =
      "NAME\n    pteval - ptgraph's measuring stick: accuracy of tracks, flow counts, masks and "
      "poses\n\nSYNOPSIS\n";
  for (const auto* command : command_line.commands()) page += command->synopsis(4, cli::kPageWidth);
  page += "    pteval --help\n    pteval COMMAND --help\n";
  page += "\nDESCRIPTION\n" + cli::indented(kDescription, 4) + "\nCOMMANDS\n";
  for (const auto* command : command_line.commands())
    page += cli::command_entry(*command, 4) + "\n";
  page += "EXIT STATUS\n" + cli::exit_status_text(cli::exit_status::pteval::kManual, 4);
  return page;
}

std::string command_page(const cli::OptionTable& table) {
  return cli::command_page(table, cli::exit_status::pteval::kManual,
                           "pteval --help: every command");
}

}  // namespace ptg::pteval
