#include "graph/harness/graph_harness.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <map>
#include <set>

#include "graph/runtime/component_slot.hpp"
#include "graph/runtime/transform_buffer.hpp"

namespace ptg::harness {

namespace {

enum class State { kNew, kBuilt, kRunning, kFailed, kStopped };

struct Timer {
  std::size_t node = 0;
  std::int64_t period_ns = 0;
  std::int64_t next_ns = 0;
  component::TickHandler tick;
};

}  // namespace

struct GraphHarness::Impl {
  class NodeContext;

  struct Node {
    const graph::ResolvedComponent* def = nullptr;
    std::unique_ptr<NodeContext> context;
    std::unique_ptr<component::Component> instance;
    std::map<std::string, component::ErasedHandler, std::less<>> handlers;
    std::map<std::string, std::string, std::less<>> output_topics;  // port -> topic
    std::map<std::string, std::uint64_t, std::less<>> emitted;
    State state = State::kNew;
  };

  struct Reader {
    std::size_t node = 0;
    std::string port;
  };

  struct Delivery {
    std::size_t node = 0;
    const std::string* port = nullptr;
    SharedAny message;
  };

  class NodeContext final : public runtime::SlotContext {
   public:
    NodeContext(Impl& harness, std::size_t node)
        : SlotContext(harness.graph, *harness.nodes[node].def, harness.transforms,
                      [&harness](const std::string& line) { harness.log(line); }),
          harness_(harness),
          node_(node) {}
    TimeNs now_ns() const override { return harness_.now; }

   protected:
    void publish(std::string_view port, const SharedAny& message) override {
      auto& n = harness_.nodes[node_];
      const auto it = n.output_topics.find(port);
      if (it == n.output_topics.end()) return;  // not bound in this graph: nobody reads it
      ++n.emitted[it->first];
      harness_.publish(it->second, message);
    }

   private:
    Impl& harness_;
    std::size_t node_;
  };

  Impl(const graph::ResolvedGraph& g, Options o)
      : graph(g), options(std::move(o)), now(options.start_ns.value_or(options.origin_ns)) {
    for (const auto& host : options.hosts) {
      if (std::find(graph.hosts.begin(), graph.hosts.end(), host) == graph.hosts.end()) {
        throw HarnessError("host '" + host + "' is not one of the graph's hosts");
      }
    }
    const auto included = [&](const graph::ResolvedComponent& c) {
      return options.hosts.empty() ||
             std::find(options.hosts.begin(), options.hosts.end(), c.host) != options.hosts.end();
    };
    std::map<std::size_t, std::size_t> node_of;  // graph component index -> node
    for (std::size_t i = 0; i < graph.components.size(); ++i) {
      const auto& c = graph.components[i];
      if (!included(c)) continue;
      if (c.contract == nullptr) throw HarnessError("component " + c.name + ": unknown type");
      if (!c.contract->runnable()) {
        throw HarnessError("cannot run components." + c.name + " (" + c.type +
                           "): " + c.contract->not_runnable_reason());
      }
      node_of[i] = nodes.size();
      nodes.emplace_back().def = &c;
    }
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      nodes[n].context = std::make_unique<NodeContext>(*this, n);
    }
    for (const auto& [name, topic] : graph.topics) {
      for (const auto& w : topic.writers) {
        if (const auto it = node_of.find(w.component); it != node_of.end()) {
          nodes[it->second].output_topics[w.port] = name;
        }
      }
      for (const auto& r : topic.readers) {
        if (const auto it = node_of.find(r.component); it != node_of.end()) {
          readers[name].push_back({it->second, r.port});
        }
      }
    }
    frames_topics.insert(graph.transform_topics.begin(), graph.transform_topics.end());
    runtime::set_static_transforms(transforms, graph);
    order_by_data_flow(node_of);
  }

