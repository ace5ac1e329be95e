#include "graph/runtime/host_runtime.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "components/api/component.hpp"
#include "graph/runtime/clock_offset.hpp"
#include "graph/runtime/component_slot.hpp"
#include "graph/runtime/edge_policy.hpp"
#include "graph/runtime/executor.hpp"
#include "graph/runtime/latency.hpp"
#include "graph/runtime/local_bus.hpp"
#include "graph/runtime/status_monitor.hpp"
#include "graph/runtime/transform_buffer.hpp"
#include "graph/runtime/type_ops.hpp"
#include "idl/fastdds/perception.h"
#include "idl/msgs/geometry.hpp"
#include "idl/msgs/header.hpp"

namespace ptg::runtime {

namespace {

using SteadyClock = std::chrono::steady_clock;
using component::ErasedHandler;
using component::TickHandler;

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t process_cpu_ns() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto us = [](const timeval& t) {
    return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_usec;
  };
  return (us(usage.ru_utime) + us(usage.ru_stime)) * 1000;
}

std::uint64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  std::uint64_t resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

struct Delivery {
  SharedAny message;
};

// Counters of one port for the status: totals, and the latency of the current period.
struct PortStats {
  std::atomic<std::uint64_t> messages{0};
  std::atomic<std::uint64_t> bytes{0};
  std::atomic<std::uint64_t> discarded{0};  // arrived while the component was failed or stopping
  std::mutex latency_mutex;
  LatencyHistogram latency;
  // The totals at the previous status, for rates.
  std::uint64_t reported_messages = 0;
  std::uint64_t reported_bytes = 0;
};

struct OutputBinding {
  std::string port;
  std::string topic;
  const TypeOps* ops = nullptr;
  bool local_readers = false;
  // A reader here runs inline: a publish may run its handler on the emitter's thread.
  bool inline_readers = false;
  std::unique_ptr<ErasedWriter> dds;
  std::atomic<std::uint64_t> write_failures{0};
  PortStats stats;
};

struct InputBinding {
  std::string port;
  std::string topic;
  const TypeOps* ops = nullptr;
  std::shared_ptr<InputPort<Delivery>> queue;
  PortStats stats;
};

struct Timer {
  std::chrono::nanoseconds wall_period{};
  std::int64_t graph_period_ns = 0;
  TickHandler tick;
  SteadyClock::time_point next;
  std::int64_t next_graph_ns = 0;  // the graph time the next tick stands for
  std::shared_ptr<std::atomic<bool>> pending = std::make_shared<std::atomic<bool>>(false);
  std::uint64_t skipped = 0;
};

enum class State { kStarting, kRunning, kFailed, kStopped };

msg::ComponentState to_msg(State s) {
  switch (s) {
    case State::kStarting:
      return msg::COMPONENT_STARTING;
    case State::kRunning:
      return msg::COMPONENT_RUNNING;
    case State::kFailed:
      return msg::COMPONENT_FAILED;
    case State::kStopped:
      return msg::COMPONENT_STOPPED;
  }
  return msg::COMPONENT_FAILED;
}

}  // namespace

struct HostRuntime::Impl {
  static constexpr std::chrono::milliseconds kInlineBudget{5};
  class ComponentContext;

  struct Slot {
    const graph::ResolvedComponent* def = nullptr;
    std::shared_ptr<Strand> strand;
    std::unique_ptr<component::Component> instance;
    std::map<std::string, ErasedHandler, std::less<>> handlers;
    std::unique_ptr<ComponentContext> context;
    std::map<std::string, std::unique_ptr<OutputBinding>, std::less<>> outputs;
    std::vector<std::unique_ptr<InputBinding>> inputs;

    std::mutex timers_mutex;
    std::vector<Timer> timers;

    std::atomic<State> state{State::kStarting};
    std::atomic<std::uint64_t> errors{0};
    std::atomic<std::uint32_t> restarts{0};
    std::uint64_t ticks_skipped_before = 0;  // by instances replaced on restart; timers_mutex
    std::atomic<std::int64_t> cpu_ns{0};
    std::atomic<bool> told_slow_inline{false};
    // Time this component's callbacks spent running other components' inline handlers (an
    // emit hands a message to an idle inline reader on the same thread); it is theirs, not
    // this component's. Touched only by this component's callbacks, which never overlap.
    std::int64_t handed_on_cpu_ns = 0;
    std::int64_t handed_on_wall_ns = 0;
    std::mutex error_mutex;
    std::string last_error;
    std::optional<SteadyClock::time_point> restart_due;  // timer thread only
  };

