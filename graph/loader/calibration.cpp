#include "graph/loader/calibration.hpp"

#include <cmath>
#include <map>

#include "components/files/yaml_reading.hpp"

namespace ptg::graph {

namespace {

constexpr std::uintmax_t kMaxBytes = 1U << 20U;
constexpr double kPi = 3.14159265358979323846;

class CalibrationReader {
 public:
  CalibrationReader(const files::YamlDocument& yaml, Diagnostics& diagnostics)
      : yaml_(yaml), diags_(diagnostics) {}

  CalibrationFile read(const YAML::Node& root) {
    CalibrationFile out;
    if (!root.IsMap() || (!root["transforms"] && !root["ground_planes"])) {
      diags_.error(at(root.Mark()), "transforms",
                   "expected a mapping with transforms: [ {parent, child, translation, rotation} "
                   "] and/or ground_planes: [ {frame, plane} ]");
      return out;
    }
    for (const auto& kv : root) {
      const auto k = kv.first.Scalar();
      if (k != "transforms" && k != "ground_planes") {
        diags_.error(at(kv.first.Mark()), k, "unknown key", "expected transforms, ground_planes");
      }
    }
    if (const auto list = root["transforms"]) read_transforms(list, out.transforms);
    if (const auto list = root["ground_planes"]) read_ground_planes(list, out.ground_planes);
    return out;
  }

 private:
  void read_transforms(const YAML::Node& list, std::vector<StaticTransform>& out) {
    if (!list.IsSequence()) {
      diags_.error(at(list.Mark()), "transforms", "expected a list of transforms");
      return;
    }
    std::map<std::string, SourceLocation> parents_of;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto key = "transforms[" + std::to_string(i) + "]";
      if (auto t = transform(list[i], key)) {
        if (const auto it = parents_of.find(t->child); it != parents_of.end()) {
          diags_.error(t->where, key + ".child", "frame '" + t->child + "' already has a parent",
                       "first given at " + it->second.file + ":" + std::to_string(it->second.line));
          continue;
        }
        parents_of.emplace(t->child, t->where);
        out.push_back(std::move(*t));
      }
    }
  }

  void read_ground_planes(const YAML::Node& list, std::vector<StoredGroundPlane>& out) {
    if (!list.IsSequence()) {
      diags_.error(at(list.Mark()), "ground_planes", "expected a list of { frame, plane }");
      return;
    }
    std::map<std::string, SourceLocation> first_of;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto key = "ground_planes[" + std::to_string(i) + "]";
      if (auto g = ground_plane(list[i], key)) {
        if (const auto it = first_of.find(g->frame); it != first_of.end()) {
          diags_.error(g->where, key + ".frame",
                       "frame '" + g->frame + "' already has a ground plane",
                       "first given at " + it->second.file + ":" + std::to_string(it->second.line));
          continue;
        }
        first_of.emplace(g->frame, g->where);
        out.push_back(std::move(*g));
      }
    }
  }

