// The exit statuses of ptgraph, pteval, ptsim and ptfloor: one named constant per meaning, and
// the words each program's manual prints under EXIT STATUS. 0 and 1 mean the same in every
// program. 2, 3 and 4 mean what each program says (ptgraph's 2 is an invalid graph, ptfloor's 2
// is no floor found), so their names live in the program's own namespace. The numbers are the
// programs' interface: scripts, the tests and tools/ compare them, so they never change.
#pragma once

#include <array>
#include <string_view>

namespace ptg::cli::exit_status {

// Every program: the command did what was asked.
inline constexpr int kSuccess = 0;
// Every program: the command line is wrong (unknown command or option, malformed or missing
// value, missing operand or required option, a FILE operand that does not exist).
inline constexpr int kUsage = 1;

// One entry of a manual's EXIT STATUS section.
struct Meaning {
  int status;
  std::string_view text;
};

namespace ptgraph {
// selfcheck: an echo did not come back, or came back wrong or from the same process.
inline constexpr int kSelfCheckFailed = 1;
// Any command: an error nothing more specific covers (printed as "ptgraph: WHAT").
inline constexpr int kUnexpectedError = 1;
// validate, plan, dot, run, status: the graph, or the --inventory, is invalid (errors on stderr).
inline constexpr int kInvalidGraph = 2;
// run: a component of the hosts to start is not runnable in this build (named on stderr).
inline constexpr int kNotRunnable = 2;
// run: a host could not start, a component ended failed, or a --local host failed.
inline constexpr int kRunFailed = 3;
// status: a host of the graph sent no status.
inline constexpr int kHostSilent = 3;
// deploy: a playbook failed on a host (Ansible's output names the host and the task).
inline constexpr int kDeployFailed = 3;
// preflight: a check failed (its row says FAIL and why).
inline constexpr int kPreflightFailed = 3;
// components --readme --check: a README's contract table differs from its contract.
inline constexpr int kReadmeDiffers = 2;
// spy: nobody writes the topic asked for, it is a heavy type of another machine, or its type
// is not in the catalog (the reason on stderr).
inline constexpr int kSpyRefused = 2;
// spy check: something runs degraded (3) or broken (4); spy echo --timeout: no sample came (3).
inline constexpr int kRigDegraded = 3;
inline constexpr int kRigBroken = 4;

inline constexpr std::array<Meaning, 5> kManual{{
    {kSuccess, "success; for validate and plan: the graph is valid (warnings allowed)"},
    {kUsage,
     "usage error (unknown option, malformed or missing value, missing or unreadable FILE), a "
     "failed self-check, or an unexpected error (said on stderr)"},
    {kInvalidGraph,
     "the graph (or the --inventory) is invalid: the errors are on stderr; for run also: a "
     "component of the hosts to start is not runnable in this build (named on stderr); for "
     "components --readme --check: a README's table differs from its contract; spy: nobody "
     "writes the topic, it is a heavy type of another machine, or its type is not in the "
     "catalog"},
    {kRunFailed,
     "run: a host could not start (the reason on stderr), a component ended failed (could not "
     "start, or failed past its restarts; named on stderr), or a --local host failed; status: a "
     "host of the graph sent no status; spy check: the rig is degraded; spy echo: --timeout "
     "passed without a sample; deploy: a playbook failed on a host (Ansible's output names "
     "the host and the task); preflight: a check failed"},
    {kRigBroken,
     "spy check: the rig is broken (a host silent or lost, a component missing or "
     "failed, a heavy type on the LAN)"},
}};
}  // namespace ptgraph

namespace pteval {
// A file, recording or scenario could not be read, or lacks what the command needs.
inline constexpr int kUnusableInput = 2;
// A --json or --svg or -o file could not be written.
inline constexpr int kWriteFailed = 2;
// A --min-... or --max-... goal was not met.
inline constexpr int kGoalMissed = 4;

inline constexpr std::array<Meaning, 4> kManual{{
    {kSuccess, "done"},
    {kUsage, "usage error"},
    {kUnusableInput,
     "a file, recording or scenario could not be read or lacks what is needed, or an output file "
     "could not be written"},
    {kGoalMissed, "a --min-... or --max-... goal was not met"},
}};
}  // namespace pteval

namespace ptsim {
// The scenario is invalid, or has no camera of the name asked for.
inline constexpr int kInvalidScenario = 2;
// report: the recording cannot be read.
inline constexpr int kUnreadableRecording = 2;
// An output file could not be written.
inline constexpr int kWriteFailed = 3;

inline constexpr std::array<Meaning, 4> kManual{{
    {kSuccess, "done"},
    {kUsage, "usage error"},
    {kInvalidScenario,
     "the scenario is invalid (or has no such camera), or the recording cannot "
     "be read"},
    {kWriteFailed, "a file could not be written"},
}};
}  // namespace ptsim

namespace ptfloor {
// No plane qualifies as the floor, or --pick names no candidate.
inline constexpr int kNoFloor = 2;
// The cloud cannot be read.
inline constexpr int kCannotRead = 3;
// -o or --calibration cannot be written (the calibration file is then left as it was).
inline constexpr int kCannotWrite = 3;

inline constexpr std::array<Meaning, 4> kManual{{
    {kSuccess, "a floor was chosen"},
    {kUsage, "usage error"},
    {kNoFloor, "no plane qualifies as the floor (or --pick is out of range)"},
    {kCannotRead, "the file cannot be read or written"},
}};
}  // namespace ptfloor

}  // namespace ptg::cli::exit_status
