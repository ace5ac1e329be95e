// Runs the components of a checked graph deterministically: one thread, a manual clock, topics
// in memory, no DDS. What component tests drive: the same contracts, Setup, Context, transforms
// and port checks as `ptgraph run`, so an adapter behaves as it does on a rig, and the same
// inputs give the same outputs on any machine, however loaded.
//
//   auto checked = graph::check_graph_file("tracker.yaml", component::builtin_registry());
//   harness::GraphHarness h(checked.graph);
//   h.tap("tracks");
//   h.start();
//   h.run_for(std::chrono::seconds(3));   // 3 s of graph time, as fast as the machine goes
//   h.stop();                              // every stop(): sinks flush, trackers emit the rest
//   auto tracks = h.tapped<msg::Tracks>("tracks");
//
// Order of events: timers fire in graph-time order (ties: the graph's component order, then
// each component's timer order), each at its own instant on the run's grid as in the runtime;
// a message emitted during a callback reaches every reader after that callback returns, in
// emission order, before the clock moves on. Nothing is dropped: queues have no depth limit
// and no thread can fall behind (the runtime's drop-oldest ports and tick skipping are tested
// with the runtime itself). A component that throws is stopped and logged as the runtime
// logs it; the harness does not restart it. Its stop() runs components in the order data
// flows (writers before their readers, feedback edges aside), so what a stop() emits still
// reaches the readers.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeindex>
#include <vector>

#include "components/api/component.hpp"
#include "graph/model/resolved_graph.hpp"

namespace ptg::harness {

using component::Shared;
using component::SharedAny;
using component::TimeNs;

struct Options {
  // The hosts whose components run; empty: every host's.
  std::vector<std::string> hosts;
  // The run's origin (graph time at start); a fixed instant so that runs repeat exactly.
  TimeNs origin_ns = 1'800'000'000'000'000'000;
  // The clock at start; nullopt: the origin. Later than the origin starts the run in the
  // scenario's past, as a host started after the others of its run.
  std::optional<TimeNs> start_ns;
  // Each log line as it is written, besides log() (e.g. to stderr while debugging a test).
  std::function<void(const std::string& line)> echo;
};

class HarnessError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class GraphHarness {
 public:
  explicit GraphHarness(const graph::ResolvedGraph& graph, Options options = {});
  ~GraphHarness();  // stops
  GraphHarness(const GraphHarness&) = delete;
  GraphHarness& operator=(const GraphHarness&) = delete;

  // Builds every component through its contract's factory, as `ptgraph run` does; a failure to
  // build is logged, and that component stays stopped. Idempotent.
  void build();
  // Builds (when not yet built), then calls each start().
  void start();
  // Fires every timer due up to `until_ns` and delivers what they emit; the clock then reads
  // `until_ns`.
  void run_until(TimeNs until_ns);
  void run_for(std::chrono::nanoseconds span) { run_until(now_ns() + span.count()); }
  // Runs until `done` holds (checked after each timer) or `limit` of graph time has passed.
  // Returns whether `done` held.
  bool run_until(const std::function<bool()>& done, std::chrono::nanoseconds limit);
  // Each component's stop(), in the order data flows. Idempotent.
  void stop();

  TimeNs now_ns() const;
  TimeNs origin_ns() const;
  // Every line logged so far, '\n' after each: "+SECONDS HOST: NAME: TEXT".
  const std::string& log() const;
  // Whether the component is built (and has not failed since).
  bool built(std::string_view component) const;
  // Whether the component is started and has not failed or stopped.
  bool running(std::string_view component) const;
  // Messages sent on each of its output ports so far.
  std::uint64_t emitted(std::string_view component, std::string_view port) const;

  // Keeps every message written on `topic` from now on (by the graph's writers or inject()).
  void tap(const std::string& topic);
  template <msgs::TopicMessage T>
  std::vector<Shared<T>> tapped(const std::string& topic) const {
    std::vector<Shared<T>> out;
    for (const auto& m : tapped_erased(topic, component::port_type_name<T>())) {
      out.push_back(std::static_pointer_cast<const T>(m));
    }
    return out;
  }
  // Delivers a message on `topic` as a writer outside the graph would, now.
  template <msgs::TopicMessage T>
  void inject(const std::string& topic, T message) {
    inject_erased(topic, component::port_type_name<T>(),
                  std::make_shared<const T>(std::move(message)));
  }

  struct Impl;

 private:
  std::vector<SharedAny> tapped_erased(const std::string& topic, std::string_view type) const;
  void inject_erased(const std::string& topic, std::string_view type, const SharedAny& message);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptg::harness
