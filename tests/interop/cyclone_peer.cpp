// Cyclone DDS side of the interop test, on Cyclone's C API and idlc's C types, independent of
// Fast DDS and of ptgraph's C++ message classes. Loopback only, unicast discovery.
//   cyclone_peer writer|reader detections|tracks DOMAIN TOPIC COUNT TIMEOUT_MS
#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "idl/cyclone/perception.h"
#include "tests/interop/formula.hpp"

namespace {

using namespace ptg;

// Large samples from Fast DDS need a bigger receive buffer (DEPENDENCIES.md); XCDR1 is the
// default and must stay so for Fast DDS to read us.
constexpr const char* kConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/>"
    "</Peers><SPDPInterval>500ms</SPDPInterval></Discovery>"
    "<Internal><SocketReceiveBufferSize min=\"4MB\"/></Internal></Domain></CycloneDDS>";

void copy_text(char* out, std::size_t capacity, const std::string& s) {
  std::strncpy(out, s.c_str(), capacity - 1);
  out[capacity - 1] = '\0';
}

void fill_header(ptg_msg_MessageHeader& h, std::uint32_t k, bool tracks) {
  h.stamp_ns = interop::stamp_ns(k);
  copy_text(h.frame_id, sizeof h.frame_id, "world");
  h.seq = k;
  copy_text(h.source, sizeof h.source, interop::source(tracks));
}

std::string check_header(const ptg_msg_MessageHeader& h, std::uint32_t k, bool tracks) {
  if (h.stamp_ns != interop::stamp_ns(k)) return "header.stamp_ns";
  if (std::string(h.frame_id) != "world") return "header.frame_id";
  if (std::string(h.source) != interop::source(tracks)) return "header.source";
  return "";
}

// Values are compared exactly: both sides compute them with the same IEEE arithmetic.
struct DetectionsType {
  using Sample = ptg_msg_Detections;
  static const dds_topic_descriptor_t* descriptor() { return &ptg_msg_Detections_desc; }
  struct Storage {
    Sample sample{};
    std::vector<ptg_msg_Detection> items;
  };
  static void fill(Storage& s, std::uint32_t k) {
    fill_header(s.sample.header, k, false);
    copy_text(s.sample.camera, sizeof s.sample.camera, interop::camera(k));
    s.items.resize(interop::detection_count(k));
    for (std::uint32_t i = 0; i < s.items.size(); ++i) {
      const auto v = interop::detection(k, i);
      s.items[i] = {v.index, {v.cx, v.cy, v.cz}, {v.cx, v.cy, v.bz}, {v.cx, v.cy, v.tz}, v.height,
                    v.width, v.confidence,       v.distance};
    }
    s.sample.items._buffer = s.items.data();
    s.sample.items._length = s.sample.items._maximum = static_cast<std::uint32_t>(s.items.size());
    s.sample.items._release = false;
  }
  static std::string check(const Sample& m, std::uint32_t k) {
    if (auto e = check_header(m.header, k, false); !e.empty()) return e;
    if (std::string(m.camera) != interop::camera(k)) return "camera";
    if (m.items._length != interop::detection_count(k)) return "items length";
    for (std::uint32_t i = 0; i < m.items._length; ++i) {
      const auto& d = m.items._buffer[i];
      const auto v = interop::detection(k, i);
      if (d.index != v.index || d.centroid.x != v.cx || d.centroid.y != v.cy ||
          d.centroid.z != v.cz || d.bottom.z != v.bz || d.top.z != v.tz || d.height_m != v.height ||
          d.width_m != v.width || d.confidence != v.confidence || d.distance_m != v.distance) {
        return "items[" + std::to_string(i) + "]";
      }
    }
    return "";
  }
};

struct TracksType {
  using Sample = ptg_msg_Tracks;
  static const dds_topic_descriptor_t* descriptor() { return &ptg_msg_Tracks_desc; }
  struct Storage {
    Sample sample{};
    std::vector<ptg_msg_Track> items;
  };
  static void fill(Storage& s, std::uint32_t k) {
    fill_header(s.sample.header, k, true);
    s.items.resize(interop::track_count(k));
    for (std::uint32_t i = 0; i < s.items.size(); ++i) {
      const auto v = interop::track(k, i);
      auto& t = s.items[i];
      t.id = v.id;
      t.state = static_cast<ptg_msg_TrackState>(v.state);
      t.position = {v.px, v.py, v.pz};
      t.velocity = {v.vx, v.vy, v.vz};
      for (int c = 0; c < 4; ++c) t.position_covariance[c] = v.cov[c];
      t.height_m = v.height;
      t.confidence = v.confidence;
      t.age_s = v.age;
      t.since_update_s = v.since_update;
    }
    s.sample.items._buffer = s.items.data();
    s.sample.items._length = s.sample.items._maximum = static_cast<std::uint32_t>(s.items.size());
    s.sample.items._release = false;
  }
  static std::string check(const Sample& m, std::uint32_t k) {
    if (auto e = check_header(m.header, k, true); !e.empty()) return e;
    if (m.items._length != interop::track_count(k)) return "items length";
    for (std::uint32_t i = 0; i < m.items._length; ++i) {
      const auto& t = m.items._buffer[i];
      const auto v = interop::track(k, i);
      bool same = t.id == v.id && static_cast<std::uint32_t>(t.state) == v.state &&
                  t.position.x == v.px && t.position.y == v.py && t.position.z == v.pz &&
                  t.velocity.x == v.vx && t.velocity.y == v.vy && t.velocity.z == v.vz &&
                  t.height_m == v.height && t.confidence == v.confidence && t.age_s == v.age &&
                  t.since_update_s == v.since_update;
      for (int c = 0; c < 4; ++c) same = same && t.position_covariance[c] == v.cov[c];
      if (!same) return "items[" + std::to_string(i) + "]";
    }
    return "";
  }
};

// Every Cyclone entity of the process, deleted on every path.
class CycloneSession {
 public:
  explicit CycloneSession(std::uint32_t domain) {
    domain_ = dds_create_domain(domain, kConfig);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    qos_ = dds_create_qos();
    dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, 1000);
  }
  ~CycloneSession() {
    dds_delete_qos(qos_);
    dds_delete(participant_);
    dds_delete(domain_);
  }
  CycloneSession(const CycloneSession&) = delete;
  CycloneSession& operator=(const CycloneSession&) = delete;
  bool ok() const { return domain_ > 0 && participant_ > 0; }
  dds_entity_t participant() const { return participant_; }
  const dds_qos_t* qos() const { return qos_; }

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_qos_t* qos_ = nullptr;
};