  class ComponentContext final : public SlotContext {
   public:
    ComponentContext(Impl& runtime, Slot& slot)
        : SlotContext(runtime.graph, *slot.def, runtime.transforms,
                      [&runtime](const std::string& line) { runtime.log(line); }),
          runtime_(runtime),
          slot_(slot) {}
    component::TimeNs now_ns() const override { return runtime_.options.clock.now_ns(); }

   protected:
    void publish(std::string_view port, const SharedAny& message) override {
      const auto it = slot_.outputs.find(port);
      if (it == slot_.outputs.end()) return;  // not bound in this graph: nobody reads it
      runtime_.publish(slot_, *it->second, message);
    }

   private:
    Impl& runtime_;
    Slot& slot_;
  };

  Impl(const graph::ResolvedGraph& g, HostOptions o)
      : graph(g),
        options(std::move(o)),
        run_origin_ns(options.clock.origin_wall_ns() != 0 ? options.clock.origin_wall_ns()
                                                          : options.clock.now_ns()) {
    if (!options.log) {
      options.log = [](const std::string& line) { std::cerr << line + "\n" << std::flush; };
    }
    if (std::find(graph.hosts.begin(), graph.hosts.end(), options.host) == graph.hosts.end()) {
      throw RuntimeError("host '" + options.host + "' is not one of the graph's hosts");
    }
    master = graph.hosts.front();
    for (const auto& c : graph.components) {
      if (c.host != options.host) continue;
      if (c.contract == nullptr) throw RuntimeError("component " + c.name + ": unknown type");
      if (!c.contract->runnable()) {
        throw RuntimeError("cannot run components." + c.name + " (" + c.type +
                           "): " + c.contract->not_runnable_reason());
      }
    }
    auto config = options.participant;
    config.domain = static_cast<std::uint32_t>(graph.domain);
    config.reach = dds::Reach::kLan;
    config.host = options.host;
    config.name = "ptgraph/" + graph.name + "/" + options.host;
    config.forbidden_types.assign(graph.forbidden_types.begin(), graph.forbidden_types.end());
    lan = std::make_unique<dds::Participant>(config);
    pool = std::make_unique<ThreadPool>(options.threads);
    build_slots();
    bind_topics();
    bind_transforms();
    heartbeat_writer.emplace(lan->make_writer<msg::Heartbeat>(
        heartbeat_topic_name(graph.name), to_dds(graph::default_qos("Heartbeat"))));
    status_writer.emplace(
        lan->make_writer<msg::HostStatus>(status_topic_name(graph.name), status_qos()));
    monitor = std::make_unique<StatusMonitor>(
        *lan, graph.name, options.host, options.lost_after,
        [this](const msg::Heartbeat& h, std::int64_t received) { on_heartbeat(h, received); });
  }

