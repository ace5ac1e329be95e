// Contract of the human-robot safety distance monitor (seed 001). Not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

Contract distance() {
  return Contract("safety.distance", "closest human point to the robot: clear, warn or stop")
      .input("humans", "HumanClouds", "fused human clouds, world frame")
      .input("robot", "PoseWithCovariance", "robot pose")
      .output("status", "SafetyStatus", traffic::per_input_message(240, "humans"),
              "one status per human cloud")
      .param("warn_m", 0.4, "m", {0.05, 5}, "warning distance")
      .param("stop_m", 0.2, "m", {0.01, 5}, "stop distance")
      .not_runnable("the safety monitor is not built yet");
}

}  // namespace

PTG_REGISTER_COMPONENT(distance)

}  // namespace ptg::component
