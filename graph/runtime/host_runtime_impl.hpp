// The host runtime's insides, shared by the files that implement it, one concern each:
// host_runtime.cpp (building, starting, stopping), runtime_binding.cpp (topics to in-process
// delivery and DDS, as the plan binds them), runtime_scheduling.cpp (callbacks on strands,
// timers, failures and restarts) and runtime_health.cpp (heartbeats, clock offsets, the 1 Hz
// status). Private to graph/runtime: nothing else includes it.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/api/component.hpp"
#include "graph/plan/planner.hpp"
#include "graph/runtime/clock_offset.hpp"
#include "graph/runtime/component_slot.hpp"
#include "graph/runtime/executor.hpp"
#include "graph/runtime/host_runtime.hpp"
#include "graph/runtime/latency.hpp"
#include "graph/runtime/local_bus.hpp"
#include "graph/runtime/status_monitor.hpp"
#include "graph/runtime/transform_buffer.hpp"
#include "graph/runtime/type_ops.hpp"
#include "idl/fastdds/system.h"

namespace ptg::runtime {

namespace host_detail {

using SteadyClock = std::chrono::steady_clock;
using component::ErasedHandler;
using component::TickHandler;

// CPU time of the calling thread.
std::int64_t thread_cpu_ns();
// The operating system's host name and the addresses of the interfaces used, as a heartbeat
// names its machine: "rig-pc-2 (10.231.0.2)"; the host name alone on every interface.
std::string machine_name(const std::vector<std::string>& interfaces);

struct Delivery {
  SharedAny message;
};

// Counters of one port for the status: totals, and the latency of the current period.
// Intervals between messages of one port over a status period (steady clock).
struct IntervalStats {
  std::mutex mutex;
  std::int64_t last_ns = 0;
  std::int64_t min_ns = 0;
  std::int64_t max_ns = 0;
  double sum_ns = 0;
  double sum_sq_ns = 0;
  std::uint64_t count = 0;
  void record(std::int64_t now_ns);
  struct Summary {
    double min_ms = 0;
    double max_ms = 0;
    double jitter_ms = 0;
  };
  Summary take();  // and starts the next period
};
std::int64_t steady_now_ns();

struct PortStats {
  IntervalStats intervals;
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
  bool observable = false;  // TopicBinding::observable: write to DDS only while matched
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

}  // namespace host_detail

struct HostRuntime::Impl {
  using SteadyClock = host_detail::SteadyClock;
  using Delivery = host_detail::Delivery;
  using PortStats = host_detail::PortStats;
  using OutputBinding = host_detail::OutputBinding;
  using InputBinding = host_detail::InputBinding;
  using Timer = host_detail::Timer;
  using State = host_detail::State;
  using ErasedHandler = component::ErasedHandler;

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

  Impl(const graph::ResolvedGraph& g, graph::Plan p, HostOptions o);
  ~Impl() { stop(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void log(const std::string& text) const { options.log(log_line(options.host, text)); }

  // Building and stopping (host_runtime.cpp).
  void build_slots();
  Slot* slot_of(std::size_t component_index);
  void start();
  template <class F>
  bool run_on_strand_and_wait(Slot& slot, F f,
                              std::chrono::milliseconds timeout = std::chrono::seconds(5));
  void stop();
  bool all_idle() const;
  // This host's components, each after those that feed it in process (feedback inputs
  // aside): the order a stop goes in.
  std::vector<Slot*> stop_order();
  // Runs `slot`'s stop() on its strand; true when it returned before `deadline`.
  bool stop_one(Slot& slot, SteadyClock::time_point deadline);

  // Binding (runtime_binding.cpp).
  dds::Participant& host_participant();
  void bind_topics();
  void bind_input(const graph::Endpoint& binding, const std::string& topic, const std::string& type,
                  const TypeOps& ops, std::size_t writers);
  void publish(Slot& from, OutputBinding& out, const SharedAny& message);

  // Scheduling (runtime_scheduling.cpp).
  // Runs a callback of a component on its strand, timing it and isolating its failure.
  template <class F>
  void guarded(Slot& slot, F&& f) {
    const std::int64_t cpu0 = host_detail::thread_cpu_ns();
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
    const std::int64_t own_cpu =
        host_detail::thread_cpu_ns() - cpu0 - (slot.handed_on_cpu_ns - handed_on_cpu0);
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

  void dispatch(Slot& slot, InputBinding& in, const Delivery& d);
  void fail(Slot& slot, const std::string& what);
  void build_and_start(Slot& slot);
  void timer_loop();
  void fire_due_timers(Slot& slot, SteadyClock::time_point now, SteadyClock::time_point& wake,
                       std::vector<std::pair<Slot*, std::function<void()>>>& run_here);
  void handle_restarts(SteadyClock::time_point now, SteadyClock::time_point& wake);

  // Health (runtime_health.cpp).
  void join();
  void on_heartbeat(const msg::Heartbeat& h, std::int64_t monitor_received_ns);
  void send_heartbeat(bool joining = false);
  double clock_offset_ms();
  double clock_jitter_ms();
  msg::HostStatus status();
  void publish_status();

  const graph::ResolvedGraph graph;
  const graph::Plan plan;
  HostOptions options;
  std::int64_t run_origin_ns;  // set before anything reads it: in the constructor's join()
  std::string master;
  std::unique_ptr<dds::Participant> lan;
  std::string participant_guid;  // lan's GUID prefix, for the status
  std::unique_ptr<dds::Participant> host_local;
  LocalBus bus;
  std::unique_ptr<ThreadPool> pool;
  std::vector<std::unique_ptr<Slot>> slots;
  TransformBuffer transforms;
  std::atomic<std::uint64_t> transform_errors{0};

  // This process, as its heartbeats tell it apart from another claiming the same host.
  const Claimant self;
  std::string origin_source;  // where run_origin_ns came from, for the start line

  std::mutex clock_mutex;
  struct Echo {
    std::int64_t sent_ns = 0;      // the heartbeat's send time, its sender's clock
    std::int64_t received_ns = 0;  // when it arrived, this host's clock
    Claimant from;
  };
  // The last heartbeat of each process of each other host (one a host, but for two claimants).
  std::map<std::pair<std::string, Claimant>, Echo> echoes;
  struct HeardClock {
    std::int64_t origin_ns = 0;
    double speed = 0;      // 0: wall time
    bool joining = false;  // its sender has not started yet: its origin may still change
  };
  std::map<std::string, HeardClock> heard_clocks;  // the clocks of the other hosts
  std::optional<Claimant> other_claimant;          // another process sending as this host
  std::optional<std::string> displaced_by;         // set when this process is to give way
  ClockOffsetEstimator clock;
  bool clock_over_limit = false;  // said once each time it changes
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

}  // namespace ptg::runtime
