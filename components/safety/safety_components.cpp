// Contract of the human-robot safety distance monitor (seed 001). Not built yet.
#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "idl/fastdds/perception.h"

namespace ptg::component {
namespace {

struct DistanceParams {
  double warn_m = 0.4;
  double stop_m = 0.2;
};

const ParamTable<DistanceParams>& distance_params() {
  using P = DistanceParams;
  static const auto table = ParamTable<P>()
                                .param("warn_m", &P::warn_m, "m", {0.05, 5}, "warning distance")
                                .param("stop_m", &P::stop_m, "m", {0.01, 5}, "stop distance");
  return table;
}

constexpr In<msg::HumanClouds> kHumans{"humans"};
constexpr In<msg::PoseWithCovariance> kRobot{"robot"};
constexpr Out<msg::SafetyStatus> kStatus{"status"};

Contract distance() {
  return Contract("safety.distance", "closest human point to the robot: clear, warn or stop")
      .input(kHumans, "fused human clouds, world frame")
      .input(kRobot, "robot pose")
      .output(kStatus, traffic::per_input_message(240, std::string(kHumans.name)),
              "one status per human cloud")
      .params(distance_params())
      .not_runnable("the safety monitor is not built yet");
}

}  // namespace

PTG_REGISTER_COMPONENT(distance)

}  // namespace ptg::component
