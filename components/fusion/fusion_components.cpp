// Contract of the cross-camera user fusion (seed 001). Not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

Contract fusion_users() {
  return Contract("fusion.users",
                  "users of several cameras matched at 0.4 m, concatenated, voxel-filtered")
      .input("users", "HumanClouds", "per-camera user clouds, world frame")
      .output(
          "fused", "HumanClouds",
          [](const Params& p, const InputRates&) {
            return Traffic{
                traffic::kHeaderBytes + static_cast<double>(p.integer("max_people")) * 2000 * 12,
                p.number("rate_hz")};
          },
          "one cloud per person, about 2000 points each")
      .param("rate_hz", 10.0, "Hz", {1, 60}, "output rate")
      .param("max_people", std::int64_t{4}, "", {1, 16}, "people in the room, for sizing")
      .param("correspondence_m", 0.4, "m", {0.05, 2}, "centroids closer than this are one person")
      .param("voxel_m", 0.005, "m", {0.001, 0.1}, "voxel grid of the fused cloud")
      .not_runnable("the user fusion is not built yet (issue 7)");
}

}  // namespace

PTG_REGISTER_COMPONENT(fusion_users)

}  // namespace ptg::component