  // Writers before their readers (Kahn's order over non-feedback edges); what a cycle leaves
  // goes last, in the graph's order.
  void order_by_data_flow(const std::map<std::size_t, std::size_t>& node_of) {
    std::vector<std::set<std::size_t>> after(nodes.size());
    std::vector<std::size_t> waiting_on(nodes.size(), 0);
    for (const auto& [name, topic] : graph.topics) {
      for (const auto& w : topic.writers) {
        const auto wi = node_of.find(w.component);
        if (wi == node_of.end()) continue;
        for (const auto& r : topic.readers) {
          const auto ri = node_of.find(r.component);
          if (r.feedback || ri == node_of.end() || ri->second == wi->second) continue;
          if (after[wi->second].insert(ri->second).second) ++waiting_on[ri->second];
        }
      }
    }
    std::vector<bool> placed(nodes.size(), false);
    for (bool progress = true; progress;) {
      progress = false;
      for (std::size_t n = 0; n < nodes.size(); ++n) {
        if (placed[n] || waiting_on[n] != 0) continue;
        placed[n] = true;
        progress = true;
        flow_order.push_back(n);
        for (const auto r : after[n]) --waiting_on[r];
      }
    }
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      if (!placed[n]) flow_order.push_back(n);
    }
  }

  void log(const std::string& text) {
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "+%.3f ",
                  static_cast<double>(now - options.origin_ns) / 1e9);
    const std::string host = options.hosts.size() == 1 ? options.hosts.front() : "harness";
    const std::string line = stamp + host + ": " + text;
    if (options.echo) options.echo(line);
    lines += line + "\n";
  }

  void publish(const std::string& topic, const SharedAny& message) {
    if (const auto tap = taps.find(topic); tap != taps.end()) tap->second.push_back(message);
    if (frames_topics.contains(topic)) {
      runtime::add_transforms(transforms, graph.topics.at(topic).type, message,
                              [this](const std::string& refusal) {
                                if (transform_refusals++ == 0) {
                                  log(refusal + " (further refusals are counted)");
                                }
                              });
    }
    const auto it = readers.find(topic);
    if (it == readers.end()) return;
    for (const auto& r : it->second) pending.push_back({r.node, &r.port, message});
  }

  // Runs a callback, stopping the component when it throws.
  template <class F>
  void guarded(std::size_t n, F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      fail(n, e.what());
    } catch (...) {
      fail(n, "unknown exception");
    }
  }

  void fail(std::size_t n, const std::string& what) {
    nodes[n].state = State::kFailed;
    log(runtime::failure_text(*nodes[n].def, what, false));
  }

  void drain() {
    while (!pending.empty()) {
      const Delivery d = std::move(pending.front());
      pending.pop_front();
      auto& node = nodes[d.node];
      if (node.state != State::kRunning) {
        ++discarded;
        continue;
      }
      const auto h = node.handlers.find(*d.port);
      if (h == node.handlers.end()) continue;
      guarded(d.node, [&] { h->second(d.message, *node.context); });
    }
  }

  void build() {
    if (was_built) return;
    was_built = true;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      auto& node = nodes[n];
      std::vector<std::string> connected;
      const auto index = static_cast<std::size_t>(node.def - graph.components.data());
      for (const auto& [name, topic] : graph.topics) {
        for (const auto& r : topic.readers) {
          if (r.component == index) connected.push_back(r.port);
        }
      }
      try {
        auto built = runtime::build_component(graph, *node.def, options.origin_ns, connected);
        node.instance = std::move(built.instance);
        node.handlers = std::move(built.handlers);
        for (auto& t : built.timers) {
          timers.push_back({n, t.period_ns,
                            runtime::first_tick_after(now, options.origin_ns, t.period_ns),
                            std::move(t.tick)});
        }
        node.state = State::kBuilt;
      } catch (const std::exception& e) {
        fail(n, std::string("cannot start: ") + e.what());
      }
    }
  }

  void start() {
    if (started) return;
    if (stopped) throw HarnessError("start after stop()");
    build();
    started = true;
    for (auto& node : nodes) {
      if (node.state == State::kBuilt) node.state = State::kRunning;
    }
    log("started " + std::to_string(nodes.size()) + " component(s) on a manual clock");
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      auto& node = nodes[n];
      if (node.state != State::kRunning) continue;
      guarded(n, [&] { node.instance->start(*node.context); });
      if (node.state != State::kRunning) continue;
      drain();
    }
  }

  // The next due timer of a running component, no later than `until`; nullptr when none.
  Timer* next_timer(TimeNs until) {
    Timer* best = nullptr;
    for (auto& t : timers) {
      if (t.next_ns > until || nodes[t.node].state != State::kRunning) continue;
      if (best == nullptr || t.next_ns < best->next_ns) best = &t;
    }
    return best;
  }

  bool run(TimeNs until, const std::function<bool()>& done) {
    if (!started) throw HarnessError("run before start()");
    if (stopped) throw HarnessError("run after stop()");
    while (Timer* t = next_timer(until)) {
      now = std::max(now, t->next_ns);
      const TimeNs at = t->next_ns;
      t->next_ns += t->period_ns;
      const std::size_t n = t->node;
      guarded(n, [&] { t->tick(at, *nodes[n].context); });
      drain();
      if (done && done()) return true;
    }
    now = std::max(now, until);
    return false;
  }

  void stop() {
    if (stopped) return;
    stopped = true;
    if (!started) return;
    drain();
    for (const auto n : flow_order) {
      auto& node = nodes[n];
      if (node.state == State::kRunning) {
        guarded(n, [&] { node.instance->stop(*node.context); });
        drain();
      }
      if (node.state == State::kRunning) node.state = State::kStopped;
    }
    if (discarded > 0) {
      log(std::to_string(discarded) + " message(s) reached a component that was not running");
    }
  }

  const graph::ResolvedGraph graph;
  Options options;
  TimeNs now;
  std::vector<Node> nodes;
  std::vector<std::size_t> flow_order;
  std::map<std::string, std::vector<Reader>, std::less<>> readers;
  std::set<std::string, std::less<>> frames_topics;
  std::map<std::string, std::vector<SharedAny>, std::less<>> taps;
  runtime::TransformBuffer transforms;
  std::uint64_t transform_refusals = 0;
  std::vector<Timer> timers;
  std::deque<Delivery> pending;
  std::uint64_t discarded = 0;
  std::string lines;
  bool was_built = false;
  bool started = false;
  bool stopped = false;
};

