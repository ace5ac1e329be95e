// The deterministic harness: ticks on the run's grid of graph time, messages delivered in
// emission order before the clock moves on, repeated runs alike, a failing component stopped and
// logged while the rest go on, stop() in the order data flows, injected and tapped topics.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "graph/harness/graph_harness.hpp"
#include "idl/fastdds/system.h"
#include "idl/msgs/header.hpp"
#include "tests/support/simulate.hpp"

namespace ptg::component {
namespace {

constexpr In<msg::Probe> kIn{"in"};
constexpr Out<msg::Probe> kOut{"out"};

// Forwards probes; throws on the probe whose index is `fail_at` (never when negative).
class Faulty final : public Component {
 public:
  explicit Faulty(Setup& setup) : fail_at_(setup.params().integer("fail_at")) {
    setup.on(kIn, [this](const msg::Probe& p, Context& ctx) {
      if (static_cast<std::int64_t>(p.index()) == fail_at_) throw std::runtime_error("probe 3");
      ctx.emit(kOut, p);
    });
  }

 private:
  std::int64_t fail_at_;
};

// Keeps the probes it reads and sends them all at stop().
class Batcher final : public Component {
 public:
  explicit Batcher(Setup& setup) {
    setup.on(kIn, [this](const msg::Probe& p, Context&) { held_.push_back(p); });
  }
  void stop(Context& ctx) override {
    for (auto& p : held_) ctx.emit(kOut, std::move(p));
  }

 private:
  std::vector<msg::Probe> held_;
};

// Emits on a port its contract does not declare (a string port, misspelt).
class Misspelt final : public Component {
 public:
  explicit Misspelt(Setup& setup) {
    setup.on(kIn, [](const msg::Probe& p, Context& ctx) { ctx.emit("outt", p); });
  }
};

Contract misspelt() {
  return Contract("test.misspelt", "emits on a port it does not declare")
      .input(kIn, "probes")
      .output(kOut, traffic::per_input_message(100, "in"), "never sent")
      .implementation<Misspelt>();
}

Contract faulty() {
  return Contract("test.faulty", "forwards probes, throws on one")
      .input(kIn, "probes")
      .output(kOut, traffic::per_input_message(100, "in"), "the same probes")
      .param("fail_at", std::int64_t{-1}, "", {-1, 1e9}, "index of the probe it throws on")
      .implementation<Faulty>();
}

Contract batcher() {
  return Contract("test.batcher", "sends at stop what it read")
      .input(kIn, "probes")
      .output(kOut, traffic::fixed(100, 1), "the probes, at stop")
      .implementation<Batcher>();
}

}  // namespace
PTG_REGISTER_COMPONENT(faulty)
PTG_REGISTER_COMPONENT(misspelt)
PTG_REGISTER_COMPONENT(batcher)
}  // namespace ptg::component

namespace ptg {
namespace {

namespace fs = std::filesystem;

class Harness : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_harness_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  graph::ResolvedGraph load(const std::string& components) {
    const auto file = dir_ / "graph.yaml";
    std::ofstream(file) << "graph: harness_test\nhosts: [a, b]\ncomponents:\n" << components;
    auto graph = testing::checked_graph(file);
    if (!graph) throw std::runtime_error("the test's graph does not check");
    return *graph;
  }

