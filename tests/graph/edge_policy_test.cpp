#include <gtest/gtest.h>

#include "graph/model/message_kinds.hpp"
#include "graph/runtime/edge_policy.hpp"

namespace ptg::runtime {
namespace {

using graph::default_qos;

TEST(EdgePolicy, QosFollowsTheMessageKind) {
  for (const auto& heavy : graph::default_forbidden_types()) {
    const auto q = default_qos(heavy);
    EXPECT_FALSE(q.reliable) << heavy;
    EXPECT_LE(q.depth, 2) << heavy;
  }
  EXPECT_TRUE(default_qos("Transforms").transient_local);
  EXPECT_TRUE(default_qos("CameraInfo").transient_local);
  const auto detections = default_qos("Detections");
  EXPECT_TRUE(detections.reliable);
  EXPECT_FALSE(detections.transient_local);
  EXPECT_FALSE(default_qos("Heartbeat").reliable);
  for (const auto& type : graph::topic_message_types()) {
    EXPECT_GE(default_qos(type).depth, 1) << type;
  }
}

TEST(EdgePolicy, BindingOverridesReplaceTheDefaults) {
  graph::Endpoint binding;
  binding.depth = 1;
  const auto q = qos_for("Detections", binding);
  EXPECT_EQ(q.depth, 1);
  EXPECT_TRUE(q.reliable) << "not overridden";
  binding.reliable = false;
  EXPECT_FALSE(qos_for("Detections", binding).reliable);
}

// 32 cameras' detections into one tracker: the tracker's queue holds one instant of all of them
// (ten each), unless its binding says otherwise.
TEST(EdgePolicy, AReaderOfManyWritersGetsTheDepthOncePerWriter) {
  graph::Endpoint binding;
  EXPECT_EQ(qos_for("Detections", binding, 32).depth, 320);
  EXPECT_EQ(qos_for("Detections", binding, 1).depth, 10);
  EXPECT_EQ(qos_for("Detections", binding, 0).depth, 10);
  EXPECT_EQ(qos_for("Tracks", binding).depth, 10);
  binding.depth = 5;
  EXPECT_EQ(qos_for("Detections", binding, 32).depth, 5);
}

TEST(EdgePolicy, TopicNamesCarryGraphAndHostLocalHost) {
  EXPECT_EQ(dds_topic_name("or_supervision", "detections"), "ptg/or_supervision/detections");
  EXPECT_EQ(dds_topic_name("or_supervision", "kinect1/points", "client1"),
            "ptg/or_supervision/client1/kinect1/points");
  EXPECT_NE(dds_topic_name("rig_a", "kinect1/points", "client1"),
            dds_topic_name("rig_b", "kinect1/points", "client1"));
  EXPECT_NE(dds_topic_name("rig", "kinect1/points", "client1"),
            dds_topic_name("rig", "kinect1/points", "client2"));
}

}  // namespace
}  // namespace ptg::runtime
