#include "graph/spy/snapshot.hpp"

#include <condition_variable>
#include <mutex>

#include "graph/dds/participant.hpp"
#include "graph/model/wire_names.hpp"

namespace ptg::spy {

namespace {

template <class T>
std::optional<HeavySample> take_one(dds::Participant& participant, const SnapshotRequest& r,
                                    std::string& error) {
  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<T> sample;
  const std::string name = graph::dds_topic_name(r.graph, r.topic, r.host);
  // Best effort and volatile match every writer, whatever QoS the graph gave it.
  const dds::TopicQos qos{.reliable = false, .depth = 1, .transient_local = false};
  auto reader = participant.make_reader<T>(name, qos, [&](const T& m, const dds::SampleMeta&) {
    const std::lock_guard lock(mutex);
    if (!sample) sample = m;
    arrived.notify_all();
  });
  std::unique_lock lock(mutex);
  if (arrived.wait_for(lock, r.timeout, [&] { return sample.has_value(); })) {
    return HeavySample(std::move(*sample));
  }
  error = reader.matched_writers() == 0
              ? "no writer of '" + name + "' on this machine (is host " + r.host +
                    " running here, and does it write " + r.topic + "?)"
              : "a writer of '" + name + "' matched but sent no sample in " +
                    std::to_string(std::chrono::duration<double>(r.timeout).count()).substr(0, 4) +
                    " s";
  return std::nullopt;
}

}  // namespace

bool snapshot_type(const std::string& type) {
  return type == "Image" || type == "DepthImage" || type == "ToFFrame" || type == "PointCloud";
}

std::optional<HeavySample> snapshot(const SnapshotRequest& r, std::string& error) {
  dds::ParticipantConfig config;
  config.domain = r.domain;
  config.reach = dds::Reach::kHost;
  config.name = "ptgraph/" + r.graph + "/" + r.host + "/snapshot";
  config.user_data =
      graph::participant_user_data({r.graph, r.host, 0, graph::ParticipantRole::kSpy});
  dds::Participant participant(config);
  if (r.type == "Image") return take_one<msg::Image>(participant, r, error);
  if (r.type == "DepthImage") return take_one<msg::DepthImage>(participant, r, error);
  if (r.type == "ToFFrame") return take_one<msg::ToFFrame>(participant, r, error);
  if (r.type == "PointCloud") return take_one<msg::PointCloud>(participant, r, error);
  error =
      "type " + r.type + " is not one snapshot writes (Image, DepthImage, ToFFrame, PointCloud)";
  return std::nullopt;
}

}  // namespace ptg::spy
