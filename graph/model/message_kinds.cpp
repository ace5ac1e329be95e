#include "graph/model/message_kinds.hpp"

#include <algorithm>
#include <tuple>

#include "idl/msgs/traits.hpp"

namespace ptg::graph {

namespace {
template <class... T>
std::vector<std::string> short_names(std::tuple<T...>*) {
  std::vector<std::string> names;
  ([&] { names.emplace_back(msgs::short_type_name(msgs::type_name<T>())); }(), ...);
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

const std::vector<std::string>& topic_message_types() {
  static const std::vector<std::string> kNames =
      short_names(static_cast<msgs::reflect::TopicTypes*>(nullptr));
  return kNames;
}

bool is_topic_message_type(const std::string& name) {
  const auto& names = topic_message_types();
  return std::binary_search(names.begin(), names.end(), name);
}

const std::vector<std::string>& default_forbidden_types() {
  static const std::vector<std::string> kForbidden = {
      "DepthImage",       "DepthKinect2",    "DepthVga",   "Image",
      "ImageMono8FullHd", "ImageRgb8FullHd", "PointCloud", "ToFFrame"};
  return kForbidden;
}

bool allows_several_writers(const std::string& type) {
  static const std::vector<std::string> kShared = {"Detections",  "HostStatus", "Heartbeat",
                                                   "HumanClouds", "Skeletons",  "TagDetections",
                                                   "Transform",   "Transforms"};
  return std::find(kShared.begin(), kShared.end(), type) != kShared.end();
}

EdgeQos default_qos(const std::string& type) {
  const auto& heavy = default_forbidden_types();
  if (std::find(heavy.begin(), heavy.end(), type) != heavy.end()) {
    return {.reliable = false, .depth = 2, .transient_local = false};
  }
  if (type == "CameraInfo") return {.reliable = true, .depth = 1, .transient_local = true};
  if (type == "Transform" || type == "Transforms") {
    return {.reliable = true, .depth = 100, .transient_local = true};
  }
  if (type == "Heartbeat") return {.reliable = false, .depth = 1, .transient_local = false};
  return {.reliable = true, .depth = 10, .transient_local = false};
}

}  // namespace ptg::graph
