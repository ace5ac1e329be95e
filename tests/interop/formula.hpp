// The contents of interop sample k, as plain numbers and strings. Each peer maps them onto its
// own types (Fast DDS C++ classes, Cyclone C structs), so that the two sides share no code that
// could hide a wire-format mismatch.
#pragma once

#include <chrono>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

namespace ptg::interop {

inline std::int64_t stamp_ns(std::uint32_t k) {
  return 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(k) * 33'333'333LL;
}
inline std::string camera(std::uint32_t k) {
  return "kinect" + std::to_string(k % 4);
}
inline std::string source(bool tracks) {
  return tracks ? "tracker" : "detector_ground_based_1";
}

// Detections: k % 5 items, so 0 appears.
inline std::uint32_t detection_count(std::uint32_t k) {
  return k % 5;
}
struct DetectionValues {
  std::uint32_t index;
  double cx, cy, cz, bz, tz;
  float height, width, confidence, distance;
};
inline DetectionValues detection(std::uint32_t k, std::uint32_t i) {
  const double x = k + 0.5 * i;
  const double y = -1.25 * i;
  return {i,
          x,
          y,
          0.9 + 0.01 * k,
          0.0,
          1.7 + 0.01 * i,
          1.7F + 0.01F * static_cast<float>(i),
          0.45F,
          -1.0F + 0.25F * static_cast<float>(i),
          2.5F + static_cast<float>(k)};
}

// Tracks: k % 4 items.
inline std::uint32_t track_count(std::uint32_t k) {
  return k % 4;
}
struct TrackValues {
  std::uint32_t id;
  std::uint32_t state;  // TrackState: 0 tentative, 1 confirmed, 2 lost
  double px, py, pz, vx, vy, vz;
  double cov[4];
  float height, confidence;
  double age, since_update;
};
inline TrackValues track(std::uint32_t k, std::uint32_t i) {
  return {1000 + 10 * k + i,
          (k + i) % 3,
          0.1 * k,
          0.2 * i,
          0.0,
          0.5,
          -0.5 * i,
          0.0,
          {0.01 * (i + 1), 0.001, 0.001, 0.02 * (i + 1)},
          1.6F + 0.1F * static_cast<float>(i),
          0.9F,
          0.5 * k,
          0.033 * i};
}

// The command line both peers share:
//   PEER writer|reader detections|tracks DOMAIN TOPIC COUNT TIMEOUT_MS
struct PeerArgs {
  bool writer = false;
  std::string type;
  std::uint32_t domain = 0;
  std::string topic;
  std::uint32_t count = 0;
  std::chrono::milliseconds timeout{0};
};

inline std::optional<PeerArgs> parse_peer_args(int argc, char** argv) {
  const std::string role = argc == 7 ? argv[1] : "";
  if (role != "writer" && role != "reader") {
    std::cerr << "usage: " << argv[0]
              << " writer|reader detections|tracks DOMAIN TOPIC COUNT TIMEOUT_MS\n";
    return std::nullopt;
  }
  return PeerArgs{role == "writer",
                  argv[2],
                  static_cast<std::uint32_t>(std::stoul(argv[3])),
                  argv[4],
                  static_cast<std::uint32_t>(std::stoul(argv[5])),
                  std::chrono::milliseconds(std::stol(argv[6]))};
}

// The reader's verdict, printed for the test to check.
inline int reader_verdict(const char* who, std::size_t good, std::uint32_t count,
                          std::uint32_t bad) {
  std::cout << who << ": received " << good << "/" << count << " intact, " << bad << " wrong\n";
  return good == count && bad == 0 ? 0 : 1;
}

// Stay a moment so that the last acknowledgements reach the writer: a writer waiting for them
// would otherwise wait until this reader's lease runs out.
inline void let_acknowledgements_out() {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}

}  // namespace ptg::interop
