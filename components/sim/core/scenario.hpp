// A simulated rig: the room, its cameras, the people and the robot, all deterministic from one
// seed. Loaded from configs/scenarios/*.yaml (see configs/scenarios/README.md for every key);
// every problem is reported with the file's line and column, all of them, not the first only.
//
// World frame: z up, floor at z = 0, the room spans [0, size.x] x [0, size.y] x [0, size.z].
// Camera frames are optical (x right, y down, z forward), as in every ptgraph message.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ptg::sim {

using Rgb = std::array<std::uint8_t, 3>;

struct Material {
  Rgb colour{180, 180, 180};
  double reflectivity = 0.5;  // near-infrared albedo, 0..1: scales the ToF amplitude
};

// An oriented box standing in the room: a table, a cabinet, one post of a door frame.
struct Box {
  std::string name;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // m, along the box's own axes
  double yaw_rad = 0;                              // about world z
  Material material;
};

struct Room {
  Eigen::Vector3d size{8, 6, 3};  // m
  Material floor{{150, 140, 125}, 0.35};
  Material walls{{215, 215, 205}, 0.6};
  std::vector<Box> boxes;
};

enum class CameraModel { kKinect1, kKinect2, kTofP100, kPmdS3, kRgbFullHd };

const char* model_name(CameraModel model);
std::vector<std::string> model_names();  // kinect1, kinect2, tof_p100, pmd_s3, rgb_fullhd
std::optional<CameraModel> parse_model(const std::string& name);

// Pinhole intrinsics in pixels, OpenCV conventions (pixel centres at integer coordinates).
struct Intrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// What the real device does by default; a scenario may override any intrinsic.
struct ModelDefaults {
  Intrinsics depth;  // width 0 for a colour-only camera
  Intrinsics rgb;    // width 0 for a camera without colour
  double fps = 30;
  double max_fps = 30;
  double min_range_m = 0.5;
  double max_range_m = 4.5;
  double latency_s = 0.03;
};
ModelDefaults model_defaults(CameraModel model);

// Where a camera is fixed: to the room, or to the robot's base (it moves and turns with it).
enum class Mount { kWorld, kRobot };

struct Camera {
  std::string name;
  CameraModel model = CameraModel::kKinect1;
  Intrinsics depth;  // width 0: none
  Intrinsics rgb;    // width 0: none
  // world_T_camera: the optical frame's pose in the world. For a camera on the robot, its pose
  // at t = 0 (for what needs one pose, such as the top view); Motion::camera_pose gives it at t.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Mount mount = Mount::kWorld;
  // On the robot: the optical frame in the base frame (x forward, y left, z up, origin on the
  // floor under the base centre), fixed; the world pose at t is world_T_base(t) * base_T_camera.
  Eigen::Isometry3d base_T_camera = Eigen::Isometry3d::Identity();
  double fps = 30;
  double latency_s = 0.03;   // from acquisition to the message: the stamp is the acquisition
  double noise = 1;          // scale of the model's noise; 0 renders ideal images
  double min_range_m = 0.5;  // nearer: invalid
  double max_range_m = 4.5;  // farther: invalid
  std::uint64_t seed = 0;
};

// Where someone goes. Every kind becomes a timed polyline when the scenario is loaded.
struct Waypoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double pause_s = 0;  // standing still on arrival (stop-and-go)
};

struct PathSpec {
  enum class Kind { kWaypoints, kRandomWalk, kDoorway, kUTurn, kStand, kSpin };
  Kind kind = Kind::kStand;
  std::vector<Waypoint> points;  // waypoints; doorway and u_turn: from, to
  bool loop = false;             // waypoints: start over (the last point joins the first)
  double speed_mps = 1.2;
  std::array<double, 4> region{0, 0, 0, 0};  // random_walk: x_min, y_min, x_max, y_max
  double every_s = 0;                        // doorway: a crossing starts this often (0: once)
  double turn_at = 0.6;                      // u_turn: fraction of from->to walked before turning
  // The robot's only. Moving paths: > 0 stops at each corner and turns on the spot at this rate
  // to the next segment's heading; 0: the heading jumps to each segment's direction. Spin: the
  // constant rate, its sign the direction (+: counter-clockwise seen from above).
  double turn_rate_rad_s = 0;
  double heading_rad = 0;  // spin: the heading at t = 0
};

struct Person {
  std::uint32_t id = 0;
  double height_m = 1.75;
  Rgb shirt{60, 90, 170};
  Rgb trousers{50, 50, 60};
  double reflectivity = 0.5;  // clothing, for the ToF amplitude
  double start_s = 0;         // absent before
  double end_s = -1;          // absent after; negative: never leaves
  PathSpec path;
  // Walks beside another person (two side by side): their path shifted sideways.
  std::optional<std::uint32_t> beside;
  double beside_offset_m = 0.6;  // to the left of the other's walking direction
};

struct Marker {
  double cube_size_m = 0.30;  // edge of the cube
  double tag_size_m = 0.24;   // black border edge of each tag (what pose estimation needs)
  double centre_height_m = 1.10;
  std::array<int, 5> tag_ids{0, 1, 2, 3, 4};  // front (+x), left (+y), back, right, top
};

struct Odometry {
  bool enabled = false;
  double rate_hz = 50;
  // A random walk over the distance travelled: after L metres the position error is
  // drift_per_m * sqrt(L) (1 sigma, on x and on y, world axes), the heading error likewise.
  double drift_per_m = 0.02;         // m
  double yaw_drift_deg_per_m = 0.5;  // degrees
  // Turning on the spot (a turn rate or a spin) slips the wheels too: a heading random walk over
  // the angle turned, this many degrees (1 sigma) after 1 rad. Instant turns count no angle.
  double yaw_drift_deg_per_rad = 0.5;
};

struct Robot {
  PathSpec path;
  Eigen::Vector3d base_size{0.55, 0.45, 0.40};  // m: a mobile base, marker on a mast above it
  Material material{{90, 90, 95}, 0.4};
  Marker marker;
  Odometry odometry;
};

struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.05;
};

// A static robot arm (or any static obstacle built of capsules).
struct Arm {
  std::vector<Capsule> links;  // a link's radius defaults to 0.06 m in files
  Material material{{230, 120, 30}, 0.5};
};

struct Scenario {
  std::string name;
  std::filesystem::path file;
  std::uint64_t seed = 0;
  double duration_s = 60;
  Room room;
  std::vector<Camera> cameras;
  std::vector<Person> people;
  std::optional<Robot> robot;
  std::optional<Arm> arm;

  const Camera* camera(const std::string& camera_name) const;
};

}  // namespace ptg::sim