  ~Impl() { stop(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void log(const std::string& text) const { options.log(log_line(options.host, text)); }

  // --- building ---------------------------------------------------------------------------

  void build_slots() {
    for (const auto& c : graph.components) {
      if (c.host != options.host) continue;
      auto slot = std::make_unique<Slot>();
      slot->def = &c;
      slot->strand = Strand::create(*pool);
      slot->context = std::make_unique<ComponentContext>(*this, *slot);
      slots.push_back(std::move(slot));
    }
  }

  Slot* slot_of(std::size_t component_index) {
    const auto& name = graph.components[component_index].name;
    for (auto& s : slots) {
      if (s->def->name == name) return s.get();
    }
    return nullptr;
  }

  dds::Participant& host_participant() {
    if (!host_local) {
      auto config = options.participant;
      config.domain = static_cast<std::uint32_t>(graph.domain);
      config.reach = dds::Reach::kHost;
      config.host = options.host;
      config.name = "ptgraph/" + graph.name + "/" + options.host + "/local";
      host_local = std::make_unique<dds::Participant>(config);
    }
    return *host_local;
  }

  void bind_topics() {
    for (const auto& entry : graph.topics) {
      // Named, not a structured binding: the lambdas below capture them.
      const std::string& name = entry.first;
      const graph::Topic& topic = entry.second;
      std::vector<const graph::Endpoint*> writers_here;
      std::vector<const graph::Endpoint*> readers_here;
      std::set<std::string> writer_hosts_elsewhere;
      std::set<std::string> reader_hosts_elsewhere;
      for (const auto& w : topic.writers) {
        const auto& host = graph.components[w.component].host;
        if (host == options.host) {
          writers_here.push_back(&w);
        } else {
          writer_hosts_elsewhere.insert(host);
        }
      }
      for (const auto& r : topic.readers) {
        const auto& host = graph.components[r.component].host;
        if (host == options.host) {
          readers_here.push_back(&r);
        } else {
          reader_hosts_elsewhere.insert(host);
        }
      }
      // frames.topics: every host with components follows them in its transform buffer.
      const bool frames_topic =
          std::find(graph.transform_topics.begin(), graph.transform_topics.end(), name) !=
          graph.transform_topics.end();
      if (frames_topic) {
        for (const auto& c : graph.components) {
          if (c.host != options.host) reader_hosts_elsewhere.insert(c.host);
        }
      }
      if (writers_here.empty() && readers_here.empty()) continue;
      const TypeOps* ops = find_type_ops(topic.type);
      if (ops == nullptr) {
        throw RuntimeError("topic '" + name + "': type '" + topic.type +
                           "' is not a message type of the catalog");
      }
      const bool forbidden = graph.forbidden_types.contains(topic.type);
      const auto crossing = [&](const std::set<std::string>& other_hosts, bool writing) {
        std::string hosts;
        for (const auto& h : other_hosts) hosts += (hosts.empty() ? "" : ", ") + h;
        return "topic '" + name + "' (" + topic.type + ") " +
               (writing ? "from host " + options.host + " to " + hosts
                        : "from " + hosts + " to host " + options.host);
      };

      // Readers here: one in-process subscription each; remote writers through one DDS reader.
      for (const auto* r : readers_here) bind_input(*r, topic, *ops);
      const bool read_remote =
          !readers_here.empty() && (!writer_hosts_elsewhere.empty() || topic.external);
      if (read_remote) {
        const auto qos = qos_for(topic.type, *readers_here.front());
        const bool local_only = forbidden && writer_hosts_elsewhere.empty();
        auto& participant = local_only ? host_participant() : *lan;
        const auto dds_name = dds_topic_name(graph.name, name, local_only ? options.host : "");
        try {
          readers.push_back(ops->make_reader(participant, dds_name, to_dds(qos),
                                             [this, topic_name = name, type = ops->type](
                                                 const SharedAny& m, const dds::SampleMeta&) {
                                               bus.publish(topic_name, type, m);
                                             }));
        } catch (const dds::DdsError& e) {
          throw RuntimeError(crossing(writer_hosts_elsewhere, false) + ": " + e.what());
        }
      }
      // Writers here: in process to the readers here, DDS for everyone else.
      for (const auto* w : writers_here) {
        auto* slot = slot_of(w->component);
        auto out = std::make_unique<OutputBinding>();
        out->port = w->port;
        out->topic = name;
        out->ops = ops;
        out->local_readers = !readers_here.empty() || frames_topic;
        out->inline_readers = std::any_of(
            readers_here.begin(), readers_here.end(),
            [&](const auto* r) { return graph.components[r->component].contract->runs_inline(); });
        const bool write_remote =
            !reader_hosts_elsewhere.empty() || topic.external || !writer_hosts_elsewhere.empty();
        if (write_remote) {
          const auto qos = qos_for(topic.type, *w);
          const bool local_only = forbidden && reader_hosts_elsewhere.empty();
          auto& participant = local_only ? host_participant() : *lan;
          const auto dds_name = dds_topic_name(graph.name, name, local_only ? options.host : "");
          try {
            out->dds = ops->make_writer(participant, dds_name, to_dds(qos));
          } catch (const dds::DdsError& e) {
            throw RuntimeError(crossing(reader_hosts_elsewhere, true) + ": " + e.what());
          }
        }
        slot->outputs.emplace(w->port, std::move(out));
      }
    }
  }

  void bind_transforms() {
    set_static_transforms(transforms, graph);
    for (const auto& name : graph.transform_topics) {
      const auto& topic = graph.topics.at(name);
      const TypeOps* ops = find_type_ops(topic.type);
      if (ops == nullptr) continue;
      bus.subscribe(name, ops->type, [this, type = topic.type](const SharedAny& m) {
        add_transforms(transforms, type, m, [this](const std::string& refusal) {
          if (transform_errors.fetch_add(1) == 0) {
            log(refusal + " (further refusals are counted)");
          }
        });
      });
      const bool written_elsewhere =
          std::any_of(topic.writers.begin(), topic.writers.end(), [&](const graph::Endpoint& w) {
            return graph.components[w.component].host != options.host;
          });
      const bool read_here_already =
          std::any_of(topic.readers.begin(), topic.readers.end(), [&](const graph::Endpoint& r) {
            return graph.components[r.component].host == options.host;
          });
      // A component here reading the topic already brought its DDS reader.
      if (written_elsewhere && !read_here_already) {
        readers.push_back(ops->make_reader(
            *lan, dds_topic_name(graph.name, name), to_dds(graph::default_qos(topic.type)),
            [this, name, type = ops->type](const SharedAny& m, const dds::SampleMeta&) {
              bus.publish(name, type, m);
            }));
      }
    }
  }

  void bind_input(const graph::Endpoint& binding, const graph::Topic& topic, const TypeOps& ops) {
    auto* slot = slot_of(binding.component);
    auto in = std::make_unique<InputBinding>();
    in->port = binding.port;
    in->topic = topic.name;
    in->ops = &ops;
    const auto depth = static_cast<std::size_t>(std::max(1, qos_for(topic.type, binding).depth));
    auto* raw = in.get();
    in->queue = InputPort<Delivery>::create(
        slot->strand, depth, [this, slot, raw](const Delivery& d) { dispatch(*slot, *raw, d); }, {},
        binding.drop_newest ? DropPolicy::kNewest : DropPolicy::kOldest,
        slot->def->contract->runs_inline());
    in->queue->pause();  // until the component has started
    bus.subscribe(topic.name, ops.type, [this, raw](const SharedAny& m) {
      raw->stats.messages.fetch_add(1, std::memory_order_relaxed);
      raw->stats.bytes.fetch_add(raw->ops->serialized_size(m.get()), std::memory_order_relaxed);
      const std::int64_t latency = options.clock.now_ns() - raw->ops->stamp_ns(m.get());
      {
        const std::lock_guard lock(raw->stats.latency_mutex);
        raw->stats.latency.record(latency);
      }
      if (accepting.load()) {
        raw->queue->deliver(Delivery{m});
      } else {
        raw->stats.discarded.fetch_add(1, std::memory_order_relaxed);  // after the stop began
      }
    });
    slot->inputs.push_back(std::move(in));
  }

  // --- running ------------------------------------------------------------------------------

  void publish(Slot& from, OutputBinding& out, const SharedAny& message) {
    out.stats.messages.fetch_add(1, std::memory_order_relaxed);
    out.stats.bytes.fetch_add(out.ops->serialized_size(message.get()), std::memory_order_relaxed);
    if (out.inline_readers) {
      // Their time is theirs: taken out of the emitter's (guarded). Two clock reads, so only
      // where an inline reader may run here.
      const std::int64_t cpu0 = thread_cpu_ns();
      const auto wall0 = SteadyClock::now();
      bus.publish(out.topic, out.ops->type, message);
      from.handed_on_cpu_ns += thread_cpu_ns() - cpu0;
      from.handed_on_wall_ns +=
          std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - wall0).count();
    } else if (out.local_readers) {
      bus.publish(out.topic, out.ops->type, message);
    }
    if (out.dds && !out.dds->write(message)) {
      if (out.write_failures.fetch_add(1) == 0) {
        log("topic '" + out.topic + "': DDS refused a sample (further refusals are counted)");
      }
    }
  }

  // Runs a callback of a component on its strand, timing it and isolating its failure.
  template <class F>
  void guarded(Slot& slot, F&& f) {
    const std::int64_t cpu0 = thread_cpu_ns();
    const auto wall0 = SteadyClock::now();
    const std::int64_t handed_on_cpu0 = slot.handed_on_cpu_ns;
    const std::int64_t handed_on_wall0 = slot.handed_on_wall_ns;
    try {
      f();
    } catch (const std::exception& e) {
      fail(slot, e.what());
    } catch (...) {
      fail(slot, "unknown exception");
    }
    const std::int64_t own_cpu = thread_cpu_ns() - cpu0 - (slot.handed_on_cpu_ns - handed_on_cpu0);
    slot.cpu_ns.fetch_add(own_cpu, std::memory_order_relaxed);
    // A component that promised short callbacks may be running on a DDS or the timer thread:
    // one that takes long holds up every other topic or timer of the host. Say so, once.
    const auto own_wall = SteadyClock::now() - wall0 -
                          std::chrono::nanoseconds(slot.handed_on_wall_ns - handed_on_wall0);
    if (slot.def->contract->runs_inline() && own_wall > kInlineBudget &&
        !slot.told_slow_inline.exchange(true)) {
      log("component " + slot.def->name + " (" + slot.def->type +
          ") declares inline callbacks but one took " +
          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(own_wall).count()) +
          " ms; it may delay other components of this host (said once)");
    }
  }