  fs::path dir_;
};

constexpr const char* kSourceToRelay =
    "  src: { type: util.probe_source, host: a, params: { rate_hz: 100 }, outputs: { probes: raw "
    "} }\n"
    "  relay: { type: util.relay, host: b, inputs: { in: raw }, outputs: { out: relayed } }\n";

std::vector<std::pair<std::uint64_t, std::int64_t>> index_and_stamp(
    const std::vector<component::Shared<msg::Probe>>& probes) {
  std::vector<std::pair<std::uint64_t, std::int64_t>> out;
  for (const auto& p : probes) out.emplace_back(p->index(), p->header().stamp_ns());
  return out;
}

TEST_F(Harness, TicksOnTheRunsGridAndDeliversEveryMessageInOrder) {
  harness::GraphHarness h(load(kSourceToRelay));
  h.tap("raw");
  h.tap("relayed");
  h.start();
  h.run_for(std::chrono::seconds(1));
  EXPECT_EQ(h.now_ns(), h.origin_ns() + 1'000'000'000);
  const auto relayed = h.tapped<msg::Probe>("relayed");
  ASSERT_EQ(relayed.size(), 100U);
  for (std::size_t k = 0; k < relayed.size(); ++k) {
    EXPECT_EQ(relayed[k]->index(), k);
    EXPECT_EQ(relayed[k]->header().stamp_ns(),
              h.origin_ns() + static_cast<std::int64_t>(k + 1) * 10'000'000);
    EXPECT_EQ(relayed[k]->sent_ns(), relayed[k]->header().stamp_ns()) << "the clock is the tick's";
  }
  EXPECT_EQ(index_and_stamp(h.tapped<msg::Probe>("raw")), index_and_stamp(relayed));
  EXPECT_EQ(h.emitted("src", "probes"), 100U);
  EXPECT_EQ(h.emitted("relay", "out"), 100U);
}

TEST_F(Harness, RunsRepeatExactly) {
  const auto graph = load(kSourceToRelay);
  const auto run = [&] {
    harness::GraphHarness h(graph);
    h.tap("relayed");
    h.start();
    h.run_for(std::chrono::milliseconds(730));
    return index_and_stamp(h.tapped<msg::Probe>("relayed"));
  };
  const auto first = run();
  EXPECT_EQ(first.size(), 73U);
  EXPECT_EQ(run(), first);
}

TEST_F(Harness, AHostStartedLaterTicksOnTheSameGrid) {
  harness::Options options;
  options.start_ns = options.origin_ns + 15'000'000;
  harness::GraphHarness h(load(kSourceToRelay), options);
  h.tap("raw");
  h.start();
  h.run_for(std::chrono::milliseconds(30));
  const auto raw = h.tapped<msg::Probe>("raw");
  ASSERT_EQ(raw.size(), 3U);  // at 20, 30 and 40 ms: not 15 + 10 k
  EXPECT_EQ(raw.front()->header().stamp_ns(), options.origin_ns + 20'000'000);
  EXPECT_EQ(raw.back()->header().stamp_ns(), options.origin_ns + 40'000'000);
}

TEST_F(Harness, OnlyTheChosenHostsRun) {
  harness::Options options;
  options.hosts = {"b"};
  harness::GraphHarness h(load(kSourceToRelay), options);
  h.tap("raw");
  h.tap("relayed");
  h.start();
  h.run_for(std::chrono::seconds(1));
  EXPECT_TRUE(h.tapped<msg::Probe>("relayed").empty()) << "the source is on host a";
  msg::Probe p;
  p.index(7);
  h.inject("raw", p);
  const auto relayed = h.tapped<msg::Probe>("relayed");
  ASSERT_EQ(relayed.size(), 1U);
  EXPECT_EQ(relayed.front()->index(), 7U);
  const auto raw = h.tapped<msg::Probe>("raw");
  ASSERT_EQ(raw.size(), 1U);
  EXPECT_EQ(relayed.front().get(), raw.front().get()) << "relayed without a copy";
  EXPECT_THROW(h.emitted("src", "probes"), harness::HarnessError);
}

TEST_F(Harness, AFailingComponentStopsAloneAndIsLoggedAsTheRuntimeLogsIt) {
  harness::GraphHarness h(
      load(std::string(kSourceToRelay) +
           "  faulty: { type: test.faulty, host: b, params: { fail_at: 3 }, inputs: { in: raw }, "
           "outputs: { out: survived } }\n"));
  h.tap("survived");
  h.tap("relayed");
  h.start();
  h.run_for(std::chrono::milliseconds(100));
  EXPECT_EQ(h.tapped<msg::Probe>("survived").size(), 3U);
  EXPECT_EQ(h.tapped<msg::Probe>("relayed").size(), 10U) << "the relay beside it goes on";
  EXPECT_FALSE(h.running("faulty"));
  EXPECT_TRUE(h.running("relay"));
  EXPECT_NE(h.log().find("component faulty (test.faulty) failed: probe 3; it stays stopped "
                         "(restart: never)"),
            std::string::npos)
      << h.log();
  h.stop();
  EXPECT_NE(h.log().find("6 message(s) reached a component that was not running"),
            std::string::npos)
      << h.log();
}

TEST_F(Harness, APortTheContractDoesNotDeclareStopsTheComponentNamingIt) {
  harness::GraphHarness h(load(
      std::string(kSourceToRelay) +
      "  misspelt: { type: test.misspelt, host: b, inputs: { in: raw }, outputs: { out: o } }\n"));
  h.start();
  h.run_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(h.running("misspelt"));
  EXPECT_NE(h.log().find("component misspelt (test.misspelt) failed: component misspelt "
                         "(test.misspelt) has no output port 'outt'"),
            std::string::npos)
      << h.log();
}

TEST_F(Harness, StopRunsWritersBeforeTheirReaders) {
  // The batcher is listed after the relay that reads it: stopped first anyway, its batch still
  // reaches the relay.
  harness::GraphHarness h(load(
      "  src: { type: util.probe_source, host: a, params: { rate_hz: 100 }, outputs: { probes: "
      "raw } }\n"
      "  relay: { type: util.relay, host: b, inputs: { in: batch }, outputs: { out: relayed } }\n"
      "  batcher: { type: test.batcher, host: a, inputs: { in: raw }, outputs: { out: batch } "
      "}\n"));
  h.tap("relayed");
  h.start();
  h.run_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(h.tapped<msg::Probe>("relayed").empty());
  h.stop();
  EXPECT_EQ(h.tapped<msg::Probe>("relayed").size(), 5U);
  EXPECT_FALSE(h.running("relay"));
}

TEST_F(Harness, WrongTopicsHostsAndOrderAreRefused) {
  const auto graph = load(kSourceToRelay);
  harness::Options options;
  options.hosts = {"c"};
  EXPECT_THROW(harness::GraphHarness(graph, options), harness::HarnessError);
  harness::GraphHarness h(graph);
  EXPECT_THROW(h.tap("nowhere"), harness::HarnessError);
  EXPECT_THROW(h.run_for(std::chrono::seconds(1)), harness::HarnessError) << "before start()";
  h.tap("raw");
  h.start();
  EXPECT_THROW(h.tapped<msg::Heartbeat>("raw"), harness::HarnessError) << "another type";
  h.stop();
  EXPECT_THROW(h.inject("raw", msg::Probe()), harness::HarnessError) << "after stop()";
}

}  // namespace
}  // namespace ptg
