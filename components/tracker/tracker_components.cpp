// Contract of the multi-camera people tracker (seeds 003, 004), on the master. Not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

Contract people() {
  return Contract("tracker.people", "multi-camera constant-velocity Kalman tracker on the floor")
      .input("detections", "Detections", "from every detector, world frame")
      .output(
          "tracks", "Tracks",
          [](const Params& p, const InputRates&) {
            return Traffic{
                traffic::kHeaderBytes + 88.0 * static_cast<double>(p.integer("max_tracks")),
                p.number("rate_hz")};
          },
          "tracks at a fixed rate")
      .param("rate_hz", 30.0, "Hz", {1, 200}, "output rate")
      .param("gate_m", 1.0, "m", {0.1, 5}, "association gate")
      .param("max_tracks", std::int64_t{64}, "", {1, 1024}, "tracks kept at most")
      .param("association", std::string("hungarian"), {"hungarian", "greedy"},
             "global assignment, or seed 003's greedy method")
      .not_runnable("the tracker is not built yet (issue 6)");
}

}  // namespace

PTG_REGISTER_COMPONENT(people)

}  // namespace ptg::component
