// pteval: how good is it? Tracks against the truth (CLEAR MOT, IDF1, HOTA), flow counts against
// the real crossings, segmentation masks and poses against theirs, read from recordings; the EM
// estimate of the tracker's noise from recorded detections; the ToF propagator on a scenario.
// The commands live in tracks.cpp, poses.cpp and tof.cpp; this file is the manual and the
// dispatch.
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tools/pteval/common.hpp"

namespace {

using namespace ptg::pteval;  // NOLINT(google-build-using-namespace): the tool's own namespace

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
