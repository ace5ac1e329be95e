// Bare Fast DDS, without ptgraph's layer: the reference the runtime benchmark measures against
// in the same run (tools/bench/runtime_bench.cpp). Participants are configured like
// loopback_config ones (shared memory + UDP on 127.0.0.1, unicast discovery, 4 MiB socket
// buffers, writer heartbeats every 100 ms), so both sides of a comparison travel the same way.
// Kept in graph/ because only graph/ touches DDS.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace ptg::dds::reference {

// Echoes every Probe read on `in` to `out` from the reader's listener; returns after `seconds`.
void echo_probes(std::uint32_t domain, const std::string& in, const std::string& out,
                 double seconds);

// Writes a Probe on `ping` every `period_us` from this thread for 1 s of warm-up plus
// `seconds`, and returns the round trips (now - sent_ns, microseconds) of those that come back
// on `pong` after the warm-up. Reliable, keep last 10.
std::vector<double> probe_round_trips_us(std::uint32_t domain, const std::string& ping,
                                         const std::string& pong, int period_us, double seconds);

// How a 1920x1080 rgb8 frame goes between two processes: DataWriter::write with data sharing,
// a loaned sample filled with the pixels, or the shared-memory transport with data sharing off.
// Best effort, keep last 2 (the sensor-stream QoS), on topic "bench/frames".
enum class FrameMode { kWrite, kLoan, kShmTransport };
const char* frame_mode_name(FrameMode mode);    // "write", "loan", "shm"
FrameMode frame_mode(const std::string& name);  // the inverse; "write" for anything else

struct FrameWrites {
  std::uint64_t written = 0;
  double elapsed_s = 0;
  std::vector<double> write_us;  // per frame, the copy from `camera` included
};

// Waits for a reader, then writes frames with `camera` as pixels for `seconds`.
FrameWrites write_frames(std::uint32_t domain, FrameMode mode, std::span<const std::uint8_t> camera,
                         double seconds);

// Takes frames for `seconds`, calling on_frame(stamp_ns, a pixel) for each.
void take_frames(std::uint32_t domain, FrameMode mode, double seconds,
                 const std::function<void(std::int64_t stamp_ns, std::uint8_t pixel)>& on_frame);

}  // namespace ptg::dds::reference
