// Health: heartbeats every 250 ms with the echoes that measure clock offsets against the master,
// and the 1 Hz HostStatus (per component state, CPU time, errors, restarts, skipped ticks; per
// port rates, bytes, drops and latency).
#include "graph/runtime/host_runtime_impl.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>
#include <tuple>

namespace ptg::runtime {

namespace host_detail {

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string machine_name(const std::vector<std::string>& interfaces) {
  std::array<char, 256> name{};
  std::string machine = gethostname(name.data(), name.size() - 1) == 0 ? name.data() : "?";
  std::string addresses;
  for (const auto& a : interfaces) addresses += (addresses.empty() ? "" : ", ") + a;
  if (!addresses.empty()) machine += " (" + addresses + ")";
  return machine.substr(0, 64);  // the Heartbeat's bound
}

namespace {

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

}  // namespace host_detail

namespace {

std::string clock_text(double speed) {
  if (speed == 0) return "wall time";
  std::ostringstream out;
  out << "simulated time at " << speed << "x";
  return out.str();
}

// "+80.3 ms": a clock offset, signed, to 0.1 ms.
std::string signed_ms(double ms) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << (ms >= 0 ? "+" : "") << ms << " ms";
  return out.str();
}

// "33 ms", "12.5 ms": a limit as the graph file gives it.
std::string limit_ms(double ms) {
  std::ostringstream out;
  out << ms << " ms";
  return out.str();
}

}  // namespace

// Listens to the graph's heartbeats for the join window before anything is built: another
// process of this host refuses this one; the run's clock comes from the hosts already up.
void HostRuntime::Impl::join() {
  if (options.join_window.count() <= 0) return;
  // Until a running master is heard (the master: any running host), at most the window; the
  // first host up waits it all. One heartbeat of it is enough: it echoes the process behind
  // every running host it hears, this one's included. Meanwhile this process sends joining
  // heartbeats, so that hosts started with it learn its clock before it runs.
  const auto running = [this](const std::string& host) {
    const auto it = heard_clocks.find(host);
    return it != heard_clocks.end() && !it->second.joining;
  };
  const auto until = SteadyClock::now() + options.join_window;
  auto next_heartbeat = SteadyClock::now();
  while (SteadyClock::now() < until) {
    if (SteadyClock::now() >= next_heartbeat) {
      send_heartbeat(true);
      next_heartbeat += options.heartbeat_period;
    }
    {
      const std::lock_guard lock(clock_mutex);
      const bool heard = options.host == master
                             ? std::any_of(heard_clocks.begin(), heard_clocks.end(),
                                           [](const auto& h) { return !h.second.joining; })
                             : running(master);
      if (other_claimant || heard) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::lock_guard lock(clock_mutex);
  if (other_claimant) {
    throw RuntimeError("host " + options.host +
                       " is already running: " + describe(*other_claimant) +
                       "; stop that process first, or run this one as another host");
  }
  // The run's clock: a running master's, else a running host's, else (hosts started together)
  // a joining master's. With none, this host is the first: its own clock is the run's.
  auto heard = running(master) ? heard_clocks.find(master) : heard_clocks.end();
  if (heard == heard_clocks.end()) {
    heard = std::find_if(heard_clocks.begin(), heard_clocks.end(),
                         [](const auto& h) { return !h.second.joining; });
  }
  if (heard == heard_clocks.end() && options.host != master) heard = heard_clocks.find(master);
  if (heard == heard_clocks.end()) return;
  const auto& [host, run] = *heard;
  const double own_speed = options.clock.is_simulated() ? options.clock.speed() : 0;
  if (std::abs(run.speed - own_speed) > 1e-9) {
    throw RuntimeError("host " + host + " runs " + clock_text(run.speed) + ", this host " +
                       clock_text(own_speed) +
                       ": start every host of a run with the same --clock and --speed");
  }
  if (options.adopt_origin) {
    options.clock = own_speed == 0 ? GraphClock::wall(run.origin_ns)
                                   : GraphClock::simulated(own_speed, run.origin_ns);
    run_origin_ns = run.origin_ns;
    origin_source = "the run's, from " + host;
  } else if (std::abs(run.origin_ns - run_origin_ns) > 1'000'000) {
    log("this host's origin is " + std::to_string((run_origin_ns - run.origin_ns) / 1'000'000) +
        " ms off " + host +
        "'s: their scenario times disagree (give every host the same "
        "--clock-origin, or none)");
  }
}

void HostRuntime::Impl::on_heartbeat(const msg::Heartbeat& h,
                                     std::int64_t /*monitor_received_ns*/) {
  const std::int64_t received_ns = options.wall_clock();
  const std::lock_guard lock(clock_mutex);
  // Another process running this host: heard directly, or (where discovery goes through the
  // master alone, as with unicast peers) in the master's echo of this host, fresh.
  const auto claimed = [&](const Claimant& from) {
    if (from == self || other_claimant) return;
    other_claimant = from;
    // Before the start the join refuses this process. After it (both joined in one window, or
    // a partition healed) the younger of the two gives way: it is told to stop, the older goes
    // on; each says so once.
    if (!started.load()) return;
    const bool younger = std::tie(self.started_ns, self.pid, self.machine) >
                         std::tie(from.started_ns, from.pid, from.machine);
    if (younger) {
      displaced_by = "host " + options.host +
                     " is also run by an older process: " + describe(from) + "; this one (" +
                     describe(self) + ") stops";
      log(*displaced_by);
    } else {
      log("another process also runs host " + options.host + ": " + describe(from) +
          ", started later; it stops, this one goes on");
    }
  };
  if (h.host() == options.host) {
    if (!h.joining()) claimed({h.machine().to_string(), h.pid(), h.started_ns()});
    return;
  }
  if (h.joining()) {
    // Not running yet: its clock may still change, and it is echoed to nobody (a process
    // refused at its join must not look like a second claimant of its host).
    heard_clocks[h.host().to_string()] = {h.origin_ns(), h.clock_speed(), true};
    return;
  }
  const Claimant from{h.machine().to_string(), h.pid(), h.started_ns()};
  echoes[{h.host().to_string(), from}] = {h.send_time_ns(), received_ns, from};
  constexpr std::int64_t kFresh = 1'000'000'000;  // four heartbeat periods
  for (const auto& e : h.echoes()) {
    if (e.host() != options.host) continue;
    if (h.send_time_ns() - e.received_ns() < kFresh) {
      claimed({e.machine().to_string(), e.pid(), e.started_ns()});
    }
    if (h.host() != master || e.pid() != self.pid || e.started_ns() != self.started_ns) continue;
    clock.add(e.sent_ns(), e.received_ns(), h.send_time_ns(), received_ns);
    if (clock.warning() != clock_over_limit) {
      clock_over_limit = !clock_over_limit;
      const auto estimate = clock.estimate();
      const double offset_ms = -static_cast<double>(estimate->offset_ns) / 1e6;  // this - master
      const std::string limit = limit_ms(graph.max_clock_offset_ms);
      log(clock_over_limit
              ? "clock offset to the master " + signed_ms(offset_ms) + ", above the graph's " +
                    limit +
                    " (lan.max_clock_offset_ms): this host's stamps disagree with the "
                    "master's and its people may be tracked twice; check its time service "
                    "(chronyc tracking)"
              : "clock offset to the master " + signed_ms(offset_ms) + ", back within " + limit);
    }
  }
  // Last: the join stops once a clock is heard, with the echoes above already read.
  heard_clocks[h.host().to_string()] = {h.origin_ns(), h.clock_speed(), false};
}

void HostRuntime::Impl::send_heartbeat(bool joining) {
  msg::Heartbeat h;
  h.header().stamp_ns(wall_now_ns());
  h.header().seq(heartbeat_counter);
  h.host(options.host);
  h.pid(static_cast<std::uint32_t>(getpid()));
  h.counter(heartbeat_counter++);
  {
    const std::lock_guard lock(clock_mutex);
    // Processes gone quiet are forgotten; two running one host are both echoed, so that each
    // learns of the other.
    const std::int64_t now = options.wall_clock();
    const std::int64_t forget_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(options.lost_after).count();
    std::erase_if(echoes, [&](const auto& e) { return now - e.second.received_ns > forget_ns; });
    for (const auto& [key, echo] : echoes) {
      if (h.echoes().size() >= 64) break;
      msg::HeartbeatEcho e;
      e.host(key.first);
      e.sent_ns(echo.sent_ns);
      e.received_ns(echo.received_ns);
      e.machine(echo.from.machine.substr(0, 64));
      e.pid(echo.from.pid);
      e.started_ns(echo.from.started_ns);
      h.echoes().push_back(e);
    }
  }
  h.machine(self.machine.substr(0, 64));
  h.started_ns(self.started_ns);
  h.origin_ns(run_origin_ns);
  h.clock_speed(options.clock.is_simulated() ? options.clock.speed() : 0);
  h.joining(joining);
  h.send_time_ns(options.wall_clock());
  heartbeat_writer->write(h);
}

double HostRuntime::Impl::clock_offset_ms() {
  if (options.host == master) return 0;
  const std::lock_guard lock(clock_mutex);
  const auto e = clock.estimate();
  // The exchange gives master - this host; the status reports this host - master.
  return e ? -static_cast<double>(e->offset_ns) / 1e6 : 0;
}

double HostRuntime::Impl::clock_jitter_ms() {
  if (options.host == master) return 0;
  const std::lock_guard lock(clock_mutex);
  const auto e = clock.estimate();
  return e ? static_cast<double>(e->jitter_ns) / 1e6 : 0;
}

msg::HostStatus HostRuntime::Impl::status() {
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
  s.clock_jitter_ms(clock_jitter_ms());
  s.machine(self.machine.substr(0, 128));
  s.pid(self.pid);
  s.started_ns(self.started_ns);
  s.version(options.version.substr(0, 32));
  s.graph_hash(options.graph_hash.substr(0, 16));
  s.participant(participant_guid);
  const std::int64_t cpu = host_detail::process_cpu_ns();
  if (dt_s > 0) s.cpu_percent(100.0 * static_cast<double>(cpu - last_process_cpu_ns) / 1e9 / dt_s);
  last_process_cpu_ns = cpu;
  s.rss_bytes(host_detail::resident_bytes());
  s.malformed_samples(lan->malformed_samples() +
                      (host_local ? host_local->malformed_samples() : 0));
  for (auto& slot : slots) {
    msg::ComponentStatus c;
    c.name(slot->def->name);
    c.type(slot->def->type);
    c.state(host_detail::to_msg(slot->state.load()));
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
      const auto intervals = st.intervals.take();
      p.interval_min_ms(intervals.min_ms);
      p.interval_max_ms(intervals.max_ms);
      p.interval_jitter_ms(intervals.jitter_ms);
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

void HostRuntime::Impl::publish_status() {
  const auto s = [&] {
    const std::lock_guard lock(status_mutex);
    return status();
  }();
  monitor->record_own(s, wall_now_ns());
  status_writer->write(s);
}

}  // namespace ptg::runtime
