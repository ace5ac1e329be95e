// ptg_bench_runtime: what the runtime costs, against bare Fast DDS in the same run.
//
//   ptg_bench_runtime [--seconds S] [--rounds N]   (defaults 3 s, 9 rounds)
//
// 1. Small messages, two processes on this host: round trip of a Probe (no payload) sent at
//    500 Hz and echoed back, through ptgraph (a pinger component on host a, util.relay on host
//    b, one HostRuntime per process) and through a bare Fast DDS writer/reader pair with the
//    same QoS (reliable, keep last 10) and transports (shared memory + UDP on loopback); N
//    rounds (default 9 of 3 s) alternate the cases. Printed: each round's ratio to the bare
//    pair, their median and range, and p50/p99 of all rounds' samples pooled.
// 2. 1920x1080 rgb8 frames (6,220,800 B): between components in one process (the runtime's
//    in-process delivery), and between two processes of one host through Fast DDS: a plain
//    write (data sharing, Fast DDS's default for a bounded type on one host), a loaned sample
//    (the frame copied into the writer's shared pool, no serialisation), the shared-memory
//    transport with data sharing off, and graph/dds as the runtime uses it.
//    Frames/s at full speed for S seconds, and latency from the frame's stamp to its reader.
// 3. FullHD across a veth link, between network namespaces: tools/bench/veth_bench.sh (root).
//
// Internal modes (the benchmark starts itself as the second process):
//   --echo DOMAIN PING PONG  bare Fast DDS echo of topic PING to topic PONG
// Round-trip rows: the bare pair; ptgraph end to end; ptgraph's host a against a bare echo;
// graph/dds (the DDS layer, no runtime) against a bare echo.
//   --host GRAPH HOST      run HOST of GRAPH with the builtin components
//   --sink DOMAIN MODE S   count frames for S seconds, print "frames N p50 X p99 Y"
//   --ptg-sink DOMAIN S    the same through graph/dds
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/dds/reference.hpp"
#include "graph/process/child_process.hpp"
#include "graph/runtime/clock.hpp"
#include "graph/runtime/host_runtime.hpp"
#include "idl/fastdds/plain.h"
#include "idl/fastdds/system.h"

