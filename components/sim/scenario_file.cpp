#include "components/sim/scenario_file.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "components/files/yaml_reading.hpp"
#include "components/sim/core/motion.hpp"

namespace ptg::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uintmax_t kMaxBytes = 4U << 20U;

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// Every node is checked here; a problem adds a diagnostic and the value keeps its default, so one
// pass reports every mistake of the file.
class ScenarioReader {
 public:
  ScenarioReader(const files::YamlDocument& yaml, files::Diagnostics& diagnostics)
      : yaml_(yaml), diags_(diagnostics) {}

  Scenario read(const YAML::Node& root) {
    Scenario s;
    s.file = yaml_.file();
    if (!root.IsMap()) {
      error(root, "", "expected a mapping with name, room, cameras and people");
      return s;
    }
    keys(root, "",
         {"name", "seed", "duration_s", "room", "cameras", "people", "crowd", "robot", "arm"});
    s.name = text(root["name"], "name", "scenario");
    s.seed = integer(root["seed"], "seed", 0, 0, 4294967295.0);
    s.duration_s = number(root["duration_s"], "duration_s", 60, 0.1, 86400);
    if (const auto room = root["room"]) {
      s.room = read_room(room);
      room_ = s.room.size;
    } else {
      error(root, "room", "missing: expected room: { size: [x, y, z] }");
    }
    if (const auto cameras = root["cameras"]) {
      read_cameras(cameras, s);
    } else {
      error(root, "cameras", "missing: expected at least one camera");
    }
    if (const auto people = root["people"]) read_people(people, s);
    if (const auto crowd = root["crowd"]) read_crowd(crowd, s);
    if (const auto robot = root["robot"]) s.robot = read_robot(robot);
    if (const auto arm = root["arm"]) s.arm = read_arm(arm);
    place_mounted_cameras(s);
    return s;
  }

 private:
  files::SourceLocation at(const YAML::Node& node) const { return yaml_.at(node); }
  void error(const YAML::Node& node, const std::string& key, const std::string& message,
             const std::string& hint = {}) {
    diags_.error(at(node), key, message, hint);
  }

