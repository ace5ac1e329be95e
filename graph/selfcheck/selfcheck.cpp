#include "graph/selfcheck/selfcheck.hpp"

#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <ostream>
#include <thread>
#include <vector>

#include "graph/dds/participant.hpp"
#include "graph/process/child_process.hpp"
#include "idl/msgs/header.hpp"

namespace ptg::graph {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Same-host edges use shared memory only (DESIGN section 4): so does the self-check.
dds::ParticipantConfig host_config(std::uint32_t domain, const std::string& name) {
  dds::ParticipantConfig config;
  config.domain = domain;
  config.name = name;
  config.reach = dds::Reach::kHost;
  return config;
}

// Transient local: "matched" on the writer's side does not mean the reader has matched the
// writer yet, and a volatile reader drops what was written before it did.
constexpr dds::TopicQos kQos{.reliable = true, .depth = 100000, .transient_local = true};

template <class Pred>
bool wait_until(std::chrono::milliseconds timeout, Pred pred) {
  const auto deadline = Clock::now() + timeout;
  while (!pred()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace

int run_selfcheck(const SelfCheckOptions& options, std::ostream& out) {
  const auto pid = static_cast<std::uint32_t>(getpid());
  const std::uint32_t domain = options.domain != 0 ? options.domain : 100 + pid % 100;
  const std::string topic = "ptg/selfcheck/" + std::to_string(pid);
  out << "selfcheck: domain " << domain << ", topics " << topic << "/{ping,pong}, "
      << options.messages << " messages, shared-memory transport\n";

  // Started before this process opens any DDS resource, so that it inherits none of them.
  ChildProcess echo({.executable = options.executable,
                     .args = {"selfcheck", "--echo", "--domain", std::to_string(domain), "--topic",
                              topic, "--messages", std::to_string(options.messages), "--timeout-ms",
                              std::to_string(options.timeout.count())},
                     .output = std::nullopt});
  const auto echo_pid = static_cast<std::uint32_t>(echo.pid());

  dds::Participant participant(host_config(domain, "ptgraph-selfcheck"));
  std::mutex mutex;
  std::condition_variable cv;
  std::map<std::uint64_t, std::int64_t> sent_at;  // counter -> send time
  std::vector<double> rtt_ms;
  std::vector<std::string> errors;

  auto pong = participant.make_reader<msg::Heartbeat>(
      topic + "/pong", kQos, [&](const msg::Heartbeat& m, const dds::SampleMeta&) {
        const auto received = now_ns();
        std::lock_guard lock(mutex);
        const auto it = sent_at.find(m.counter());
        if (it == sent_at.end()) {
          errors.push_back("echo of unknown or repeated counter " + std::to_string(m.counter()));
        } else if (it->second != m.send_time_ns()) {
          errors.push_back("echo of counter " + std::to_string(m.counter()) +
                           " carries send time " + std::to_string(m.send_time_ns()) + ", sent " +
                           std::to_string(it->second));
          sent_at.erase(it);
        } else if (m.pid() != echo_pid || m.host() != "echo") {
          errors.push_back("echo of counter " + std::to_string(m.counter()) + " from pid " +
                           std::to_string(m.pid()) + " host '" + m.host().to_string() +
                           "', expected the echo process " + std::to_string(echo_pid));
          sent_at.erase(it);
        } else {
          rtt_ms.push_back(static_cast<double>(received - it->second) / 1e6);
          sent_at.erase(it);
        }
        cv.notify_all();
      });
  auto ping = participant.make_writer<msg::Heartbeat>(topic + "/ping", kQos);

  if (!wait_until(options.timeout,
                  [&] { return ping.matched_readers() > 0 && pong.matched_writers() > 0; })) {
    out << "selfcheck: FAILED: the echo process (pid " << echo_pid << ") was not discovered within "
        << options.timeout.count() << " ms\n";
    return 1;
  }

  // One ping at a time, so that the round trip is the transport's, not a queue's.
  msgs::Stamper stamper("selfcheck", "none");
  std::uint32_t sent = 0;
  for (std::uint32_t i = 0; i < options.messages; ++i, ++sent) {
    msg::Heartbeat m;
    m.host("ping");
    m.pid(pid);
    m.counter(i);
    {
      std::lock_guard lock(mutex);
      m.send_time_ns(now_ns());
      sent_at[i] = m.send_time_ns();
    }
    stamper.stamp(m, m.send_time_ns());
    if (!ping.write(m)) {
      out << "selfcheck: FAILED: DDS refused ping " << i << "\n";
      return 1;
    }
    std::unique_lock lock(mutex);
    if (!cv.wait_for(lock, options.timeout, [&] { return !sent_at.contains(i); })) {
      ++sent;
      break;  // the first lost ping ends the check
    }
  }
  const int echo_status = echo.wait_for(options.timeout).value_or(-1);

  std::lock_guard lock(mutex);
  for (const auto& e : errors) out << "selfcheck: wrong echo: " << e << "\n";
  if (!sent_at.empty()) {
    out << "selfcheck: FAILED: ping " << sent_at.begin()->first << " never came back within "
        << options.timeout.count() << " ms (" << sent << " of " << options.messages << " sent)\n";
    return 1;
  }
  if (!errors.empty()) return 1;
  if (echo_status != 0) {
    out << "selfcheck: FAILED: the echo process ended with status " << echo_status << "\n";
    return 1;
  }
  std::sort(rtt_ms.begin(), rtt_ms.end());
  out << "selfcheck: OK: " << rtt_ms.size() << "/" << options.messages
      << " messages went to process " << echo_pid << " and back intact; round trip median "
      << rtt_ms[rtt_ms.size() / 2] << " ms, max " << rtt_ms.back() << " ms\n";
  return 0;
}

int run_selfcheck_echo(std::uint32_t domain, const std::string& topic, std::uint32_t messages,
                       std::chrono::milliseconds timeout, std::ostream& out) {
  dds::Participant participant(host_config(domain, "ptgraph-selfcheck-echo"));
  auto pong = participant.make_writer<msg::Heartbeat>(topic + "/pong", kQos);
  std::mutex mutex;
  std::condition_variable cv;
  std::uint32_t echoed = 0;
  const auto pid = static_cast<std::uint32_t>(getpid());
  auto ping = participant.make_reader<msg::Heartbeat>(
      topic + "/ping", kQos, [&](const msg::Heartbeat& m, const dds::SampleMeta&) {
        msg::Heartbeat reply = m;
        reply.host("echo");
        reply.pid(pid);
        // A pong written before the pinger's reader matched would be lost: wait for it.
        wait_until(timeout, [&] { return pong.matched_readers() > 0; });
        const bool ok = pong.write(reply);
        std::lock_guard lock(mutex);
        echoed += ok ? 1 : 0;
        cv.notify_all();
      });
  std::unique_lock lock(mutex);
  const bool done = cv.wait_for(lock, timeout, [&] { return echoed >= messages; });
  if (!done) {
    out << "selfcheck echo: echoed " << echoed << " of " << messages << " before the timeout\n";
    return 1;
  }
  lock.unlock();
  // Reliable delivery must finish before the writer goes away.
  if (!pong.wait_for_acknowledgments(timeout)) {
    out << "selfcheck echo: the pinger did not acknowledge every echo\n";
    return 1;
  }
  return 0;
}

}  // namespace ptg::graph