  void dispatch(Slot& slot, InputBinding& in, const Delivery& d) {
    if (slot.state.load() != State::kRunning) {
      in.stats.discarded.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const auto it = slot.handlers.find(in.port);
    if (it == slot.handlers.end()) return;
    guarded(slot, [&] { it->second(d.message, *slot.context); });
  }

  void fail(Slot& slot, const std::string& what) {
    slot.state.store(State::kFailed);
    slot.errors.fetch_add(1);
    {
      const std::lock_guard lock(slot.error_mutex);
      slot.last_error = what.substr(0, 255);
    }
    const bool restart = slot.def->restart == "on-failure" && !stopping.load();
    log(failure_text(*slot.def, what, restart));
    if (restart) {
      const std::lock_guard lock(timer_mutex);
      restart_requests.push_back(&slot);
      timer_wake.notify_all();
    }
  }

  // On the slot's strand: builds (or rebuilds) the instance and starts it.
  void build_and_start(Slot& slot) {
    slot.instance.reset();
    slot.handlers.clear();
    {
      const std::lock_guard lock(slot.timers_mutex);
      for (const auto& t : slot.timers) slot.ticks_skipped_before += t.skipped;
      slot.timers.clear();
    }
    std::vector<std::string> connected;
    for (const auto& in : slot.inputs) connected.push_back(in->port);
    std::vector<TimerRequest> requested;
    try {
      auto built = build_component(graph, *slot.def, run_origin_ns, connected);
      slot.instance = std::move(built.instance);
      slot.handlers = std::move(built.handlers);
      requested = std::move(built.timers);
      slot.state.store(State::kRunning);
      slot.instance->start(*slot.context);
    } catch (const std::exception& e) {
      slot.instance.reset();
      fail(slot, std::string("cannot start: ") + e.what());
      return;
    }
    const auto now = SteadyClock::now();
    const std::int64_t graph_now = options.clock.now_ns();
    const std::lock_guard lock(slot.timers_mutex);
    for (auto& r : requested) {
      Timer t;
      t.wall_period = std::max(options.clock.wall_duration(std::chrono::nanoseconds(r.period_ns)),
                               std::chrono::nanoseconds(1000));
      t.graph_period_ns = r.period_ns;
      t.tick = std::move(r.tick);
      t.next_graph_ns = first_tick_after(graph_now, run_origin_ns, t.graph_period_ns);
      t.next =
          now + options.clock.wall_duration(std::chrono::nanoseconds(t.next_graph_ns - graph_now));
      slot.timers.push_back(std::move(t));
    }
  }

  void start() {
    if (started.exchange(true)) return;
    for (auto& slot : slots) {
      Slot* s = slot.get();
      run_on_strand_and_wait(*s, [this, s] { build_and_start(*s); });
    }
    for (auto& slot : slots) {
      for (auto& in : slot->inputs) in->queue->resume();
    }
    log("started " + std::to_string(slots.size()) + " component(s) on " +
        std::to_string(pool->threads()) + " thread(s)" +
        (options.clock.is_simulated()
             ? ", simulated clock at " + std::to_string(options.clock.speed()) + "x"
             : ""));
    timer_thread = std::thread([this] { timer_loop(); });
  }

  template <class F>
  bool run_on_strand_and_wait(Slot& slot, F f,
                              std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    auto done = std::make_shared<std::pair<std::mutex, std::condition_variable>>();
    auto finished = std::make_shared<bool>(false);
    slot.strand->post([f = std::move(f), done, finished]() mutable {
      f();
      const std::lock_guard lock(done->first);
      *finished = true;
      done->second.notify_all();
    });
    std::unique_lock lock(done->first);
    return done->second.wait_for(lock, timeout, [&] { return *finished; });
  }

  void timer_loop() {
    auto next_heartbeat = SteadyClock::now();
    auto next_status = SteadyClock::now() + options.status_period;
    std::unique_lock lock(timer_mutex);
    while (!stopping_timers) {
      const auto now = SteadyClock::now();
      auto wake = now + std::chrono::milliseconds(100);
      std::vector<std::pair<Slot*, std::function<void()>>> run_here;
      for (auto& slot : slots) fire_due_timers(*slot, now, wake, run_here);
      handle_restarts(now, wake);
      lock.unlock();
      for (auto& [slot, task] : run_here) {
        if (!slot->strand->try_run_here(task)) slot->strand->post(std::move(task));
      }
      if (now >= next_heartbeat) {
        send_heartbeat();
        next_heartbeat = now + options.heartbeat_period;
      }
      if (now >= next_status) {
        publish_status();
        next_status = now + options.status_period;
      }
      for (const auto& e : monitor->poll(wall_now_ns())) {
        log(std::string("host ") + e.host + " " + kind_name(e.kind) +
            (e.kind == LivenessEvent::Kind::kLost
                 ? " (no heartbeat for " + std::to_string(options.lost_after.count()) + " ms)"
                 : ""));
      }
      wake = std::min({wake, next_heartbeat, next_status});
      lock.lock();
      if (!stopping_timers) timer_wake.wait_until(lock, wake);
    }
  }

  void fire_due_timers(Slot& slot, SteadyClock::time_point now, SteadyClock::time_point& wake,
                       std::vector<std::pair<Slot*, std::function<void()>>>& run_here) {
    if (slot.state.load() != State::kRunning) return;
    const std::lock_guard lock(slot.timers_mutex);
    for (auto& t : slot.timers) {
      if (now >= t.next) {
        if (t.pending->exchange(true)) {
          ++t.skipped;
        } else {
          Slot* s = &slot;
          std::function<void()> task = [this, s, tick = t.tick, at = t.next_graph_ns,
                                        pending = t.pending]() mutable {
            if (s->state.load() == State::kRunning) guarded(*s, [&] { tick(at, *s->context); });
            pending->store(false);
          };
          // A short component's tick runs on the timer thread itself (after the locks are
          // released), saving the hand-over to a pool thread; any other is posted.
          if (slot.def->contract->runs_inline()) {
            run_here.emplace_back(s, std::move(task));
          } else {
            slot.strand->post(std::move(task));
          }
        }
        t.next += t.wall_period;
        t.next_graph_ns += t.graph_period_ns;
        // Far behind (a suspended process, a debugger): skip the missed ticks, counted, instead
        // of firing a burst; the next tick keeps its place on the period grid.
        if (t.next < now) {
          const auto missed = (now - t.next) / t.wall_period + 1;
          t.next += missed * t.wall_period;
          t.next_graph_ns += missed * t.graph_period_ns;
          t.skipped += static_cast<std::uint64_t>(missed);
        }
      }
      wake = std::min(wake, t.next);
    }
  }

  void handle_restarts(SteadyClock::time_point now, SteadyClock::time_point& wake) {
    for (auto* slot : restart_requests) {
      const auto doublings = std::min<std::uint32_t>(slot->restarts.load(), 16);
      const auto backoff =
          std::min(std::chrono::milliseconds(options.restart_backoff.count() << doublings),
                   options.restart_backoff_max);
      slot->restart_due = now + backoff;
      log("restarting " + slot->def->name + " in " + std::to_string(backoff.count()) + " ms");
    }
    restart_requests.clear();
    for (auto& slot : slots) {
      if (!slot->restart_due) continue;
      if (now >= *slot->restart_due) {
        slot->restart_due.reset();
        Slot* s = slot.get();
        s->restarts.fetch_add(1);
        s->strand->post([this, s] {
          if (stopping.load()) return;
          build_and_start(*s);
          if (s->state.load() == State::kRunning) log("component " + s->def->name + " restarted");
        });
      } else {
        wake = std::min(wake, *slot->restart_due);
      }
    }
  }

  // --- health -------------------------------------------------------------------------------

  void on_heartbeat(const msg::Heartbeat& h, std::int64_t /*monitor_received_ns*/) {
    const std::int64_t received_ns = options.wall_clock();
    const std::lock_guard lock(clock_mutex);
    echoes[h.host().to_string()] = {h.send_time_ns(), received_ns};
    if (h.host() != master) return;
    for (const auto& e : h.echoes()) {
      if (e.host() != options.host) continue;
      clock.add(e.sent_ns(), e.received_ns(), h.send_time_ns(), received_ns);
    }
  }

  void send_heartbeat() {
    msg::Heartbeat h;
    h.header().stamp_ns(wall_now_ns());
    h.header().seq(heartbeat_counter);
    h.host(options.host);
    h.pid(static_cast<std::uint32_t>(getpid()));
    h.counter(heartbeat_counter++);
    {
      const std::lock_guard lock(clock_mutex);
      for (const auto& [host, echo] : echoes) {
        if (h.echoes().size() >= 64) break;
        msg::HeartbeatEcho e;
        e.host(host);
        e.sent_ns(echo.first);
        e.received_ns(echo.second);
        h.echoes().push_back(e);
      }
    }
    h.send_time_ns(options.wall_clock());
    heartbeat_writer->write(h);
  }

  double clock_offset_ms() {
    if (options.host == master) return 0;
    const std::lock_guard lock(clock_mutex);
    const auto e = clock.estimate();
    // The exchange gives master - this host; the status reports this host - master.
    return e ? -static_cast<double>(e->offset_ns) / 1e6 : 0;
  }

  msg::HostStatus status() {
    const std::int64_t now = wall_now_ns();
    const auto steady = SteadyClock::now();
    const double dt_s =
        last_status_time ? std::chrono::duration<double>(steady - *last_status_time).count() : 0;
    msg::HostStatus s;
    s.header().stamp_ns(now);
    s.header().seq(status_counter++);
    s.host(options.host);
    s.graph(graph.name);
    s.clock_offset_ms(clock_offset_ms());
    const std::int64_t cpu = process_cpu_ns();
    if (dt_s > 0)
      s.cpu_percent(100.0 * static_cast<double>(cpu - last_process_cpu_ns) / 1e9 / dt_s);
    last_process_cpu_ns = cpu;
    s.rss_bytes(resident_bytes());
    s.malformed_samples(lan->malformed_samples() +
                        (host_local ? host_local->malformed_samples() : 0));
    for (auto& slot : slots) {
      msg::ComponentStatus c;
      c.name(slot->def->name);
      c.type(slot->def->type);
      c.state(to_msg(slot->state.load()));
      c.cpu_time_s(static_cast<double>(slot->cpu_ns.load()) / 1e9);
      c.errors(slot->errors.load());
      c.restarts(slot->restarts.load());
      {
        const std::lock_guard lock(slot->timers_mutex);
        std::uint64_t skipped = 0;
        for (const auto& t : slot->timers) skipped += t.skipped;
        c.ticks_skipped(slot->ticks_skipped_before + skipped);
      }
      {
        const std::lock_guard lock(slot->error_mutex);
        c.last_error(slot->last_error);
      }
      const auto port = [&](const std::string& name, const std::string& topic, bool input,
                            PortStats& st, std::uint64_t drops) {
        msg::PortStatus p;
        p.port(name);
        p.topic(topic.substr(0, 128));
        p.is_input(input);
        const std::uint64_t m = st.messages.load();
        const std::uint64_t b = st.bytes.load();
        p.messages(m);
        if (dt_s > 0) {
          p.messages_per_s(static_cast<double>(m - st.reported_messages) / dt_s);
          p.bytes_per_s(static_cast<double>(b - st.reported_bytes) / dt_s);
        }
        st.reported_messages = m;
        st.reported_bytes = b;
        p.drops(drops);
        {
          const std::lock_guard lock(st.latency_mutex);
          p.latency_p50_ms(static_cast<double>(st.latency.quantile_ns(0.5)) / 1e6);
          p.latency_p99_ms(static_cast<double>(st.latency.quantile_ns(0.99)) / 1e6);
          p.latency_max_ms(static_cast<double>(st.latency.max_ns()) / 1e6);
          st.latency.clear();
        }
        c.ports().push_back(p);
      };
      for (auto& in : slot->inputs) {
        port(in->port, in->topic, true, in->stats,
             in->queue->counters().dropped + in->stats.discarded.load());
      }
      for (auto& [name, out] : slot->outputs) {
        port(name, out->topic, false, out->stats, out->write_failures.load());
      }
      s.components().push_back(c);
    }
    last_status_time = steady;
    return s;
  }

  void publish_status() {
    const auto s = [&] {
      const std::lock_guard lock(status_mutex);
      return status();
    }();
    monitor->record_own(s, wall_now_ns());
    status_writer->write(s);
  }

  // --- stopping -----------------------------------------------------------------------------

  void stop() {
    if (stopping.exchange(true)) return;
    {
      const std::lock_guard lock(timer_mutex);
      stopping_timers = true;
      timer_wake.notify_all();
    }
    if (timer_thread.joinable()) timer_thread.join();
    readers.clear();  // no more input from other hosts
    // Let queued messages finish, within about a second; then refuse the rest.
    const auto deadline = SteadyClock::now() + std::chrono::seconds(1);
    while (SteadyClock::now() < deadline && !all_idle()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    accepting.store(false);
    if (started.load()) {
      // Every component's stop() at once, on its own strand, within one deadline.
      struct Pending {
        std::mutex mutex;
        std::condition_variable done;
        std::size_t left = 0;
      };
      auto pending = std::make_shared<Pending>();
      pending->left = slots.size();
      for (auto& slot : slots) {
        Slot* s = slot.get();
        s->strand->post([this, s, pending] {
          if (s->instance && s->state.load() == State::kRunning) {
            guarded(*s, [&] { s->instance->stop(*s->context); });
          }
          s->state.store(State::kStopped);
          const std::lock_guard lock(pending->mutex);
          --pending->left;
          pending->done.notify_all();
        });
      }
      std::unique_lock lock(pending->mutex);
      if (!pending->done.wait_for(lock, std::chrono::milliseconds(700),
                                  [&] { return pending->left == 0; })) {
        log(std::to_string(pending->left) + " component(s) did not stop within 700 ms");
      }
      lock.unlock();
      publish_status();
    }
    pool.reset();  // joins the threads after the queued jobs
    for (auto& slot : slots) slot->instance.reset();
    monitor.reset();
    heartbeat_writer.reset();
    status_writer.reset();
    for (auto& slot : slots) {
      for (auto& [name, out] : slot->outputs) out->dds.reset();
    }
  }

  bool all_idle() const {
    for (const auto& slot : slots) {
      for (const auto& in : slot->inputs) {
        if (!in->queue->idle()) return false;
      }
    }
    return true;
  }

  const graph::ResolvedGraph graph;
  HostOptions options;
  const std::int64_t run_origin_ns;
  std::string master;
  std::unique_ptr<dds::Participant> lan;
  std::unique_ptr<dds::Participant> host_local;
  LocalBus bus;
  std::unique_ptr<ThreadPool> pool;
  std::vector<std::unique_ptr<Slot>> slots;
  TransformBuffer transforms;
  std::atomic<std::uint64_t> transform_errors{0};

  std::mutex clock_mutex;
  std::map<std::string, std::pair<std::int64_t, std::int64_t>> echoes;  // host -> sent, received
  ClockOffsetEstimator clock;
  std::uint64_t heartbeat_counter = 0;

  std::mutex status_mutex;
  std::uint64_t status_counter = 0;
  std::optional<SteadyClock::time_point> last_status_time;
  std::int64_t last_process_cpu_ns = 0;

  std::mutex timer_mutex;
  std::condition_variable timer_wake;
  bool stopping_timers = false;
  std::vector<Slot*> restart_requests;
  std::thread timer_thread;

  std::atomic<bool> started{false};
  std::atomic<bool> stopping{false};
  std::atomic<bool> accepting{true};  // false once the stop has drained the queues

  // Declared last, destroyed first: their DDS callbacks reach into everything above.
  std::optional<dds::Writer<msg::Heartbeat>> heartbeat_writer;
  std::optional<dds::Writer<msg::HostStatus>> status_writer;
  std::vector<std::unique_ptr<ErasedReader>> readers;
  std::unique_ptr<StatusMonitor> monitor;
};

HostRuntime::HostRuntime(const graph::ResolvedGraph& graph, HostOptions options)
    : impl_(std::make_unique<Impl>(graph, std::move(options))) {}

HostRuntime::~HostRuntime() = default;

void HostRuntime::start() {
  impl_->start();
}
void HostRuntime::stop() {
  impl_->stop();
}
const std::string& HostRuntime::host() const {
  return impl_->options.host;
}
const std::string& HostRuntime::master() const {
  return impl_->master;
}
msg::HostStatus HostRuntime::status() {
  const std::lock_guard lock(impl_->status_mutex);
  return impl_->status();
}
std::vector<HostSnapshot> HostRuntime::hosts() const {
  if (!impl_->monitor) return {};
  return impl_->monitor->snapshots();
}

std::string log_line(std::string_view host, std::string_view text) {
  const std::int64_t now = wall_now_ns();
  const std::time_t seconds = static_cast<std::time_t>(now / 1'000'000'000);
  std::tm tm{};
  localtime_r(&seconds, &tm);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%02d:%02d:%02d.%03d", tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>((now / 1'000'000) % 1000));
  return std::string(stamp) + " " + std::string(host) + ": " + std::string(text);
}

}  // namespace ptg::runtime
