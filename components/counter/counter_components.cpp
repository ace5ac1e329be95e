// Contract of the people-flow counter (seed 003). Not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

Contract flow() {
  return Contract("counter.flow", "entrances and exits between floor zones A and B (seed 003)")
      .input("tracks", "Tracks", "from tracker.people")
      .output("events", "FlowEvent", traffic::fixed(160, 1), "one message per crossing")
      .output("count", "FlowCount", traffic::at_param_rate(160, "rate_hz"), "running totals")
      .required_param("zones", ParamKind::kString, "", "zones file: polygons A and B on the floor")
      .param("rate_hz", 1.0, "Hz", {0.1, 100}, "rate of FlowCount")
      .not_runnable("the flow counter is not built yet (issue 6)");
}

}  // namespace

PTG_REGISTER_COMPONENT(flow)

}  // namespace ptg::component
