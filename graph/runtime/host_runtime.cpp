#include "graph/runtime/host_runtime.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <set>

#include <unistd.h>

#include "graph/runtime/edge_policy.hpp"
#include "graph/runtime/host_runtime_impl.hpp"

namespace ptg::runtime {

HostRuntime::Impl::Impl(const graph::ResolvedGraph& g, graph::Plan p, HostOptions o)
    : graph(g),
      plan(std::move(p)),
      options(std::move(o)),
      run_origin_ns(options.clock.origin_wall_ns() != 0 ? options.clock.origin_wall_ns()
                                                        : options.clock.now_ns()),
      self{host_detail::machine_name(options.participant.interfaces),
           static_cast<std::uint32_t>(getpid()), wall_now_ns()},
      origin_source(options.clock.origin_wall_ns() != 0 && !options.adopt_origin
                        ? "given"
                        : "this process's start") {
  if (!options.log) {
    options.log = [](const std::string& line) { std::cerr << line + "\n" << std::flush; };
  }
  if (std::find(graph.hosts.begin(), graph.hosts.end(), options.host) == graph.hosts.end()) {
    throw RuntimeError("host '" + options.host + "' is not one of the graph's hosts");
  }
  master = graph.hosts.front();
  clock = ClockOffsetEstimator(
      32, static_cast<std::int64_t>(std::llround(graph.max_clock_offset_ms * 1e6)));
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
  config.user_data = participant_user_data({graph.name, options.host, self.pid});
  lan = std::make_unique<dds::Participant>(config);
  participant_guid = lan->guid_prefix();
  heartbeat_writer.emplace(lan->make_writer<msg::Heartbeat>(
      heartbeat_topic_name(graph.name), to_dds(graph::default_qos("Heartbeat"))));
  status_writer.emplace(
      lan->make_writer<msg::HostStatus>(status_topic_name(graph.name), status_qos()));
  monitor = std::make_unique<StatusMonitor>(
      *lan, graph.name, options.host, options.lost_after,
      [this](const msg::Heartbeat& h, std::int64_t received) { on_heartbeat(h, received); });
  join();
  pool = std::make_unique<ThreadPool>(options.threads);
  build_slots();
  bind_topics();
  set_static_transforms(transforms, graph);
}

void HostRuntime::Impl::build_slots() {
  for (const auto& c : graph.components) {
    if (c.host != options.host) continue;
    auto slot = std::make_unique<Slot>();
    slot->def = &c;
    slot->strand = Strand::create(*pool);
    slot->context = std::make_unique<ComponentContext>(*this, *slot);
    slots.push_back(std::move(slot));
  }
}

HostRuntime::Impl::Slot* HostRuntime::Impl::slot_of(std::size_t component_index) {
  const auto& name = graph.components[component_index].name;
  for (auto& s : slots) {
    if (s->def->name == name) return s.get();
  }
  return nullptr;
}

template <class F>
bool HostRuntime::Impl::run_on_strand_and_wait(Slot& slot, F f, std::chrono::milliseconds timeout) {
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

void HostRuntime::Impl::start() {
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
           : "") +
      ", origin " + std::to_string(run_origin_ns) + " (" + origin_source + ")");
  timer_thread = std::thread([this] { timer_loop(); });
}

void HostRuntime::Impl::stop() {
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
  if (started.load()) {
    // One component at a time, writers before their readers, each stop's output handled
    // before the next stops: what a component emits as it stops (a flow event completed at
    // the end) reaches a recorder that still runs. Within one deadline; past it the rest are
    // stopped without waiting for each other.
    const auto stop_deadline = SteadyClock::now() + std::chrono::milliseconds(1500);
    std::size_t late = 0;
    for (Slot* s : stop_order()) {
      if (!stop_one(*s, stop_deadline)) {
        ++late;
        continue;
      }
      while (SteadyClock::now() < stop_deadline && !all_idle()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    if (late > 0) log(std::to_string(late) + " component(s) did not stop within 1.5 s");
    publish_status();
  }
  accepting.store(false);
  pool.reset();  // joins the threads after the queued jobs
  for (auto& slot : slots) slot->instance.reset();
  monitor.reset();
  heartbeat_writer.reset();
  status_writer.reset();
  for (auto& slot : slots) {
    for (auto& [name, out] : slot->outputs) out->dds.reset();
  }
}

std::vector<HostRuntime::Impl::Slot*> HostRuntime::Impl::stop_order() {
  std::map<Slot*, std::set<Slot*>> feeds;  // writer -> its in-process readers
  std::map<Slot*, std::size_t> fed_by;
  for (auto& s : slots) fed_by[s.get()] = 0;
  for (const auto& [name, topic] : graph.topics) {
    for (const auto& w : topic.writers) {
      Slot* writer = slot_of(w.component);
      if (writer == nullptr) continue;
      for (const auto& r : topic.readers) {
        Slot* reader = slot_of(r.component);
        if (reader == nullptr || reader == writer || r.feedback) continue;
        if (feeds[writer].insert(reader).second) ++fed_by[reader];
      }
    }
  }
  std::vector<Slot*> order;
  std::vector<bool> placed(slots.size(), false);
  while (order.size() < slots.size()) {
    bool progressed = false;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      Slot* s = slots[i].get();
      if (placed[i] || fed_by[s] != 0) continue;
      placed[i] = true;
      progressed = true;
      order.push_back(s);
      for (Slot* reader : feeds[s]) --fed_by[reader];
    }
    if (progressed) continue;
    // A cycle validation let through: the first left goes next.
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (placed[i]) continue;
      fed_by[slots[i].get()] = 0;
      break;
    }
  }
  return order;
}

bool HostRuntime::Impl::stop_one(Slot& slot, SteadyClock::time_point deadline) {
  struct Done {
    std::mutex mutex;
    std::condition_variable signal;
    bool done = false;
  };
  auto done = std::make_shared<Done>();
  Slot* s = &slot;
  s->strand->post([this, s, done] {
    if (s->instance && s->state.load() == State::kRunning) {
      guarded(*s, [&] { s->instance->stop(*s->context); });
    }
    s->state.store(State::kStopped);
    const std::lock_guard lock(done->mutex);
    done->done = true;
    done->signal.notify_all();
  });
  std::unique_lock lock(done->mutex);
  return done->signal.wait_until(lock, deadline, [&] { return done->done; });
}

bool HostRuntime::Impl::all_idle() const {
  for (const auto& slot : slots) {
    for (const auto& in : slot->inputs) {
      if (!in->queue->idle()) return false;
    }
  }
  return true;
}

namespace {

graph::Plan plan_of(const graph::ResolvedGraph& graph) {
  graph::Diagnostics ignored;  // the graph was checked; the plan's diagnostics are its check's
  return graph::make_plan(graph, ignored);
}

}  // namespace

HostRuntime::HostRuntime(const graph::ResolvedGraph& graph, HostOptions options)
    : HostRuntime(graph, plan_of(graph), std::move(options)) {}

HostRuntime::HostRuntime(const graph::ResolvedGraph& graph, graph::Plan plan, HostOptions options)
    : impl_(std::make_unique<Impl>(graph, std::move(plan), std::move(options))) {}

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
std::optional<std::string> HostRuntime::displaced() const {
  const std::lock_guard lock(impl_->clock_mutex);
  return impl_->displaced_by;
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
