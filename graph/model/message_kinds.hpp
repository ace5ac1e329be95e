// What the graph tools know of each catalog message type: that it exists, whether it is heavy
// (forbidden across hosts by default) and whether a topic of it may have several writers.
#pragma once

#include <string>
#include <vector>

namespace ptg::graph {

// Short names of the catalog's topic types ("Detections", "ImageRgb8FullHd"), sorted.
const std::vector<std::string>& topic_message_types();
bool is_topic_message_type(const std::string& name);

// Images, depth images, point clouds, ToF frames and their plain variants.
const std::vector<std::string>& default_forbidden_types();

// Types several components may write to one topic: per-camera results fused downstream
// (Detections, TagDetections, HumanClouds, Skeletons), transforms, and health. Every other
// topic has a single writer.
bool allows_several_writers(const std::string& type);

struct EdgeQos {
  bool reliable = true;
  int depth = 10;  // KEEP_LAST history of writers; queue of readers
  bool transient_local = false;
};

// The QoS of a topic of this type before YAML overrides (DESIGN section 4). Sensor streams
// (images, depth, clouds, ToF frames, plain variants): best effort, depth 2, a late frame is
// worthless. Calibration (CameraInfo) and transforms: reliable and transient local, so that a
// component started later still gets them. Heartbeats: best effort, depth 1. Everything else
// (detections, tracks, poses, flow, safety, status): reliable, depth 10.
EdgeQos default_qos(const std::string& type);

}  // namespace ptg::graph
