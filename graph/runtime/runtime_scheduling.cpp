// Scheduling: each component's callbacks on its strand (or inline on the delivering thread
// when its contract says they are short), timed and isolated; its timers on the run's grid of
// graph time, ticks skipped rather than queued; failures, and restarts with a doubling backoff.
#include "graph/runtime/host_runtime_impl.hpp"

#include <algorithm>

namespace ptg::runtime {

void HostRuntime::Impl::dispatch(Slot& slot, InputBinding& in, const Delivery& d) {
  if (slot.state.load() != State::kRunning) {
    in.stats.discarded.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const auto it = slot.handlers.find(in.port);
  if (it == slot.handlers.end()) return;
  guarded(slot, [&] { it->second(d.message, *slot.context); });
}

void HostRuntime::Impl::fail(Slot& slot, const std::string& what) {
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
void HostRuntime::Impl::build_and_start(Slot& slot) {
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

void HostRuntime::Impl::timer_loop() {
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
               : "") +
          (e.detail.empty() ? "" : ": " + e.detail));
    }
    wake = std::min({wake, next_heartbeat, next_status});
    lock.lock();
    if (!stopping_timers) timer_wake.wait_until(lock, wake);
  }
}

void HostRuntime::Impl::fire_due_timers(
    Slot& slot, SteadyClock::time_point now, SteadyClock::time_point& wake,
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

void HostRuntime::Impl::handle_restarts(SteadyClock::time_point now,
                                        SteadyClock::time_point& wake) {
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

}  // namespace ptg::runtime
