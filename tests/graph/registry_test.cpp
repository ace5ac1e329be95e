// The component registry: every contract is coherent with the message catalog, and its traffic
// models give finite, non-negative figures with its defaults.
#include <gtest/gtest.h>

#include <cmath>

#include "components/api/registry.hpp"
#include "graph/model/message_kinds.hpp"

namespace ptg {
namespace {

using component::Contract;
using component::ParamKind;

TEST(Registry, HoldsEveryComponentTypeOfTheDesign) {
  const auto& r = component::builtin_registry();
  for (const char* type : {"sim.rgbd", "sim.tof", "sim.rgb", "sim.truth", "sim.detections",
                           "detector.ground_based", "detector.topview_heads", "detector.users",
                           "fusion.users", "tof.propagator", "marker.tag_detector", "marker.fusion",
                           "tracker.people", "counter.flow", "safety.distance"}) {
    EXPECT_NE(r.find(type), nullptr) << type;
  }
}

TEST(Registry, PortsUseCatalogTypesAndModelsGiveSaneFigures) {
  for (const auto& c : component::builtin_registry().contracts()) {
    SCOPED_TRACE(c.type());
    std::map<std::string, component::ParamValue> values;
    for (const auto& p : c.params()) {
      if (p.default_value) {
        values[p.name] = *p.default_value;
      } else {
        values[p.name] = p.kind == ParamKind::kString ? component::ParamValue(std::string("x"))
                                                      : component::ParamValue(1.0);
      }
      EXPECT_FALSE(p.doc.empty()) << p.name;
    }
    const component::Params params(values);
    component::InputTraffic rates;
    for (const auto& in : c.inputs()) {
      EXPECT_TRUE(graph::is_topic_message_type(in.message_type)) << in.name;
      rates[in.name] = component::Traffic{1000, 30};
    }
    for (const auto& out : c.outputs()) {
      EXPECT_TRUE(graph::is_topic_message_type(out.message_type)) << out.name;
      ASSERT_TRUE(out.traffic) << out.name << " has no traffic model";
      const auto t = out.traffic(params, rates);
      EXPECT_TRUE(std::isfinite(t.mbit_per_second()) && t.bytes_per_message > 0 &&
                  t.messages_per_second > 0)
          << out.name << ": " << t.bytes_per_message << " B x " << t.messages_per_second << "/s";
    }
  }
}

TEST(Contract, BuilderRefusesIncoherentDeclarations) {
  EXPECT_THROW(Contract("a", "doc").param("x", 1.0, "m", {0, 2}, "d").input("x", "Tracks", "d"),
               std::invalid_argument);
  EXPECT_THROW(Contract("a", "doc").param("mode", std::string("c"), {"a", "b"}, "d"),
               std::invalid_argument);
  component::Registry r;
  r.add(Contract("a", "doc"));
  EXPECT_THROW(r.add(Contract("a", "again")), std::invalid_argument);
}

TEST(Contract, KnownTrafficFigures) {
  const auto* cam = component::builtin_registry().find("sim.rgb");
  ASSERT_NE(cam, nullptr);
  // The camera's size and rate come from its scenario: marker_cam is an rgb_fullhd at 10 fps.
  const component::Params fullhd(
      {{"scenario", std::string(PTG_SOURCE_DIR) + "/configs/scenarios/demo.yaml"},
       {"camera", std::string("marker_cam")},
       {"frame_id", std::string()}});
  const auto t = cam->find_output("image")->traffic(fullhd, {});
  // 1920 x 1080 x 3 B is 6,220,800 B a frame (DESIGN section 2): 498 Mbit/s at 10 fps.
  EXPECT_NEAR(t.mbit_per_second(), (6220800.0 + component::traffic::kHeaderBytes) * 10 * 8e-6, 0.1);
}

}  // namespace
}  // namespace ptg
