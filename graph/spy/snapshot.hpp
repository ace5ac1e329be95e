// `ptgraph spy snapshot`: one sample of a heavy topic, taken on the host that writes it. The
// runtime keeps a host-only DDS writer (shared memory, graph/dds Reach::kHost) on every heavy
// topic it writes and writes to it only while a reader matches; this reader is such a reader,
// so the sample never reaches a network interface.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "idl/fastdds/sensors.h"

namespace ptg::spy {

using HeavySample = std::variant<msg::Image, msg::DepthImage, msg::ToFFrame, msg::PointCloud>;

struct SnapshotRequest {
  std::uint32_t domain = 0;
  std::string graph;
  std::string host;   // the writer's host: the DDS topic is ptg/GRAPH/HOST/TOPIC
  std::string topic;  // the graph's topic name
  std::string type;   // its short type name: Image, DepthImage, ToFFrame or PointCloud
  std::chrono::milliseconds timeout{10000};
};

// True for the types snapshot() takes.
bool snapshot_type(const std::string& type);

// The first sample that arrives; nullopt with `error` saying why (no writer matched on this
// machine, or no sample within the timeout).
std::optional<HeavySample> snapshot(const SnapshotRequest& request, std::string& error);

}  // namespace ptg::spy
