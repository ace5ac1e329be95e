// Health: heartbeats every 250 ms with the echoes that measure clock offsets against the master,
// and the 1 Hz HostStatus (per component state, CPU time, errors, restarts, skipped ticks; per
// port rates, bytes, drops and latency).
#include "graph/runtime/host_runtime_impl.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>

namespace ptg::runtime {

namespace host_detail {

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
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

void HostRuntime::Impl::on_heartbeat(const msg::Heartbeat& h,
                                     std::int64_t /*monitor_received_ns*/) {
  const std::int64_t received_ns = options.wall_clock();
  const std::lock_guard lock(clock_mutex);
  echoes[h.host().to_string()] = {h.send_time_ns(), received_ns};
  if (h.host() != master) return;
  for (const auto& e : h.echoes()) {
    if (e.host() != options.host) continue;
    clock.add(e.sent_ns(), e.received_ns(), h.send_time_ns(), received_ns);
  }
}

void HostRuntime::Impl::send_heartbeat() {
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

double HostRuntime::Impl::clock_offset_ms() {
  if (options.host == master) return 0;
  const std::lock_guard lock(clock_mutex);
  const auto e = clock.estimate();
  // The exchange gives master - this host; the status reports this host - master.
  return e ? -static_cast<double>(e->offset_ns) / 1e6 : 0;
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
