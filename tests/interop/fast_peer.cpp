// Fast DDS side of the interop test: writes or reads interop samples through ptgraph's own DDS
// layer (graph/dds), on loopback only.
//   fast_peer writer|reader detections|tracks DOMAIN TOPIC COUNT TIMEOUT_MS
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "graph/dds/participant.hpp"
#include "tests/interop/formula.hpp"

namespace {

using namespace ptg;

void fill_header(msg::MessageHeader& h, std::uint32_t k, bool tracks) {
  h.stamp_ns(interop::stamp_ns(k));
  h.frame_id("world");
  h.seq(k);
  h.source(interop::source(tracks));
}

msg::Detections expected_detections(std::uint32_t k) {
  msg::Detections m;
  fill_header(m.header(), k, false);
  m.camera(interop::camera(k));
  for (std::uint32_t i = 0; i < interop::detection_count(k); ++i) {
    const auto v = interop::detection(k, i);
    msg::Detection d;
    d.index(v.index);
    d.centroid().x(v.cx);
    d.centroid().y(v.cy);
    d.centroid().z(v.cz);
    d.bottom().x(v.cx);
    d.bottom().y(v.cy);
    d.bottom().z(v.bz);
    d.top().x(v.cx);
    d.top().y(v.cy);
    d.top().z(v.tz);
    d.height_m(v.height);
    d.width_m(v.width);
    d.confidence(v.confidence);
    d.distance_m(v.distance);
    m.items().push_back(d);
  }
  return m;
}

msg::Tracks expected_tracks(std::uint32_t k) {
  msg::Tracks m;
  fill_header(m.header(), k, true);
  for (std::uint32_t i = 0; i < interop::track_count(k); ++i) {
    const auto v = interop::track(k, i);
    msg::Track t;
    t.id(v.id);
    t.state(static_cast<msg::TrackState>(v.state));
    t.position().x(v.px);
    t.position().y(v.py);
    t.position().z(v.pz);
    t.velocity().x(v.vx);
    t.velocity().y(v.vy);
    t.velocity().z(v.vz);
    t.position_covariance({v.cov[0], v.cov[1], v.cov[2], v.cov[3]});
    t.height_m(v.height);
    t.confidence(v.confidence);
    t.age_s(v.age);
    t.since_update_s(v.since_update);
    m.items().push_back(t);
  }
  return m;
}

msg::Detections expected(std::uint32_t k, const msg::Detections*) {
  return expected_detections(k);
}
msg::Tracks expected(std::uint32_t k, const msg::Tracks*) {
  return expected_tracks(k);
}

// Reliable, transient local: a late-matching reader still gets every sample.
constexpr dds::TopicQos kQos{.reliable = true, .depth = 1000, .transient_local = true};

template <class T>
int run(bool writer, std::uint32_t domain, const std::string& topic, std::uint32_t count,
        std::chrono::milliseconds timeout) {
  dds::Participant participant(dds::loopback_config(domain, "interop-fast"));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (writer) {
    auto w = participant.make_writer<T>(topic, kQos);
    while (w.matched_readers() == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        std::cerr << "fast writer: no reader matched\n";
        return 2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (std::uint32_t k = 0; k < count; ++k) {
      if (!w.write(expected(k, static_cast<const T*>(nullptr)))) {
        std::cerr << "fast writer: write " << k << " refused\n";
        return 1;
      }
    }
    if (!w.wait_for_acknowledgments(timeout)) {
      std::cerr << "fast writer: not every sample was acknowledged\n";
      return 1;
    }
    std::cout << "fast writer: wrote " << count << "\n";
    return 0;
  }
  std::mutex mutex;
  std::condition_variable cv;
  std::set<std::uint32_t> good;
  std::uint32_t bad = 0;
  auto r = participant.make_reader<T>(topic, kQos, [&](const T& m, const dds::SampleMeta&) {
    const auto k = static_cast<std::uint32_t>(m.header().seq());
    const bool ok = k < count && m == expected(k, static_cast<const T*>(nullptr));
    std::lock_guard lock(mutex);
    if (ok) {
      good.insert(k);
    } else {
      ++bad;
      std::cerr << "fast reader: sample seq " << k << " differs from the formula\n";
    }
    cv.notify_all();
  });
  std::unique_lock lock(mutex);
  cv.wait_until(lock, deadline, [&] { return good.size() == count; });
  lock.unlock();
  interop::let_acknowledgements_out();
  lock.lock();
  return interop::reader_verdict("fast reader", good.size(), count, bad);
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = interop::parse_peer_args(argc, argv);
  if (!args) return 2;
  const auto& a = *args;
  if (a.type == "detections")
    return run<msg::Detections>(a.writer, a.domain, a.topic, a.count, a.timeout);
  if (a.type == "tracks") return run<msg::Tracks>(a.writer, a.domain, a.topic, a.count, a.timeout);
  std::cerr << "fast_peer: unknown type " << a.type << "\n";
  return 2;
}