  void keys(const YAML::Node& map, const std::string& key,
            const std::vector<std::string>& allowed) {
    for (const auto& kv : map) {
      const auto k = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        error(kv.first, join(key, k), "unknown key '" + k + "'", files::suggestion(k, allowed));
      }
    }
  }
  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  bool is_map(const YAML::Node& node, const std::string& key, const std::string& what) {
    if (node.IsMap()) return true;
    error(node, key, "expected " + what);
    return false;
  }

  double number(const YAML::Node& node, const std::string& key, double fallback, double lo,
                double hi, const std::string& unit = "") {
    if (!node) return fallback;
    double x = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, x) || !std::isfinite(x)) {
      error(node, key,
            "expected a number" + (unit.empty() ? "" : " in " + unit) + ", got '" +
                (node.IsScalar() ? node.Scalar() : std::string("a list or mapping")) + "'");
      return fallback;
    }
    if (x < lo || x > hi) {
      error(node, key,
            number_text(x) + " is out of range: expected " + number_text(lo) + ".." +
                number_text(hi) + (unit.empty() ? "" : " " + unit));
      return fallback;
    }
    return x;
  }

  std::uint64_t integer(const YAML::Node& node, const std::string& key, std::uint64_t fallback,
                        double lo, double hi) {
    if (!node) return fallback;
    const double x = number(node, key, static_cast<double>(fallback), lo, hi);
    if (x != std::floor(x)) {
      error(node, key, "expected a whole number, got '" + node.Scalar() + "'");
      return fallback;
    }
    return static_cast<std::uint64_t>(x);
  }

  std::string text(const YAML::Node& node, const std::string& key, std::string fallback) {
    if (!node) return fallback;
    if (!node.IsScalar() || node.Scalar().empty()) {
      error(node, key, "expected a non-empty name");
      return fallback;
    }
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& key, bool fallback) {
    if (!node) return fallback;
    bool b = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, b)) {
      error(node, key,
            "expected true or false, got '" + (node.IsScalar() ? node.Scalar() : "") + "'");
      return fallback;
    }
    return b;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key, std::size_t count,
                              const std::string& what, double lo = -1e6, double hi = 1e6) {
    if (!node.IsSequence() || node.size() != count) {
      error(node, key, "expected " + what);
      return {};
    }
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) {
      const auto item = node[i];
      double x = 0;
      if (!item.IsScalar() || !YAML::convert<double>::decode(item, x) || !std::isfinite(x)) {
        error(item, key,
              "expected " + what + ", got '" + (item.IsScalar() ? item.Scalar() : "") + "'");
        return {};
      }
      if (x < lo || x > hi) {
        error(item, key, number_text(x) + " is out of range in " + what);
        return {};
      }
      v.push_back(x);
    }
    return v;
  }

  std::optional<Eigen::Vector3d> vec3(const YAML::Node& node, const std::string& key,
                                      const std::string& what, double lo = -1e4, double hi = 1e4) {
    const auto v = numbers(node, key, 3, what, lo, hi);
    if (v.empty()) return std::nullopt;
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  std::optional<Eigen::Vector2d> vec2(const YAML::Node& node, const std::string& key) {
    const auto v = numbers(node, key, 2, "[x, y] in metres");
    if (v.empty()) return std::nullopt;
    return Eigen::Vector2d(v[0], v[1]);
  }

  Rgb colour(const YAML::Node& node, const std::string& key, Rgb fallback) {
    if (!node) return fallback;
    const auto v = numbers(node, key, 3, "[r, g, b], each 0..255", 0, 255);
    if (v.empty()) return fallback;
    return {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]),
            static_cast<std::uint8_t>(v[2])};
  }

  Material material(const YAML::Node& node, const std::string& key, Material fallback) {
    if (!node) return fallback;
    if (!is_map(node, key, "{ colour: [r, g, b], reflectivity: 0..1 }")) return fallback;
    keys(node, key, {"colour", "reflectivity"});
    fallback.colour = colour(node["colour"], join(key, "colour"), fallback.colour);
    fallback.reflectivity =
        number(node["reflectivity"], join(key, "reflectivity"), fallback.reflectivity, 0, 1);
    return fallback;
  }

  Room read_room(const YAML::Node& node) {
    Room room;
    if (!is_map(node, "room", "{ size: [x, y, z], floor, walls, boxes }")) return room;
    keys(node, "room", {"size", "floor", "walls", "boxes"});
    if (const auto size = node["size"]) {
      if (auto v = vec3(size, "room.size", "[x, y, z] in metres, each 1..100", 1, 100)) {
        room.size = *v;
      }
    } else {
      error(node, "room.size", "missing: expected [x, y, z] in metres");
    }
    room.floor = material(node["floor"], "room.floor", room.floor);
    room.walls = material(node["walls"], "room.walls", room.walls);
    if (const auto boxes = node["boxes"]) {
      if (!boxes.IsSequence()) {
        error(boxes, "room.boxes", "expected a list of { name, centre, size, yaw_deg }");
      } else {
        for (std::size_t i = 0; i < boxes.size(); ++i) {
          room.boxes.push_back(read_box(boxes[i], "room.boxes[" + std::to_string(i) + "]"));
        }
      }
    }
    return room;
  }

  Box read_box(const YAML::Node& node, const std::string& key) {
    Box box;
    if (!is_map(node, key, "{ name, centre: [x, y, z], size: [x, y, z], yaw_deg }")) return box;
    keys(node, key, {"name", "centre", "size", "yaw_deg", "material"});
    box.name = text(node["name"], join(key, "name"), "box");
    if (node["centre"]) {
      if (auto v = vec3(node["centre"], join(key, "centre"), "[x, y, z] in metres")) {
        box.centre = *v;
      }
    } else {
      error(node, join(key, "centre"), "missing: expected [x, y, z] in metres");
    }
    if (node["size"]) {
      if (auto v = vec3(node["size"], join(key, "size"), "[x, y, z] in metres, each 0.01..100",
                        0.01, 100)) {
        box.size = *v;
      }
    } else {
      error(node, join(key, "size"), "missing: expected [x, y, z] in metres");
    }
    box.yaw_rad =
        number(node["yaw_deg"], join(key, "yaw_deg"), 0, -360, 360, "degrees") * kPi / 180;
    box.material = material(node["material"], join(key, "material"), box.material);
    return box;
  }

  void read_cameras(const YAML::Node& node, Scenario& s) {
    if (!node.IsMap() || node.size() == 0) {
      error(node, "cameras", "expected a mapping of camera names to { model, position, look_at }");
      return;
    }
    for (const auto& kv : node) {
      s.cameras.push_back(
          read_camera(kv.first.Scalar(), kv.second, "cameras." + kv.first.Scalar()));
    }
  }

  // Cameras on the robot need one (read after the cameras); their pose at t = 0 is the robot's
  // start times the mount, for what needs one pose (the top view).
  void place_mounted_cameras(Scenario& s) {
    for (const auto& [name, where] : mounted_) {
      if (!s.robot) {
        error(where, "cameras." + name + ".mount",
              "camera '" + name + "' is mounted on the robot, but the scenario has no robot",
              "add robot: { path: ... }, or mount the camera in the room (mount: world)");
      }
    }
    if (mounted_.empty() || !s.robot || diags_.has_errors()) return;
    const Motion motion(s);
    for (auto& c : s.cameras) {
      if (c.mount == Mount::kRobot) c.pose = motion.camera_pose(c, 0);
    }
  }

  void intrinsics_overrides(const YAML::Node& node, const std::string& key, Intrinsics& in,
                            const char* prefix) {
    const std::string p = prefix;
    auto field = [&](const char* name, double& value, double lo, double hi) {
      value = number(node[p + name], join(key, p + name), value, lo, hi, "px");
    };
    if (in.width == 0) return;
    double w = in.width, h = in.height;
    field("width", w, 16, 8192);
    field("height", h, 16, 8192);
    if (w != in.width || h != in.height) {
      // A different resolution of the same optics: scale the defaults, overrides still apply.
      const double sx = w / in.width, sy = h / in.height;
      in.fx *= sx;
      in.cx = (in.cx + 0.5) * sx - 0.5;
      in.fy *= sy;
      in.cy = (in.cy + 0.5) * sy - 0.5;
      in.width = static_cast<int>(w);
      in.height = static_cast<int>(h);
    }
    field("fx", in.fx, 1, 1e5);
    field("fy", in.fy, 1, 1e5);
    field("cx", in.cx, -1e4, 1e4);
    field("cy", in.cy, -1e4, 1e4);
  }

  Camera read_camera(const std::string& name, const YAML::Node& node, const std::string& key) {
    Camera c;
    c.name = name;
    if (!is_map(node, key, "{ model, position: [x, y, z], look_at: [x, y, z] }")) return c;
    keys(node, key,
         {"model",       "position",    "look_at", "up",     "fps",    "latency_s", "noise", "seed",
          "min_range_m", "max_range_m", "width",   "height", "fx",     "fy",        "cx",    "cy",
          "rgb_width",   "rgb_height",  "rgb_fx",  "rgb_fy", "rgb_cx", "rgb_cy",    "mount"});
    if (const auto m = node["mount"]) {
      if (m.IsScalar() && m.Scalar() == "robot") {
        c.mount = Mount::kRobot;
        mounted_.emplace_back(name, m);
      } else if (!m.IsScalar() || m.Scalar() != "world") {
        error(m, join(key, "mount"),
              "expected world or robot, got '" + (m.IsScalar() ? m.Scalar() : "") + "'",
              files::suggestion(m.IsScalar() ? m.Scalar() : "", {"world", "robot"}));
      }
    }
    const bool on_robot = c.mount == Mount::kRobot;
    if (const auto m = node["model"]) {
      if (const auto parsed = parse_model(m.Scalar())) {
        c.model = *parsed;
      } else {
        error(m, join(key, "model"), "unknown camera model '" + m.Scalar() + "'",
              files::suggestion(m.Scalar(), model_names()));
      }
    } else {
      error(node, join(key, "model"),
            "missing: expected one of kinect1, kinect2, tof_p100, pmd_s3, rgb_fullhd");
    }
    const auto d = model_defaults(c.model);
    c.depth = d.depth;
    c.rgb = d.rgb;
    const bool colour_only = c.depth.width == 0;
    intrinsics_overrides(node, key, colour_only ? c.rgb : c.depth, "");
    if (!colour_only) intrinsics_overrides(node, key, c.rgb, "rgb_");
    c.fps = number(node["fps"], join(key, "fps"), d.fps, 0.1, d.max_fps, "Hz");
    c.latency_s = number(node["latency_s"], join(key, "latency_s"), d.latency_s, 0, 5, "s");
    c.noise = number(node["noise"], join(key, "noise"), 1, 0, 10);
    // A camera without a seed still gets noise of its own: the default follows its order.
    c.seed = integer(node["seed"], join(key, "seed"), 1000 + camera_count_++, 0, 4294967295.0);
    c.min_range_m =
        number(node["min_range_m"], join(key, "min_range_m"), d.min_range_m, 0.05, 100, "m");
    c.max_range_m =
        number(node["max_range_m"], join(key, "max_range_m"), d.max_range_m, 0.1, 100, "m");
    if (c.min_range_m >= c.max_range_m) {
      error(node, join(key, "min_range_m"), "min_range_m must be below max_range_m");
    }
    std::optional<Eigen::Vector3d> position, look_at;
    Eigen::Vector3d up(0, 0, 1);
    if (node["position"] && on_robot) {
      // In the base frame: on the robot or near it, above the floor.
      position = vec3(node["position"], join(key, "position"),
                      "[x, y, z] in metres in the robot's base frame, each -5..5", -5, 5);
      if (position && position->z() < 0) {
        error(node["position"], join(key, "position"), "the camera is below the floor");
      }
    } else if (node["position"]) {
      position = vec3(node["position"], join(key, "position"), "[x, y, z] in metres");
      if (position && (position->z() < 0 || position->z() > room_.z())) {
        error(node["position"], join(key, "position"),
              "the camera is above the ceiling or below the floor");
      } else if (position) {
        check_inside(node["position"], join(key, "position"), {position->head<2>()});
      }
    } else {
      error(node, join(key, "position"), "missing: expected [x, y, z] in metres");
    }
    if (node["look_at"]) {
      look_at = vec3(node["look_at"], join(key, "look_at"), "[x, y, z] in metres");
    } else {
      error(node, join(key, "look_at"),
            "missing: expected the point [x, y, z] the camera looks at");
    }
    if (node["up"]) {
      if (auto u = vec3(node["up"], join(key, "up"), "[x, y, z], a direction")) up = *u;
    }
    if (position && look_at) {
      const Eigen::Vector3d forward = *look_at - *position;
      if (forward.norm() < 1e-6) {
        error(node["look_at"], join(key, "look_at"), "look_at equals position");
      } else if (on_robot) {
        c.base_T_camera = look_at_pose(*position, forward.normalized(), up);
        c.pose = c.base_T_camera;  // until the robot's start is known (place_mounted_cameras)
      } else {
        c.pose = look_at_pose(*position, forward.normalized(), up);
      }
    }
    return c;
  }

  static Eigen::Isometry3d look_at_pose(const Eigen::Vector3d& position,
                                        const Eigen::Vector3d& forward, Eigen::Vector3d up) {
    // A camera looking straight down has no horizon: then image up is world +y.
    if (forward.cross(up).norm() < 1e-6) up = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d right = forward.cross(up).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Matrix3d r;
    r.col(0) = right;
    r.col(1) = down;
    r.col(2) = forward;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = r;
    pose.translation() = position;
    return pose;
  }

  // `robot`: the robot's path, which may turn at a rate and spin; people's may not.
  PathSpec read_path(const YAML::Node& node, const std::string& key, bool robot = false) {
    PathSpec p;
    std::vector<std::string> kinds = {"waypoints", "random_walk", "doorway", "u_turn", "stand"};
    if (robot) kinds.emplace_back("spin");
    std::string kind_list;
    for (const auto& k : kinds) kind_list += (kind_list.empty() ? "" : ", ") + k;
    if (!is_map(node, key, "{ kind: " + kind_list + ", ... }")) return p;
    keys(node, key,
         {"kind", "points", "pause_s", "loop", "speed_mps", "region", "from", "to", "every_s",
          "turn_at", "at", "turn_rate_deg_s", "heading_deg"});
    const auto kind = node["kind"];
    if (!kind) {
      error(node, join(key, "kind"), "missing: expected one of " + kind_list);
      return p;
    }
    const auto& k = kind.Scalar();
    if (k == "waypoints") {
      p.kind = PathSpec::Kind::kWaypoints;
    } else if (k == "random_walk") {
      p.kind = PathSpec::Kind::kRandomWalk;
    } else if (k == "doorway") {
      p.kind = PathSpec::Kind::kDoorway;
    } else if (k == "u_turn") {
      p.kind = PathSpec::Kind::kUTurn;
    } else if (k == "stand") {
      p.kind = PathSpec::Kind::kStand;
    } else if (k == "spin" && robot) {
      p.kind = PathSpec::Kind::kSpin;
    } else if (k == "spin") {
      error(kind, join(key, "kind"), "spin is the robot's path: people do not spin on the spot");
      return p;
    } else {
      error(kind, join(key, "kind"), "unknown path kind '" + k + "'", files::suggestion(k, kinds));
      return p;
    }
    const bool spin = p.kind == PathSpec::Kind::kSpin;
    if (const auto rate = node["turn_rate_deg_s"]; rate && !robot) {
      error(rate, join(key, "turn_rate_deg_s"),
            "only the robot's path turns at a rate: people turn at once");
    } else if (rate && spin) {
      p.turn_rate_rad_s =
          number(rate, join(key, "turn_rate_deg_s"), 0, -720, 720, "deg/s") * kPi / 180;
      if (p.turn_rate_rad_s == 0) {
        error(rate, join(key, "turn_rate_deg_s"), "a spin needs a rate other than 0",
              "+ turns counter-clockwise seen from above, - clockwise");
      }
    } else if (rate) {
      p.turn_rate_rad_s =
          number(rate, join(key, "turn_rate_deg_s"), 0, 0, 720, "deg/s") * kPi / 180;
    } else if (spin) {
      error(node, join(key, "turn_rate_deg_s"),
            "missing: a spin path needs turn_rate_deg_s (+ counter-clockwise, - clockwise)");
    }
    if (const auto heading = node["heading_deg"]; heading && !spin) {
      error(heading, join(key, "heading_deg"),
            "only a spin path has a starting heading (the others face their first segment)");
    } else if (heading) {
      p.heading_rad =
          number(heading, join(key, "heading_deg"), 0, -360, 360, "degrees") * kPi / 180;
    }
    p.speed_mps = number(node["speed_mps"], join(key, "speed_mps"), p.speed_mps, 0.05, 5, "m/s");
    p.loop = boolean(node["loop"], join(key, "loop"), false);
    auto need = [&](const char* field) {
      if (node[field]) return true;
      error(node, join(key, field), std::string("missing: a ") + k + " path needs " + field);
      return false;
    };
    switch (p.kind) {
      case PathSpec::Kind::kWaypoints: {
        if (!need("points")) break;
        const auto pts = node["points"];
        if (!pts.IsSequence() || pts.size() < 2) {
          error(pts, join(key, "points"), "expected at least two [x, y] points");
          break;
        }
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const auto item_key = join(key, "points[" + std::to_string(i) + "]");
          if (auto xy = vec2(pts[i], item_key)) {
            check_inside(pts[i], item_key, {*xy});
            p.points.push_back({*xy, 0});
          }
        }
        if (const auto pause = node["pause_s"]) {
          if (pause.IsScalar()) {
            const double all = number(pause, join(key, "pause_s"), 0, 0, 3600, "s");
            for (auto& w : p.points) w.pause_s = all;
          } else if (pause.IsSequence() && pause.size() == pts.size()) {
            for (std::size_t i = 0; i < pause.size() && i < p.points.size(); ++i) {
              p.points[i].pause_s = number(pause[i], join(key, "pause_s"), 0, 0, 3600, "s");
            }
          } else {
            error(pause, join(key, "pause_s"),
                  "expected seconds, or one value per point (" + std::to_string(pts.size()) + ")");
          }
        }
        break;
      }
      case PathSpec::Kind::kRandomWalk: {
        if (!need("region")) break;
        const auto r = numbers(node["region"], join(key, "region"), 4,
                               "[x_min, y_min, x_max, y_max] in metres");
        if (r.size() == 4) {
          if (r[2] - r[0] < 0.2 || r[3] - r[1] < 0.2) {
            error(node["region"], join(key, "region"),
                  "expected x_min < x_max and y_min < y_max, at least 0.2 m apart");
          }
          p.region = {r[0], r[1], r[2], r[3]};
          check_inside(node["region"], join(key, "region"), {{r[0], r[1]}, {r[2], r[3]}});
        }
        break;
      }
      case PathSpec::Kind::kDoorway:
      case PathSpec::Kind::kUTurn: {
        if (!need("from") || !need("to")) break;
        const auto from = vec2(node["from"], join(key, "from"));
        const auto to = vec2(node["to"], join(key, "to"));
        if (from && to) {
          if ((*from - *to).norm() < 0.1)
            error(node["to"], join(key, "to"), "from and to are the same place");
          p.points = {{*from, 0}, {*to, 0}};
          check_inside(node["from"], join(key, "from"), {*from});
          check_inside(node["to"], join(key, "to"), {*to});
        }
        p.every_s = number(node["every_s"], join(key, "every_s"), 0, 0, 3600, "s");
        p.turn_at = number(node["turn_at"], join(key, "turn_at"), p.turn_at, 0.05, 1);
        break;
      }
      case PathSpec::Kind::kStand:
      case PathSpec::Kind::kSpin: {
        if (!need("at")) break;
        if (auto xy = vec2(node["at"], join(key, "at"))) {
          check_inside(node["at"], join(key, "at"), {*xy});
          p.points = {{*xy, 0}};
        }
        break;
      }
    }
    return p;
  }

  void read_people(const YAML::Node& node, Scenario& s) {
    if (!node.IsSequence()) {
      error(node, "people", "expected a list of { id, height_m, path }");
      return;
    }
    std::map<std::uint32_t, YAML::Node> ids;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const auto item = node[i];
      const auto key = "people[" + std::to_string(i) + "]";
      Person p;
      p.id = static_cast<std::uint32_t>(i + 1);
      if (!is_map(item, key, "{ id, height_m, path }")) continue;
      keys(item, key,
           {"id", "height_m", "shirt", "trousers", "reflectivity", "start_s", "end_s", "path",
            "beside", "offset_m"});
      p.id = static_cast<std::uint32_t>(integer(item["id"], join(key, "id"), p.id, 1, 999));
      if (const auto it = ids.find(p.id); it != ids.end()) {
        error(item["id"] ? item["id"] : item, join(key, "id"),
              "person id " + std::to_string(p.id) + " is used twice",
              "first at line " + std::to_string(it->second.Mark().line + 1));
      }
      ids.emplace(p.id, item);
      p.height_m = number(item["height_m"], join(key, "height_m"), p.height_m, 1.0, 2.3, "m");
      p.shirt = colour(item["shirt"], join(key, "shirt"), p.shirt);
      p.trousers = colour(item["trousers"], join(key, "trousers"), p.trousers);
      p.reflectivity = number(item["reflectivity"], join(key, "reflectivity"), 0.5, 0, 1);
      p.start_s = number(item["start_s"], join(key, "start_s"), 0, 0, 86400, "s");
      p.end_s = number(item["end_s"], join(key, "end_s"), -1, -1, 86400, "s");
      if (p.end_s >= 0 && p.end_s <= p.start_s) {
        error(item["end_s"], join(key, "end_s"), "end_s must be after start_s");
      }
      const bool has_path = static_cast<bool>(item["path"]);
      const bool has_beside = static_cast<bool>(item["beside"]);
      if (has_path == has_beside) {
        error(item, join(key, "path"),
              has_path
                  ? "give path or beside, not both"
                  : "missing: expected path: { kind, ... } or beside: ID (walks next to them)");
      } else if (has_path) {
        p.path = read_path(item["path"], join(key, "path"));
      } else {
        p.beside =
            static_cast<std::uint32_t>(integer(item["beside"], join(key, "beside"), 0, 1, 999));
        p.beside_offset_m = number(item["offset_m"], join(key, "offset_m"), 0.6, -3, 3, "m");
      }
      s.people.push_back(p);
    }
    for (std::size_t i = 0; i < s.people.size(); ++i) {
      const auto& p = s.people[i];
      if (!p.beside) continue;
      const auto other = std::find_if(s.people.begin(), s.people.end(),
                                      [&](const Person& q) { return q.id == *p.beside; });
      const auto where = node[i]["beside"];
      if (other == s.people.end()) {
        error(where, "people[" + std::to_string(i) + "].beside",
              "no person with id " + std::to_string(*p.beside));
      } else if (other->beside) {
        error(
            where, "people[" + std::to_string(i) + "].beside",
            "person " + std::to_string(other->id) + " walks beside someone too: give them a path");
      }
    }
  }

  void read_crowd(const YAML::Node& node, Scenario& s) {
    if (!is_map(node, "crowd", "{ count, region: [x_min, y_min, x_max, y_max] }")) return;
    keys(node, "crowd", {"count", "region", "heights_m", "speed_mps"});
    if (!node["count"]) error(node, "crowd.count", "missing: expected how many people, 1..64");
    const auto count = integer(node["count"], "crowd.count", 0, 1, 64);
    if (!node["region"]) {
      error(node, "crowd.region", "missing: expected [x_min, y_min, x_max, y_max] in metres");
      return;
    }
    const auto r =
        numbers(node["region"], "crowd.region", 4, "[x_min, y_min, x_max, y_max] in metres");
    std::vector<double> heights = {1.55, 1.95}, speeds = {0.8, 1.4};
    if (node["heights_m"])
      heights = numbers(node["heights_m"], "crowd.heights_m", 2, "[min, max] in metres", 1.0, 2.3);
    if (node["speed_mps"])
      speeds = numbers(node["speed_mps"], "crowd.speed_mps", 2, "[min, max] in m/s", 0.05, 5);
    if (r.size() != 4 || heights.size() != 2 || speeds.size() != 2) return;
    if (r[2] - r[0] < 0.2 || r[3] - r[1] < 0.2) {
      error(node["region"], "crowd.region",
            "expected x_min < x_max and y_min < y_max, at least 0.2 m apart");
      return;
    }
    if (heights[0] > heights[1] || speeds[0] > speeds[1]) {
      error(node, "crowd", "heights_m and speed_mps are [min, max]: min must not exceed max");
      return;
    }
    check_inside(node["region"], "crowd.region", {{r[0], r[1]}, {r[2], r[3]}});
    // The crowd is drawn from the scenario seed: the same file gives the same people.
    std::mt19937_64 rng(s.seed * 7919 + 17);
    std::uint32_t next_id = 1;
    for (const auto& p : s.people) next_id = std::max(next_id, p.id + 1);
    if (next_id + count > 1000) {
      error(node["count"], "crowd.count",
            "person ids would pass 999 (the crowd takes ids from " + std::to_string(next_id) +
                " on)");
      return;
    }
    for (std::uint64_t i = 0; i < count; ++i) {
      Person p;
      p.id = next_id++;
      std::uniform_real_distribution<double> u(0, 1);
      p.height_m = heights[0] + (heights[1] - heights[0]) * u(rng);
      p.path.kind = PathSpec::Kind::kRandomWalk;
      p.path.region = {r[0], r[1], r[2], r[3]};
      p.path.speed_mps = speeds[0] + (speeds[1] - speeds[0]) * u(rng);
      p.shirt = {static_cast<std::uint8_t>(40 + 200 * u(rng)),
                 static_cast<std::uint8_t>(40 + 200 * u(rng)),
                 static_cast<std::uint8_t>(40 + 200 * u(rng))};
      p.reflectivity = 0.3 + 0.5 * u(rng);
      s.people.push_back(p);
    }
  }

  Robot read_robot(const YAML::Node& node) {
    Robot r;
    if (!is_map(node, "robot", "{ path, base_size, marker, odometry }")) return r;
    keys(node, "robot", {"path", "base_size", "material", "marker", "odometry"});
    if (node["path"]) {
      r.path = read_path(node["path"], "robot.path", true);
    } else {
      error(node, "robot.path", "missing: expected path: { kind, ... }");
    }
    if (node["base_size"]) {
      if (auto v =
              vec3(node["base_size"], "robot.base_size", "[x, y, z] in metres, 0.1..2", 0.1, 2)) {
        r.base_size = *v;
      }
    }
    r.material = material(node["material"], "robot.material", r.material);
    if (const auto m = node["marker"]) {
      if (is_map(m, "robot.marker", "{ cube_size_m, tag_size_m, centre_height_m, tag_ids }")) {
        keys(m, "robot.marker", {"cube_size_m", "tag_size_m", "centre_height_m", "tag_ids"});
        auto& mk = r.marker;
        mk.cube_size_m =
            number(m["cube_size_m"], "robot.marker.cube_size_m", mk.cube_size_m, 0.05, 2, "m");
        mk.tag_size_m =
            number(m["tag_size_m"], "robot.marker.tag_size_m", mk.tag_size_m, 0.02, 2, "m");
        mk.centre_height_m = number(m["centre_height_m"], "robot.marker.centre_height_m",
                                    mk.centre_height_m, 0.1, 3, "m");
        if (m["tag_ids"]) {
          const auto ids = numbers(m["tag_ids"], "robot.marker.tag_ids", 5,
                                   "five tag36h11 ids (front, left, back, right, top)", 0, 586);
          for (std::size_t i = 0; i < ids.size(); ++i) mk.tag_ids[i] = static_cast<int>(ids[i]);
        }
        if (mk.tag_size_m >= mk.cube_size_m) {
          error(m, "robot.marker.tag_size_m", "the tag must be smaller than the cube face");
        }
      }
    }
    if (r.marker.centre_height_m - r.marker.cube_size_m / 2 < r.base_size.z()) {
      error(node["marker"] ? node["marker"] : node, "robot.marker.centre_height_m",
            "the cube would sink into the robot base (base height " + number_text(r.base_size.z()) +
                " m)");
    }
    if (const auto o = node["odometry"]) {
      if (is_map(o, "robot.odometry",
                 "{ rate_hz, drift_per_m, yaw_drift_deg_per_m, yaw_drift_deg_per_rad }")) {
        keys(o, "robot.odometry",
             {"rate_hz", "drift_per_m", "yaw_drift_deg_per_m", "yaw_drift_deg_per_rad"});
        auto& od = r.odometry;
        od.enabled = true;
        od.rate_hz = number(o["rate_hz"], "robot.odometry.rate_hz", od.rate_hz, 1, 1000, "Hz");
        od.drift_per_m =
            number(o["drift_per_m"], "robot.odometry.drift_per_m", od.drift_per_m, 0, 1);
        od.yaw_drift_deg_per_m =
            number(o["yaw_drift_deg_per_m"], "robot.odometry.yaw_drift_deg_per_m",
                   od.yaw_drift_deg_per_m, 0, 45);
        od.yaw_drift_deg_per_rad =
            number(o["yaw_drift_deg_per_rad"], "robot.odometry.yaw_drift_deg_per_rad",
                   od.yaw_drift_deg_per_rad, 0, 45);
      }
    }
    return r;
  }

  Arm read_arm(const YAML::Node& node) {
    Arm arm;
    if (!is_map(node, "arm", "{ links: [ {from, to, radius} ], material }")) return arm;
    keys(node, "arm", {"links", "material"});
    arm.material = material(node["material"], "arm.material", arm.material);
    const auto links = node["links"];
    if (!links || !links.IsSequence() || links.size() == 0) {
      error(links ? links : node, "arm.links",
            "expected a list of { from: [x, y, z], to: [x, y, z], radius }");
      return arm;
    }
    for (std::size_t i = 0; i < links.size(); ++i) {
      const auto key = "arm.links[" + std::to_string(i) + "]";
      const auto l = links[i];
      if (!is_map(l, key, "{ from: [x, y, z], to: [x, y, z], radius }")) continue;
      keys(l, key, {"from", "to", "radius"});
      Capsule c;
      const auto a =
          l["from"] ? vec3(l["from"], join(key, "from"), "[x, y, z] in metres") : std::nullopt;
      const auto b = l["to"] ? vec3(l["to"], join(key, "to"), "[x, y, z] in metres") : std::nullopt;
      if (!a || !b) {
        if (!l["from"] || !l["to"]) error(l, key, "expected from: [x, y, z] and to: [x, y, z]");
        continue;
      }
      c.a = *a;
      c.b = *b;
      c.radius = number(l["radius"], join(key, "radius"), 0.06, 0.005, 1, "m");
      arm.links.push_back(c);
    }
    return arm;
  }

  // What moves or looks must be inside the room (read first, so its size is known here).
  void check_inside(const YAML::Node& node, const std::string& key,
                    const std::vector<Eigen::Vector2d>& points) {
    for (const auto& p : points) {
      if (p.x() < 0 || p.y() < 0 || p.x() > room_.x() || p.y() > room_.y()) {
        error(node, key,
              "(" + number_text(p.x()) + ", " + number_text(p.y()) + ") is outside the room",
              "the room spans [0, " + number_text(room_.x()) + "] x [0, " + number_text(room_.y()) +
                  "]");
        return;
      }
    }
  }

  const files::YamlDocument& yaml_;
  files::Diagnostics& diags_;
  Eigen::Vector3d room_{8, 6, 3};
  std::uint64_t camera_count_ = 0;
  std::vector<std::pair<std::string, YAML::Node>> mounted_;  // cameras on the robot, by name
};

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file,
                        files::Diagnostics& diagnostics) {
  // Crowds and waypoint lists make scenarios longer than other configuration files.
  const auto yaml = files::parse_yaml(
      file, text, "scenario file", {.max_bytes = kMaxBytes, .max_nodes = 1'000'000}, diagnostics);
  if (!yaml) return {};
  try {
    return ScenarioReader(*yaml, diagnostics).read(yaml->root());
  } catch (const YAML::Exception& e) {  // a value yaml-cpp could not convert
    diagnostics.error(yaml->at(e.mark), "", e.msg);
    return {};
  }
}

Scenario load_scenario(const std::filesystem::path& file, files::Diagnostics& diagnostics) {
  const auto text = files::read_config_file(file, kMaxBytes, "scenario file", diagnostics);
  if (!text) return {};
  auto s = parse_scenario(*text, file.string(), diagnostics);
  s.file = file;
  return s;
}

Scenario load_scenario_or_throw(const std::filesystem::path& file) {
  return files::load_or_throw(file, load_scenario);
}

}  // namespace ptg::sim
