// Contract of the ToF propagator (seed 000), which runs on the ToF camera's host. Not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

Contract propagator() {
  return Contract("tof.propagator",
                  "human segmentation at ToF speed, propagated from late ground truth (seed 000)")
      .input("frame", "ToFFrame", "ToF frames, up to 160 fps")
      .input("ground_truth", "HumanClouds", "human clouds 1 to 10 s late")
      // One per ToF frame: 160x120 mask + probabilities + a quarter of the points selected.
      .output("segmentation", "HumanSegmentation",
              traffic::per_input_message(
                  traffic::kHeaderBytes + 160.0 * 120.0 * 2 + 160.0 * 120.0 / 4 * 12, "frame"),
              "human mask and points for every ToF frame")
      .param("max_delay_s", 10.0, "s", {0.1, 30}, "ring buffer length")
      .param("flow", std::string("tvl1"), {"tvl1", "farneback", "dis"}, "optical flow method")
      .param("distance_m", 0.05, "m", {0.005, 0.5}, "ground-truth correspondence threshold")
      .not_runnable("the ToF propagator is not built yet (issue 8)");
}

}  // namespace

PTG_REGISTER_COMPONENT(propagator)

}  // namespace ptg::component
