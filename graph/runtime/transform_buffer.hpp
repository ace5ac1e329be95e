// The transform service of the runtime (DESIGN section 6): static transforms (camera extrinsics
// from calibration) and dynamic ones (e.g. the robot camera registered through its marker),
// looked up between any two frames at a given stamp, interpolating each dynamic edge at that
// stamp: a detection is transformed with the camera pose at its own stamp, never with the
// latest one. Plain C++ and Eigen; owns no thread; safe to share between components.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "components/api/transform.hpp"

namespace ptg::runtime {

using component::TransformError;
using component::TransformResult;

class TransformBuffer {
 public:
  // Dynamic edges keep samples newer than (newest - window_ns); lookups may extrapolate past
  // the newest sample by at most `tolerance_ns` (holding it), never before the oldest.
  explicit TransformBuffer(std::int64_t window_ns = 10'000'000'000,
                           std::int64_t tolerance_ns = 50'000'000);

  // parent_T_child: maps child coordinates into the parent frame. A child has one parent.
  // Throws std::invalid_argument when `child` already has another parent.
  void set_static(const std::string& parent, const std::string& child,
                  const Eigen::Isometry3d& parent_T_child);
  // Samples may arrive out of order; one older than the window is ignored and counted.
  void add(const std::string& parent, const std::string& child, std::int64_t stamp_ns,
           const Eigen::Isometry3d& parent_T_child);

  TransformResult lookup(const std::string& target, const std::string& source,
                         std::int64_t stamp_ns) const;

  // The newest stamp up to which a lookup between the two frames interpolates every dynamic
  // edge without holding one (the oldest of their newest samples); kLatestTransform when every
  // edge between them is static; nullopt when they are not connected (or unknown).
  std::optional<std::int64_t> newest_stamp(const std::string& target,
                                           const std::string& source) const;

  std::vector<std::string> frames() const;  // sorted
  std::uint64_t ignored_samples() const;

 private:
  struct Sample {
    std::int64_t stamp_ns;
    Eigen::Quaterniond rotation;
    Eigen::Vector3d translation;
  };
  struct Edge {
    std::string parent;
    bool is_static = true;
    Eigen::Isometry3d fixed = Eigen::Isometry3d::Identity();
    std::deque<Sample> samples;  // sorted by stamp
  };

  Edge& edge_for(const std::string& parent, const std::string& child);
  // parent_T_child of `child`'s edge at the stamp, or an error naming the window.
  TransformResult edge_at(const std::string& child, const Edge& edge, std::int64_t stamp_ns) const;
  // `frame`, its parent, ... up to its root; nullopt when the parents form a loop.
  std::optional<std::vector<std::string>> chain_up(const std::string& frame) const;
  // root_T_frame, and the chain of frames from `frame` up to its root.
  TransformResult to_root(const std::string& frame, std::int64_t stamp_ns,
                          std::vector<std::string>& chain) const;

  std::int64_t window_ns_;
  std::int64_t tolerance_ns_;
  mutable std::mutex mutex_;
  std::map<std::string, Edge> edges_;  // by child frame
  std::uint64_t ignored_ = 0;
};

}  // namespace ptg::runtime