  std::optional<StoredGroundPlane> ground_plane(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) {
      diags_.error(at(node.Mark()), key, "expected { frame, plane: [a, b, c, d] }");
      return std::nullopt;
    }
    StoredGroundPlane g;
    g.where = at(node.Mark());
    for (const auto& kv : node) {
      const auto k = kv.first.Scalar();
      if (k != "frame" && k != "plane") {
        diags_.error(at(kv.first.Mark()), std::string(key).append(".").append(k), "unknown key",
                     "expected frame and plane");
        return std::nullopt;
      }
    }
    const auto frame = node["frame"];
    if (!frame || !frame.IsScalar() || frame.Scalar().empty()) {
      diags_.error(frame ? at(frame.Mark()) : g.where, key + ".frame", "expected a frame name");
      return std::nullopt;
    }
    g.frame = frame.Scalar();
    if (!node["plane"]) {
      diags_.error(g.where, key + ".plane",
                   "missing: expected [a, b, c, d], a x + b y + c z + d = 0 in the frame");
      return std::nullopt;
    }
    const auto c =
        numbers(node["plane"], key + ".plane", 4, "[a, b, c, d] (a x + b y + c z + d = 0)");
    if (!c) return std::nullopt;
    const double norm = std::sqrt((*c)[0] * (*c)[0] + (*c)[1] * (*c)[1] + (*c)[2] * (*c)[2]);
    if (std::fabs(norm - 1) > 1e-3) {
      std::ostringstream n;
      n << norm;
      diags_.error(at(node["plane"].Mark()), key + ".plane",
                   "the normal (a, b, c) has length " + n.str() + ", expected 1");
      return std::nullopt;
    }
    if ((*c)[3] <= 0) {
      diags_.error(at(node["plane"].Mark()), key + ".plane",
                   "d must be > 0: the camera's height above its floor, with (a, b, c) pointing "
                   "from the floor towards the camera");
      return std::nullopt;
    }
    for (std::size_t i = 0; i < 4; ++i) g.plane[i] = (*c)[i] / norm;
    return g;
  }

  SourceLocation at(const YAML::Mark& m) const { return yaml_.at(m); }

  std::optional<std::vector<double>> numbers(const YAML::Node& node, const std::string& key,
                                             std::size_t count, const char* what) {
    if (!node.IsSequence() || node.size() != count) {
      diags_.error(at(node.Mark()), key, std::string("expected ") + what);
      return std::nullopt;
    }
    std::vector<double> v;
    for (const auto& item : node) {
      double x = 0;
      if (!item.IsScalar() || !YAML::convert<double>::decode(item, x) || !std::isfinite(x)) {
        diags_.error(at(item.Mark()), key,
                     std::string("expected ") + what + ", got '" +
                         (item.IsScalar() ? item.Scalar() : "a list") + "'");
        return std::nullopt;
      }
      v.push_back(x);
    }
    return v;
  }

  std::optional<StaticTransform> transform(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) {
      diags_.error(at(node.Mark()), key, "expected { parent, child, translation, rotation }");
      return std::nullopt;
    }
    StaticTransform t;
    t.where = at(node.Mark());
    bool ok = true;
    for (const auto& kv : node) {
      const auto k = kv.first.Scalar();
      if (k != "parent" && k != "child" && k != "translation" && k != "rotation" &&
          k != "rpy_deg") {
        diags_.error(at(kv.first.Mark()), std::string(key).append(".").append(k), "unknown key",
                     "expected parent, child, translation, and rotation (x y z w) or rpy_deg");
        ok = false;
      }
    }
    for (const char* name : {"parent", "child"}) {
      const auto v = node[name];
      if (!v || !v.IsScalar() || v.Scalar().empty()) {
        diags_.error(v ? at(v.Mark()) : t.where, key + "." + name, "expected a frame name");
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    t.parent = node["parent"].Scalar();
    t.child = node["child"].Scalar();
    if (t.parent == t.child) {
      diags_.error(t.where, key, "frame '" + t.child + "' cannot be its own parent");
      return std::nullopt;
    }
    if (!node["translation"]) {
      diags_.error(t.where, key + ".translation", "missing: expected [x, y, z] in metres");
      return std::nullopt;
    }
    const auto tr = numbers(node["translation"], key + ".translation", 3, "[x, y, z] in metres");
    if (!tr) return std::nullopt;
    std::copy(tr->begin(), tr->end(), t.translation.begin());
    const bool has_q = static_cast<bool>(node["rotation"]);
    const bool has_rpy = static_cast<bool>(node["rpy_deg"]);
    if (has_q == has_rpy) {
      diags_.error(t.where, key + ".rotation",
                   has_q
                       ? "give rotation or rpy_deg, not both"
                       : "missing: expected rotation: [x, y, z, w] or rpy_deg: [roll, pitch, yaw]");
      return std::nullopt;
    }
    if (has_q) {
      const auto q = numbers(node["rotation"], key + ".rotation", 4, "a quaternion [x, y, z, w]");
      if (!q) return std::nullopt;
      const double norm =
          std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1] + (*q)[2] * (*q)[2] + (*q)[3] * (*q)[3]);
      if (std::fabs(norm - 1) > 1e-3) {
        std::ostringstream n;
        n << norm;
        diags_.error(at(node["rotation"].Mark()), key + ".rotation",
                     "the quaternion's norm is " + n.str() + ", expected 1 (x, y, z, w)");
        return std::nullopt;
      }
      for (int i = 0; i < 4; ++i)
        t.rotation[static_cast<std::size_t>(i)] = (*q)[static_cast<std::size_t>(i)] / norm;
    } else {
      const auto rpy =
          numbers(node["rpy_deg"], key + ".rpy_deg", 3, "[roll, pitch, yaw] in degrees");
      if (!rpy) return std::nullopt;
      // R = Rz(yaw) * Ry(pitch) * Rx(roll), as a quaternion.
      const double r = (*rpy)[0] * kPi / 360;
      const double p = (*rpy)[1] * kPi / 360;
      const double y = (*rpy)[2] * kPi / 360;
      const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p);
      const double cy = std::cos(y), sy = std::sin(y);
      t.rotation = {sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                    cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy};
    }
    return t;
  }

  const files::YamlDocument& yaml_;
  Diagnostics& diags_;
};

}  // namespace

CalibrationFile load_calibration_file(const std::filesystem::path& file,
                                      const SourceLocation& referenced_at,
                                      Diagnostics& diagnostics) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    diagnostics.error(referenced_at, "frames.calibration",
                      "calibration file '" + file.string() + "' does not exist");
    return {};
  }
  const auto yaml =
      files::read_yaml_file(file, "calibration file", {.max_bytes = kMaxBytes}, diagnostics);
  if (!yaml) return {};
  return CalibrationReader(*yaml, diagnostics).read(yaml->root());
}

}  // namespace ptg::graph