template <class Type>
int run(bool writer, std::uint32_t domain, const std::string& topic_name, std::uint32_t count,
        std::chrono::milliseconds timeout) {
  CycloneSession session(domain);
  if (!session.ok()) {
    std::cerr << "cyclone: cannot create the participant\n";
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(session.participant(), Type::descriptor(),
                                              topic_name.c_str(), session.qos(), nullptr);
  if (topic < 0) {
    std::cerr << "cyclone: cannot create topic: " << dds_strretcode(topic) << "\n";
    return 2;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (writer) {
    const dds_entity_t w = dds_create_writer(session.participant(), topic, session.qos(), nullptr);
    dds_publication_matched_status_t st{};
    for (;;) {
      dds_get_publication_matched_status(w, &st);
      if (st.current_count > 0) break;
      if (std::chrono::steady_clock::now() > deadline) {
        std::cerr << "cyclone writer: no reader matched\n";
        return 2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (std::uint32_t k = 0; k < count; ++k) {
      typename Type::Storage s;
      Type::fill(s, k);
      if (const dds_return_t rc = dds_write(w, &s.sample); rc != DDS_RETCODE_OK) {
        std::cerr << "cyclone writer: write " << k << ": " << dds_strretcode(rc) << "\n";
        return 1;
      }
    }
    if (dds_wait_for_acks(w, DDS_MSECS(timeout.count())) != DDS_RETCODE_OK) {
      std::cerr << "cyclone writer: not every sample was acknowledged\n";
      return 1;
    }
    std::cout << "cyclone writer: wrote " << count << "\n";
    return 0;
  }
  const dds_entity_t r = dds_create_reader(session.participant(), topic, session.qos(), nullptr);
  std::set<std::uint32_t> good;
  std::uint32_t bad = 0;
  constexpr std::size_t kBatch = 16;
  while (good.size() < count && std::chrono::steady_clock::now() < deadline) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(r, samples, infos, kBatch, kBatch);
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& m = *static_cast<const typename Type::Sample*>(samples[i]);
      const auto k = static_cast<std::uint32_t>(m.header.seq);
      const std::string wrong = k < count ? Type::check(m, k) : "header.seq";
      if (wrong.empty()) {
        good.insert(k);
      } else {
        ++bad;
        std::cerr << "cyclone reader: sample seq " << k << ": " << wrong << " differs\n";
      }
    }
    dds_return_loan(r, samples, n);
  }
  interop::let_acknowledgements_out();
  return interop::reader_verdict("cyclone reader", good.size(), count, bad);
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = interop::parse_peer_args(argc, argv);
  if (!args) return 2;
  const auto& a = *args;
  if (a.type == "detections")
    return run<DetectionsType>(a.writer, a.domain, a.topic, a.count, a.timeout);
  if (a.type == "tracks") return run<TracksType>(a.writer, a.domain, a.topic, a.count, a.timeout);
  std::cerr << "cyclone_peer: unknown type " << a.type << "\n";
  return 2;
}
