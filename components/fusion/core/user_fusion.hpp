// Cross-camera fusion of per-user clouds (seed 001 sections 2.6.5 - 2.6.6), the core of
// fusion.users on the master: users of different cameras whose floor-projected centroids lie
// within 0.4 m are one person; their clouds are concatenated and voxel-filtered at 0.005 m. Ids
// are kept across calls so that the ToF propagator and the safety component see stable people.
// Plain C++ and Eigen: the adapter turns HumanClouds into CameraUsers and FusedPersons back.
//
// Everything is in the world frame: z up, the floor at z = 0.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ptg::fusion {

struct FusionConfig {
  // Seed 001 section 2.6.5: users of two cameras are one person when their centroids, projected
  // on the floor, are at most this far apart (registration error plus the bias of a partial view
  // towards its camera).
  double correspondence_m = 0.4;
  // Seed 001 section 2.6.6: leaf size of the voxel grid over the concatenated cloud.
  double voxel_m = 0.005;
  // A fused person takes the id of the previous call's person (or of one unseen for up to
  // id_hold_s) whose floor centroid is at most this far away; otherwise a new id.
  double id_match_m = 0.5;
  double id_hold_s = 1.0;
  // A camera whose latest users are older than this is left out of fuse(): a host that vanished
  // must not freeze its people in place.
  double max_age_s = 0.5;
  // Users with more points are cut (evenly strided) before concatenation: a bound on the work a
  // single misbehaving camera can cause.
  std::size_t max_points_per_user = 200000;

  // Empty when consistent, else a line per problem naming the field.
  std::vector<std::string> problems() const;
};

// One user of one camera.
struct CameraUser {
  Eigen::Vector3d floor_centroid = Eigen::Vector3d::Zero();  // world, m; only x and y are used
  std::vector<Eigen::Vector3f> cloud;                        // world, m
};

// One camera's users of one frame.
struct CameraUsers {
  std::string camera;
  std::int64_t stamp_ns = 0;
  std::vector<CameraUser> users;
};

struct FusedPerson {
  std::uint32_t id = 0;                                      // stable across calls, from 1
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();        // of the fused cloud, world, m
  Eigen::Vector3d floor_centroid = Eigen::Vector3d::Zero();  // centroid at z = 0
  std::vector<Eigen::Vector3f> cloud;                        // voxel-filtered, world, m
  std::vector<std::string> cameras;                          // that saw them, sorted
  std::int64_t stamp_ns = 0;                                 // newest contributing frame
};

struct FusionStats {
  std::uint64_t messages = 0;       // add() calls accepted
  std::uint64_t out_of_order = 0;   // add() older than the camera's latest: ignored
  std::uint64_t invalid_users = 0;  // non-finite floor centroid: dropped
  std::uint64_t fuse_calls = 0;
  std::uint64_t stale_cameras = 0;  // per fuse() call, each camera left out for age
  std::uint64_t users_in = 0;       // users fused, all calls
  std::uint64_t persons_out = 0;    // persons returned, all calls
  std::uint64_t merged_users = 0;   // users that joined another camera's user
  std::uint64_t ids_created = 0;
  std::uint64_t points_cut = 0;  // beyond max_points_per_user
};

class UserFusion {
 public:
  explicit UserFusion(const FusionConfig& config);  // throws std::invalid_argument

  // Keeps the camera's latest users (replacing its previous ones).
  void add(const CameraUsers& users);
  // Fuses the latest users of every camera not older than max_age_s at now_ns.
  std::vector<FusedPerson> fuse(std::int64_t now_ns);

  const FusionStats& stats() const { return stats_; }
  const FusionConfig& config() const { return config_; }

 private:
  struct Known {
    std::uint32_t id = 0;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    std::int64_t last_seen_ns = 0;
  };

  FusionConfig config_;
  FusionStats stats_;
  std::map<std::string, CameraUsers> latest_;  // by camera
  std::vector<Known> known_;                   // persons of earlier calls, for the ids
  std::uint32_t next_id_ = 1;
};

}  // namespace ptg::fusion