GraphHarness::GraphHarness(const graph::ResolvedGraph& graph, Options options)
    : impl_(std::make_unique<Impl>(graph, std::move(options))) {}

GraphHarness::~GraphHarness() {
  impl_->stop();
}

void GraphHarness::build() {
  impl_->build();
}

void GraphHarness::start() {
  impl_->start();
}

void GraphHarness::run_until(TimeNs until_ns) {
  impl_->run(until_ns, {});
}

bool GraphHarness::run_until(const std::function<bool()>& done, std::chrono::nanoseconds limit) {
  return impl_->run(impl_->now + limit.count(), done);
}

void GraphHarness::stop() {
  impl_->stop();
}

TimeNs GraphHarness::now_ns() const {
  return impl_->now;
}

TimeNs GraphHarness::origin_ns() const {
  return impl_->options.origin_ns;
}

const std::string& GraphHarness::log() const {
  return impl_->lines;
}

bool GraphHarness::built(std::string_view component) const {
  for (const auto& n : impl_->nodes) {
    if (n.def->name == component) return n.instance && n.state != State::kFailed;
  }
  return false;
}

bool GraphHarness::running(std::string_view component) const {
  for (const auto& n : impl_->nodes) {
    if (n.def->name == component) return n.state == State::kRunning;
  }
  return false;
}

std::uint64_t GraphHarness::emitted(std::string_view component, std::string_view port) const {
  for (const auto& n : impl_->nodes) {
    if (n.def->name != component) continue;
    const auto it = n.emitted.find(port);
    return it == n.emitted.end() ? 0 : it->second;
  }
  throw HarnessError("no component '" + std::string(component) + "' runs in this harness");
}

void GraphHarness::tap(const std::string& topic) {
  if (!impl_->graph.topics.contains(topic)) {
    throw HarnessError("tap: the graph has no topic '" + topic + "'");
  }
  impl_->taps[topic];
}

std::vector<SharedAny> GraphHarness::tapped_erased(const std::string& topic,
                                                   std::string_view type) const {
  const auto t = impl_->graph.topics.find(topic);
  if (t == impl_->graph.topics.end() || t->second.type != type) {
    throw HarnessError("topic '" + topic + "' does not carry " + std::string(type));
  }
  const auto it = impl_->taps.find(topic);
  if (it == impl_->taps.end()) throw HarnessError("topic '" + topic + "' is not tapped");
  return it->second;
}

void GraphHarness::inject_erased(const std::string& topic, std::string_view type,
                                 const SharedAny& message) {
  const auto t = impl_->graph.topics.find(topic);
  if (t == impl_->graph.topics.end() || t->second.type != type) {
    throw HarnessError("inject: topic '" + topic + "' does not carry " + std::string(type));
  }
  if (!impl_->started || impl_->stopped) throw HarnessError("inject outside start() .. stop()");
  impl_->publish(topic, message);
  impl_->drain();
}

}  // namespace ptg::harness
