// graph::host_bindings: what each host creates for each topic, read off the plan: in-process
// readers and writers, a DDS reader for writers elsewhere, a DDS writer for readers elsewhere,
// a heavy type's DDS endpoint on this host only, frames.topics followed by every host.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/plan/planner.hpp"

namespace ptg::graph {
namespace {

namespace fs = std::filesystem;

const TopicBinding* find(const std::vector<TopicBinding>& bindings, const std::string& topic) {
  for (const auto& b : bindings) {
    if (b.topic == topic) return &b;
  }
  return nullptr;
}

class HostBindings : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto dir = fs::temp_directory_path() / ("ptg_bindings_" + std::to_string(getpid()));
    fs::create_directories(dir);
    file_ = dir / "graph.yaml";
    // Host cam: a FullHD camera (forbidden across hosts, also read outside the graph) and its
    // checker, a relay of probes; host master: the probes' reader and the robot's frames on
    // tf; host idle: only the probe source.
    std::ofstream(file_)
        << "graph: bindings\nhosts: [master, cam, idle]\n"
           "lan: { forbid: [ImageRgb8FullHd] }\n"
           "frames: { topics: [tf] }\n"
           "components:\n"
           "  src: { type: util.probe_source, host: idle, outputs: { probes: raw } }\n"
           "  relay: { type: util.relay, host: cam, inputs: { in: raw }, outputs: { out: relayed "
           "} }\n"
           "  sink: { type: util.probe_sink, host: master, inputs: { probes: relayed } }\n"
           "  images: { type: util.image_source, host: cam, outputs: { image: { topic: hd, "
           "external: true } } }\n"
           "  check: { type: util.image_check, host: cam, inputs: { image: hd }, outputs: { "
           "frames: checked } }\n"
           "  images2: { type: util.image_source, host: cam, outputs: { image: hd2 } }\n"
           "  check2: { type: util.image_check, host: cam, inputs: { image: hd2 } }\n"
           "  truth: { type: sim.truth, host: master, params: { scenario: "
        << PTG_SOURCE_DIR << "/configs/scenarios/demo.yaml }, outputs: { robot_frames: tf } }\n";
    checked_ = check_graph_file(file_, component::builtin_registry());
    ASSERT_FALSE(checked_.diagnostics.has_errors()) << checked_.diagnostics.format();
  }
  void TearDown() override { fs::remove_all(file_.parent_path()); }

  fs::path file_;
  CheckedGraph checked_;
};

TEST_F(HostBindings, EachHostBindsWhatItWritesAndReadsAsThePlanPlacesIt) {
  const auto cam = host_bindings(checked_.graph, checked_.plan, "cam");
  const auto* raw = find(cam, "raw");
  ASSERT_NE(raw, nullptr);
  EXPECT_TRUE(raw->writers.empty());
  ASSERT_EQ(raw->readers.size(), 1U);
  EXPECT_EQ(raw->dds_reader, DdsReach::kLan) << "its writer is on idle";
  EXPECT_EQ(raw->dds_writer, DdsReach::kNone);
  EXPECT_EQ(raw->other_writer_hosts, std::vector<std::string>{"idle"});

  const auto* relayed = find(cam, "relayed");
  ASSERT_NE(relayed, nullptr);
  EXPECT_EQ(relayed->dds_writer, DdsReach::kLan) << "its reader is on master";
  EXPECT_EQ(relayed->dds_reader, DdsReach::kNone);
  EXPECT_EQ(relayed->other_reader_hosts, std::vector<std::string>{"master"});

  // Nobody elsewhere reads the checked frames, a small type: a LAN writer that writes only
  // while a spy is matched; the relayed probes have a reader on master, the images are heavy.
  const auto* checked = find(cam, "checked");
  ASSERT_NE(checked, nullptr);
  EXPECT_EQ(checked->dds_reader, DdsReach::kNone);
  EXPECT_EQ(checked->dds_writer, DdsReach::kLan);
  EXPECT_TRUE(checked->observable);
  EXPECT_FALSE(relayed->observable);
  EXPECT_FALSE(find(cam, "hd")->observable) << "external: it has a host-local writer anyway";

  // tf: written on master, followed by every host's transform buffer.
  const auto* tf = find(cam, "tf");
  ASSERT_NE(tf, nullptr);
  EXPECT_TRUE(tf->feeds_transforms);
  EXPECT_TRUE(tf->writers.empty() && tf->readers.empty());
  EXPECT_EQ(tf->dds_reader, DdsReach::kLan);

  const auto master = host_bindings(checked_.graph, checked_.plan, "master");
  const auto* tf_master = find(master, "tf");
  ASSERT_NE(tf_master, nullptr);
  EXPECT_EQ(tf_master->dds_writer, DdsReach::kLan) << "cam and idle follow it";
  EXPECT_EQ(tf_master->dds_reader, DdsReach::kNone);
  EXPECT_EQ(find(master, "hd"), nullptr) << "master neither writes nor reads the images";
}

TEST_F(HostBindings, AHeavyTopicReadOnlyWhereItIsWrittenHasAnObservableHostOnlyWriter) {
  const auto cam = host_bindings(checked_.graph, checked_.plan, "cam");
  const auto* hd2 = find(cam, "hd2");
  ASSERT_NE(hd2, nullptr);
  EXPECT_EQ(hd2->dds_writer, DdsReach::kThisHost) << "for spy snapshot on cam, never the LAN";
  EXPECT_TRUE(hd2->observable);
  EXPECT_EQ(hd2->dds_reader, DdsReach::kNone) << "its reader is in the process";
}

TEST_F(HostBindings, AnExternalHeavyTopicGetsADdsEndpointOnItsHostOnly) {
  const auto cam = host_bindings(checked_.graph, checked_.plan, "cam");
  const auto* hd = find(cam, "hd");
  ASSERT_NE(hd, nullptr);
  ASSERT_EQ(hd->writers.size(), 1U);
  ASSERT_EQ(hd->readers.size(), 1U);
  EXPECT_EQ(hd->dds_writer, DdsReach::kThisHost) << "programs outside the graph on cam";
  EXPECT_EQ(hd->dds_reader, DdsReach::kThisHost);
}

TEST_F(HostBindings, AHostWithNothingOnATopicDoesNotBindIt) {
  const auto idle = host_bindings(checked_.graph, checked_.plan, "idle");
  EXPECT_EQ(find(idle, "relayed"), nullptr);
  EXPECT_EQ(find(idle, "hd"), nullptr);
  ASSERT_NE(find(idle, "raw"), nullptr);
  EXPECT_EQ(find(idle, "raw")->dds_writer, DdsReach::kLan);
}

}  // namespace
}  // namespace ptg::graph