namespace {

namespace reference = ptg::dds::reference;
using ptg::runtime::wall_now_ns;
using reference::FrameMode;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kFrameBytes = std::size_t{1920} * 1080 * 3;

struct Quantiles {
  std::size_t count = 0;
  double p50_us = 0;
  double p99_us = 0;
};

Quantiles quantiles(std::vector<double> us) {
  Quantiles q;
  q.count = us.size();
  if (us.empty()) return q;
  std::sort(us.begin(), us.end());
  q.p50_us = us[us.size() / 2];
  q.p99_us = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  return q;
}

// A camera driver's frame buffer: one FullHD rgb8 frame of varied bytes.
std::vector<std::uint8_t> camera_buffer() {
  std::vector<std::uint8_t> camera(kFrameBytes);
  for (std::size_t i = 0; i < camera.size(); ++i) camera[i] = static_cast<std::uint8_t>(i * 31);
  return camera;
}

// --- bare Fast DDS (graph/dds/reference) ----------------------------------------------------

int run_bare_echo(std::uint32_t domain, const std::string& in, const std::string& out) {
  reference::echo_probes(domain, in, out, 3600);  // killed by the parent long before
  return 0;
}

// Round-trip times in microseconds, one per probe that came back while measuring.
using Samples = std::vector<double>;

Samples bare_round_trip(std::uint32_t domain, const std::string& self, double seconds) {
  ptg::graph::ChildProcess echo(
      {.executable = self,
       .args = {"--echo", std::to_string(domain), "bench/ping", "bench/pong"},
       .output = std::nullopt});
  return reference::probe_round_trips_us(domain, "bench/ping", "bench/pong", 2000, seconds);
}

// --- through ptgraph --------------------------------------------------------------------------

struct PingResults {
  std::mutex mutex;
  std::vector<double> rtt_us;
  std::atomic<bool> measuring{false};
};

// Times the return of each Probe of a util.probe_source: now minus its sent_ns.
class PongTimer final : public ptg::component::Component {
 public:
  PongTimer(ptg::component::Setup& setup, PingResults& results) {
    setup.on<ptg::msg::Probe>(
        "pong", [&results](const ptg::msg::Probe& p, ptg::component::Context&) {
          if (!results.measuring.load()) return;
          const std::lock_guard lock(results.mutex);
          results.rtt_us.push_back(static_cast<double>(wall_now_ns() - p.sent_ns()) / 1e3);
        });
  }
};

ptg::component::Registry bench_registry(PingResults& results) {
  ptg::component::Registry r;
  for (const auto& c : ptg::component::builtin_registry().contracts()) r.add(c);
  r.add(ptg::component::Contract("bench.pong_timer", "round-trip time of returning probes")
            .input("pong", "Probe", "the echo")
            .inline_handlers()
            .implementation(
                [&results](ptg::component::Setup& s) -> std::unique_ptr<ptg::component::Component> {
                  return std::make_unique<PongTimer>(s, results);
                }));
  return r;
}

std::filesystem::path write_graph(const std::string& text, const std::string& name) {
  auto file = std::filesystem::temp_directory_path() /
              ("ptg_bench_" + name + "_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file) << text;
  return file;
}

ptg::runtime::HostOptions quiet_options(const std::string& host) {
  ptg::runtime::HostOptions o;
  o.host = host;
  o.participant = ptg::dds::loopback_config(0, "bench");
  o.join_window = std::chrono::milliseconds(0);  // the runtime's speed, not its start
  o.log = [](const std::string&) {};
  return o;
}

int run_host(const std::string& graph_file, const std::string& host) {
  PingResults unused;
  const auto registry = bench_registry(unused);
  const auto c = ptg::graph::check_graph_file(graph_file, registry);
  if (c.diagnostics.has_errors()) {
    std::cerr << c.diagnostics.format();
    return 2;
  }
  ptg::runtime::HostRuntime runtime(c.graph, quiet_options(host));
  runtime.start();
  std::this_thread::sleep_for(std::chrono::seconds(3600));  // killed by the parent
  return 0;
}

// `bare_echo`: the echo is a bare Fast DDS process instead of util.relay in a HostRuntime, to
// tell the pinger's share of the cost from the relay's.
Samples ptgraph_round_trip(std::uint32_t domain, const std::string& self, double seconds,
                           bool bare_echo) {
  const auto file = write_graph(
      "graph: bench_ping\ndds: { domain: " + std::to_string(domain) +
          " }\nhosts: [a, b]\ncomponents:\n"
          "  source: { type: util.probe_source, host: a, params: { rate_hz: 500 },\n"
          "            outputs: { probes: bench/ping } }\n"
          "  relay: { type: util.relay, host: b,\n"
          "           inputs: { in: bench/ping }, outputs: { out: bench/pong } }\n"
          "  timer: { type: bench.pong_timer, host: a, inputs: { pong: bench/pong } }\n",
      "ping");
  PingResults results;
  const auto registry = bench_registry(results);
  const auto c = ptg::graph::check_graph_file(file, registry);
  if (c.diagnostics.has_errors()) {
    std::cerr << c.diagnostics.format();
    return {};
  }
  const std::vector<std::string> echo_args = {
      "--echo", std::to_string(domain), "ptg/bench_ping/bench/ping", "ptg/bench_ping/bench/pong"};
  const std::vector<std::string> host_args = {"--host", file.string(), "b"};
  ptg::graph::ChildProcess b(
      {.executable = self, .args = bare_echo ? echo_args : host_args, .output = std::nullopt});
  {
    ptg::runtime::HostRuntime a(c.graph, quiet_options("a"));
    a.start();
    // Discovery of both directions, then one second of warm-up.
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    results.measuring.store(true);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    results.measuring.store(false);
  }
  std::filesystem::remove(file);
  const std::lock_guard lock(results.mutex);
  return results.rtt_us;
}

// graph/dds alone, no HostRuntime: a plain thread writes through dds::Participant, a
// dds::Reader times the echo (to tell the DDS layer's share from the runtime's).
Samples graph_dds_round_trip(std::uint32_t domain, const std::string& self, double seconds) {
  ptg::graph::ChildProcess echo({.executable = self,
                                 .args = {"--echo", std::to_string(domain), "dds/ping", "dds/pong"},
                                 .output = std::nullopt});
  ptg::dds::Participant p(ptg::dds::loopback_config(domain, "bench"));
  const ptg::dds::TopicQos qos{.reliable = true, .depth = 10, .transient_local = false};
  std::mutex mutex;
  std::vector<double> rtt_us;
  std::atomic<bool> measuring{false};
  auto reader = p.make_reader<ptg::msg::Probe>(
      "dds/pong", qos, [&](const ptg::msg::Probe& m, const ptg::dds::SampleMeta&) {
        if (!measuring.load()) return;
        const std::lock_guard lock(mutex);
        rtt_us.push_back(static_cast<double>(wall_now_ns() - m.sent_ns()) / 1e3);
      });
  auto writer = p.make_writer<ptg::msg::Probe>("dds/ping", qos);
  for (int i = 0; i < 1000 && (writer.matched_readers() == 0 || reader.matched_writers() == 0);
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto start = Clock::now();
  auto next = Clock::now();
  std::uint64_t index = 0;
  while (Clock::now() - start < std::chrono::duration<double>(seconds + 1)) {
    measuring.store(Clock::now() - start > std::chrono::seconds(1));
    ptg::msg::Probe m;
    m.index(index++);
    m.sent_ns(wall_now_ns());
    writer.write(m);
    next += std::chrono::microseconds(2000);
    std::this_thread::sleep_until(next);
  }
  measuring.store(false);
  const std::lock_guard lock(mutex);
  return rtt_us;
}

// --- FullHD frames ----------------------------------------------------------------------------

// What a frame sink saw: latency from each frame's stamp, and a checksum so that the frames are
// really read. Printed as one line the parent parses (read_frame_result).
class FrameLog {
 public:
  void add(std::int64_t stamp_ns, std::uint8_t sample_byte) {
    const std::lock_guard lock(mutex_);
    checksum_ += sample_byte;
    latency_us_.push_back(static_cast<double>(wall_now_ns() - stamp_ns) / 1e3);
  }
  void print() {
    const std::lock_guard lock(mutex_);
    const auto q = quantiles(latency_us_);
    std::printf("frames %zu p50 %.1f p99 %.1f checksum %llu\n", q.count, q.p50_us, q.p99_us,
                static_cast<unsigned long long>(checksum_));
    std::fflush(stdout);
  }

 private:
  std::mutex mutex_;
  std::vector<double> latency_us_;
  std::uint64_t checksum_ = 0;
};

struct FrameResult {
  double frames_per_s = 0;
  double written_per_s = 0;
  double write_us = 0;  // median time in write() (or loan + fill + write)
  Quantiles latency;
};

// The sink's line, with the writer's own counts.
FrameResult read_frame_result(const std::filesystem::path& sink_output, std::uint64_t written,
                              double elapsed_s, const std::vector<double>& write_us) {
  std::ifstream in(sink_output);
  std::string word;
  FrameResult r;
  in >> word >> r.latency.count >> word >> r.latency.p50_us >> word >> r.latency.p99_us;
  std::filesystem::remove(sink_output);
  r.frames_per_s = static_cast<double>(r.latency.count) / elapsed_s;
  r.written_per_s = static_cast<double>(written) / elapsed_s;
  r.write_us = quantiles(write_us).p50_us;
  return r;
}

int run_frame_sink(std::uint32_t domain, const std::string& mode, double seconds) {
  FrameLog log;
  reference::take_frames(
      domain, reference::frame_mode(mode), seconds,
      [&log](std::int64_t stamp_ns, std::uint8_t pixel) { log.add(stamp_ns, pixel); });
  log.print();
  return 0;
}

FrameResult bare_frames(std::uint32_t domain, const std::string& self, FrameMode mode,
                        double seconds) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("ptg_bench_sink_" + std::to_string(getpid()) + ".txt");
  ptg::graph::ChildProcess sink(
      {.executable = self,
       .args = {"--sink", std::to_string(domain), reference::frame_mode_name(mode),
                std::to_string(seconds + 3)},
       .output = out});
  // A source image, as a camera driver's buffer would be.
  const auto camera = camera_buffer();
  const auto w = reference::write_frames(domain, mode, camera, seconds);
  sink.wait_for(std::chrono::seconds(30));
  return read_frame_result(out, w.written, w.elapsed_s, w.write_us);
}

// The same through graph/dds, as the runtime binds a host-local topic of a heavy type (a
// shared-memory-only participant; loans for plain types).
ptg::dds::ParticipantConfig host_only(std::uint32_t domain) {
  auto c = ptg::dds::loopback_config(domain, "bench");
  c.reach = ptg::dds::Reach::kHost;
  return c;
}
constexpr ptg::dds::TopicQos kFrameQos{.reliable = false, .depth = 2, .transient_local = false};

int run_ptg_frame_sink(std::uint32_t domain, double seconds) {
  ptg::dds::Participant p(host_only(domain));
  FrameLog log;
  auto reader = p.make_reader<ptg::msg::ImageRgb8FullHd>(
      "bench/frames", kFrameQos,
      [&](const ptg::msg::ImageRgb8FullHd& image, const ptg::dds::SampleMeta&) {
        // What the runtime does with each sample: one shared copy for the readers in process.
        auto shared = std::make_shared<const ptg::msg::ImageRgb8FullHd>(image);
        log.add(shared->header().stamp_ns(), shared->data()[kFrameBytes / 2]);
      });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  log.print();
  return 0;
}

FrameResult ptg_frames(std::uint32_t domain, const std::string& self, double seconds) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("ptg_bench_ptgsink_" + std::to_string(getpid()) + ".txt");
  ptg::graph::ChildProcess sink(
      {.executable = self,
       .args = {"--ptg-sink", std::to_string(domain), std::to_string(seconds + 3)},
       .output = out});
  ptg::dds::Participant p(host_only(domain));
  auto writer = p.make_writer<ptg::msg::ImageRgb8FullHd>("bench/frames", kFrameQos);
  for (int i = 0; i < 500 && writer.matched_readers() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto camera = camera_buffer();
  auto image = std::make_unique<ptg::msg::ImageRgb8FullHd>();
  std::vector<double> write_us;
  std::uint64_t written = 0;
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    const auto t0 = Clock::now();
    // A component fills its frame from the camera, the runtime's writer copies it on.
    std::memcpy(image->data().data(), camera.data(), kFrameBytes);
    image->header().seq(written);
    image->header().stamp_ns(wall_now_ns());
    writer.write(*image);
    write_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    ++written;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  sink.wait_for(std::chrono::seconds(30));
  return read_frame_result(out, written, elapsed, write_us);
}

// Frames between two components of one process: the runtime's in-process delivery.
struct LocalFrames {
  std::mutex mutex;
  std::vector<double> latency_us;
  std::atomic<std::uint64_t> frames{0};
};

class FramePump final : public ptg::component::Component {
 public:
  explicit FramePump(ptg::component::Setup& setup) {
    for (auto& f : pool_) f = std::make_shared<ptg::msg::ImageRgb8FullHd>();
    setup.every(std::chrono::microseconds(1000),
                [this](ptg::component::TimeNs, ptg::component::Context& ctx) {
                  // A camera's ring of buffers: reuse one that no reader holds any more.
                  for (auto& f : pool_) {
                    if (f.use_count() != 1) continue;
                    f->header().stamp_ns(wall_now_ns());
                    ctx.emit("image", f);
                    return;
                  }
                });
  }

 private:
  std::array<std::shared_ptr<ptg::msg::ImageRgb8FullHd>, 4> pool_;
};

class FrameCount final : public ptg::component::Component {
 public:
  FrameCount(ptg::component::Setup& setup, LocalFrames& out) {
    setup.on<ptg::msg::ImageRgb8FullHd>(
        "image", [&out](const ptg::msg::ImageRgb8FullHd& image, ptg::component::Context&) {
          out.frames.fetch_add(1);
          const std::lock_guard lock(out.mutex);
          out.latency_us.push_back(static_cast<double>(wall_now_ns() - image.header().stamp_ns()) /
                                   1e3);
        });
  }
};

FrameResult in_process_frames(double seconds) {
  LocalFrames out;
  ptg::component::Registry r;
  r.add(ptg::component::Contract("bench.frame_pump", "FullHD frames at 1 kHz")
            .output("image", "ImageRgb8FullHd", ptg::component::traffic::fixed(6220992, 1000), "")
            .implementation<FramePump>());
  r.add(ptg::component::Contract("bench.frame_count", "counts frames")
            .input("image", "ImageRgb8FullHd", "")
            .implementation(
                [&out](ptg::component::Setup& s) -> std::unique_ptr<ptg::component::Component> {
                  return std::make_unique<FrameCount>(s, out);
                }));
  const auto file =
      write_graph("graph: bench_frames\ndds: { domain: " + std::to_string(200 + getpid() % 30) +
                      " }\nhosts: [h]\nlan: { budget_mbps: 1000000 }\ncomponents:\n"
                      "  pump: { type: bench.frame_pump, host: h, outputs: { image: frames } }\n"
                      "  count: { type: bench.frame_count, host: h, inputs: { image: frames } }\n",
                  "frames");
  const auto c = ptg::graph::check_graph_file(file, r);
  std::filesystem::remove(file);
  if (c.diagnostics.has_errors()) {
    std::cerr << c.diagnostics.format();
    return {};
  }
  ptg::runtime::HostRuntime host(c.graph, quiet_options("h"));
  host.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  {
    const std::lock_guard lock(out.mutex);
    out.latency_us.clear();
  }
  const auto before = out.frames.load();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const auto frames = out.frames.load() - before;
  host.stop();
  FrameResult result;
  result.frames_per_s = static_cast<double>(frames) / seconds;
  const std::lock_guard lock(out.mutex);
  result.latency = quantiles(out.latency_us);
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 4 && args[0] == "--echo") {
    return run_bare_echo(static_cast<std::uint32_t>(std::stoul(args[1])), args[2], args[3]);
  }
  if (args.size() == 3 && args[0] == "--host") return run_host(args[1], args[2]);
  if (args.size() == 3 && args[0] == "--ptg-sink") {
    return run_ptg_frame_sink(static_cast<std::uint32_t>(std::stoul(args[1])), std::stod(args[2]));
  }
  if (args.size() == 4 && args[0] == "--sink") {
    return run_frame_sink(static_cast<std::uint32_t>(std::stoul(args[1])), args[2],
                          std::stod(args[3]));
  }
  double seconds = 3;
  int rounds = 9;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--seconds" && i + 1 < args.size()) {
      seconds = std::stod(args[++i]);
    } else if (args[i] == "--rounds" && i + 1 < args.size()) {
      rounds = std::max(1, std::stoi(args[++i]));
    } else {
      std::cerr << "usage: ptg_bench_runtime [--seconds S] [--rounds N]\n";
      return 1;
    }
  }
  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  const auto domain = static_cast<std::uint32_t>(20 + getpid() % 40);

  std::printf("ptg_bench_runtime: %u cores, %.0f s per case\n", std::thread::hardware_concurrency(),
              seconds);
  std::printf("\n1. Probe round trip between two processes of this host, 500 Hz\n");
  // Rounds alternate the cases so that the machine's drift (other processes, frequency, a
  // virtual machine's neighbours) touches each alike. Each round's ratio is printed; the summary
  // gives their median and range, and the quantiles of every sample of all rounds pooled.
  std::printf("  %-5s %-44s %8s %10s %10s %8s\n", "round", "case", "samples", "p50 us", "p99 us",
              "x ref");
  constexpr std::array<const char*, 4> kCases = {
      "bare Fast DDS writer/reader (reference)", "ptgraph: source -> relay -> timer",
      "ptgraph source, timer -> bare Fast DDS echo", "graph/dds writer/reader -> bare echo"};
  std::array<Samples, kCases.size()> pooled;
  std::array<std::vector<double>, kCases.size()> ratios;
  for (int round = 0; round < rounds; ++round) {
    const auto d = domain + 10 * static_cast<std::uint32_t>(round);
    const std::array<Samples, kCases.size()> samples = {
        bare_round_trip(d, self, seconds), ptgraph_round_trip(d + 1, self, seconds, false),
        ptgraph_round_trip(d + 5, self, seconds, true), graph_dds_round_trip(d + 7, self, seconds)};
    const auto bare = quantiles(samples[0]);
    for (std::size_t c = 0; c < kCases.size(); ++c) {
      const auto q = quantiles(samples[c]);
      const double ratio = bare.p50_us > 0 ? q.p50_us / bare.p50_us : 0;
      ratios[c].push_back(ratio);
      pooled[c].insert(pooled[c].end(), samples[c].begin(), samples[c].end());
      std::printf("  %-5s %-44s %8zu %10.1f %10.1f %8.2f\n",
                  c == 0 ? std::to_string(round + 1).c_str() : "", kCases[c], q.count, q.p50_us,
                  q.p99_us, ratio);
    }
  }
  std::printf("\n  %-44s %9s %9s %9s %9s %9s %12s\n", "all rounds", "p50 us", "p99 us", "x p50",
              "x p99", "median x", "range x");
  const auto reference_q = quantiles(pooled[0]);
  for (std::size_t c = 0; c < kCases.size(); ++c) {
    const auto q = quantiles(pooled[c]);
    auto r = ratios[c];
    std::sort(r.begin(), r.end());
    std::printf("  %-44s %9.1f %9.1f %9.2f %9.2f %9.2f %5.2f-%-5.2f\n", kCases[c], q.p50_us,
                q.p99_us, reference_q.p50_us > 0 ? q.p50_us / reference_q.p50_us : 0,
                reference_q.p99_us > 0 ? q.p99_us / reference_q.p99_us : 0, r[r.size() / 2],
                r.front(), r.back());
  }

  std::printf("\n2. 1920x1080 rgb8 frames (6,220,800 B)\n");
  std::printf("  %-44s %9s %9s %10s %10s %10s\n", "case", "written/s", "frames/s", "write us",
              "p50 us", "p99 us");
  const auto local = in_process_frames(seconds);
  std::printf("  %-44s %9s %9.0f %10s %10.1f %10.1f\n", "one process: ptgraph in-process", "-",
              local.frames_per_s, "-", local.latency.p50_us, local.latency.p99_us);
  for (const auto mode : {FrameMode::kWrite, FrameMode::kLoan, FrameMode::kShmTransport}) {
    const auto r = bare_frames(domain + 2 + static_cast<std::uint32_t>(mode), self, mode, seconds);
    const char* name = mode == FrameMode::kWrite  ? "two processes: write(), data sharing"
                       : mode == FrameMode::kLoan ? "two processes: loaned sample"
                                                  : "two processes: shm transport, no sharing";
    std::printf("  %-44s %9.0f %9.0f %10.1f %10.1f %10.1f\n", name, r.written_per_s, r.frames_per_s,
                r.write_us, r.latency.p50_us, r.latency.p99_us);
  }
  {
    const auto r = ptg_frames(domain + 9, self, seconds);
    std::printf("  %-44s %9.0f %9.0f %10.1f %10.1f %10.1f\n", "two processes: ptgraph graph/dds",
                r.written_per_s, r.frames_per_s, r.write_us, r.latency.p50_us, r.latency.p99_us);
  }
  std::printf(
      "\nFrames are best effort, keep last 2 (the sensor-stream QoS); 'frames/s' counts\n"
      "what the reader took, 'write us' the writer's median time per frame including\n"
      "the copy from the camera buffer.\n");
  return 0;
}
