#include "components/marker/cube_model_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <stdexcept>

#include "components/files/yaml_reading.hpp"

namespace ptg::marker {
namespace {

constexpr std::uintmax_t kMaxBytes = 1 << 20;

class Reader {
 public:
  Reader(const files::YamlDocument& yaml, files::Diagnostics& diags) : yaml_(yaml), diags_(diags) {}

  void error(const YAML::Node& node, const std::string& key, const std::string& message,
             const std::string& hint = {}) {
    diags_.error(yaml_.at(node.Mark()), key, message, hint);
  }

  void only_keys(const YAML::Node& map, const std::string& where,
                 std::initializer_list<const char*> keys) {
    std::vector<std::string> known(keys.begin(), keys.end());
    for (const auto& kv : map) {
      const auto k = kv.first.Scalar();
      if (std::find(known.begin(), known.end(), k) == known.end()) {
        std::string key = where;
        if (!key.empty()) key += '.';
        key += k;
        diags_.error(yaml_.at(kv.first.Mark()), key, "unknown key '" + k + "'",
                     files::suggestion(k, known));
      }
    }
  }

  std::optional<double> number(const YAML::Node& node, const std::string& key, double lo, double hi,
                               const char* unit) {
    try {
      const double v = node.as<double>();
      if (std::isfinite(v) && v > lo && v < hi) return v;
    } catch (const YAML::Exception&) {
    }
    error(node, key,
          "expected a number in (" + trim(lo) + ", " + trim(hi) + ")" +
              (unit[0] != '\0' ? std::string(" ") + unit : std::string()));
    return std::nullopt;
  }

  std::optional<std::string> text(const YAML::Node& node, const std::string& key) {
    if (node.IsScalar() && !node.Scalar().empty()) return node.Scalar();
    error(node, key, "expected a non-empty name");
    return std::nullopt;
  }

  std::optional<Eigen::Vector3d> vector3(const YAML::Node& node, const std::string& key,
                                         const char* what) {
    try {
      if (node.IsSequence() && node.size() == 3) {
        const Eigen::Vector3d v(node[0].as<double>(), node[1].as<double>(), node[2].as<double>());
        if (v.allFinite()) return v;
      }
    } catch (const YAML::Exception&) {
    }
    error(node, key, std::string("expected [x, y, z], three finite numbers (") + what + ")");
    return std::nullopt;
  }

  // position: [x, y, z] (m) with rpy_deg: [roll, pitch, yaw] or, for an optical frame,
  // look_at: [x, y, z]; neither: no rotation.
  std::optional<Eigen::Isometry3d> pose(const YAML::Node& node, const std::string& key,
                                        bool allow_look_at) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    bool ok = true;
    if (const auto p = node["position"]) {
      if (const auto v = vector3(p, key + ".position", "m"))
        pose.translation() = *v;
      else
        ok = false;
    } else {
      error(node, key + ".position", "missing: expected position: [x, y, z] in metres");
      ok = false;
    }
    const auto rpy = node["rpy_deg"];
    const auto look = node["look_at"];
    if (rpy && look) {
      error(look, key + ".look_at", "give rpy_deg or look_at, not both");
      return std::nullopt;
    }
    if (rpy) {
      if (const auto v = vector3(rpy, key + ".rpy_deg", "roll, pitch, yaw in degrees")) {
        pose.linear() = rotation_from_rpy_deg(v->x(), v->y(), v->z());
      } else {
        ok = false;
      }
    } else if (look) {
      if (!allow_look_at) {
        error(look, key + ".look_at", "look_at is for cameras; give rpy_deg");
        return std::nullopt;
      }
      if (const auto v = vector3(look, key + ".look_at", "m, the point the camera looks at")) {
        if (const auto optical = optical_look_at(pose.translation(), *v)) {
          pose = *optical;
        } else {
          error(look, key + ".look_at",
                "the camera would look straight up or down, or at its own position: no image "
                "up direction");
          ok = false;
        }
      } else {
        ok = false;
      }
    }
    return ok ? std::optional(pose) : std::nullopt;
  }

 private:
  static std::string trim(double v) {  // the shortest form that reads back: 0.5, 5
    std::array<char, 32> buf{};
    const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr;
    return {buf.data(), end};
  }

  const files::YamlDocument& yaml_;
  files::Diagnostics& diags_;
};

}  // namespace

CubeModel parse_cube_model(const std::string& text, const std::string& file,
                           files::Diagnostics& diagnostics) {
  CubeModel model;
  const auto yaml =
      files::parse_yaml(file, text, "cube model file", {.max_bytes = kMaxBytes}, diagnostics);
  if (!yaml) return model;
  Reader r(*yaml, diagnostics);
  try {
    const YAML::Node& root = yaml->root();
    if (!root.IsMap()) {
      diagnostics.error(yaml->at(root.Mark()), "", "expected a map with tag_size_m and tags");
      return model;
    }
    r.only_keys(
        root, "",
        {"cube_frame", "chassis_frame", "tag_size_m", "cube_size_m", "tags", "chassis", "cameras"});
    if (const auto n = root["cube_frame"]) {
      if (const auto v = r.text(n, "cube_frame")) model.cube_frame = *v;
    }
    if (const auto n = root["chassis_frame"]) {
      if (const auto v = r.text(n, "chassis_frame")) model.chassis_frame = *v;
    }
    if (const auto n = root["tag_size_m"]) {
      if (const auto v = r.number(n, "tag_size_m", 0, 5, "m")) model.tag_size_m = *v;
    } else {
      diagnostics.error({file, 0, 0}, "tag_size_m",
                        "missing: expected the tags' black square edge in metres");
    }
    std::optional<double> cube_size;
    if (const auto n = root["cube_size_m"]) cube_size = r.number(n, "cube_size_m", 0, 5, "m");

    const auto tags = root["tags"];
    if (!tags || !tags.IsSequence() || tags.size() == 0) {
      diagnostics.error(tags ? yaml->at(tags.Mark()) : files::SourceLocation{file, 0, 0}, "tags",
                        "expected a list of tags: - { id: N, face: front|left|back|right|top } "
                        "or - { id: N, position: [x, y, z], rpy_deg: [r, p, y] }");
    } else {
      for (std::size_t i = 0; i < tags.size(); ++i) {
        const auto& t = tags[i];
        const std::string key = "tags[" + std::to_string(i) + "]";
        if (!t.IsMap()) {
          r.error(t, key, "expected a map { id, face } or { id, position, rpy_deg }");
          continue;
        }
        r.only_keys(t, key, {"id", "face", "position", "rpy_deg"});
        CubeTag tag;
        bool ok = true;
        try {
          tag.id = t["id"].as<int>();
          if (tag.id < 0 || tag.id >= 587) throw YAML::Exception(t["id"].Mark(), "");
        } catch (const YAML::Exception&) {
          r.error(t["id"] ? t["id"] : t, key + ".id",
                  "expected the tag's id, an integer in [0, 586] (tag36h11)");
          ok = false;
        }
        if (const auto face = t["face"]) {
          if (t["position"] || t["rpy_deg"]) {
            r.error(face, key + ".face", "give face or position/rpy_deg, not both");
            ok = false;
          } else if (const auto f = face_from_name(face.Scalar()); !f) {
            r.error(face, key + ".face", "unknown face '" + face.Scalar() + "'",
                    files::suggestion(face.Scalar(), {"front", "left", "back", "right", "top"}));
            ok = false;
          } else if (!cube_size) {
            r.error(face, key + ".face",
                    "a tag given by its face needs cube_size_m (the cube's edge, m)");
            ok = false;
          } else {
            tag.cube_T_tag = face_pose(*f, *cube_size);
          }
        } else if (const auto pose = r.pose(t, key, false)) {
          tag.cube_T_tag = *pose;
        } else {
          ok = false;
        }
        if (ok) model.tags.push_back(tag);
      }
    }
    if (const auto n = root["chassis"]) {
      r.only_keys(n, "chassis", {"position", "rpy_deg"});
      if (const auto pose = r.pose(n, "chassis", false)) model.cube_T_chassis = *pose;
    }
    if (const auto cams = root["cameras"]) {
      if (!cams.IsSequence()) {
        r.error(cams, "cameras", "expected a list of - { frame, position, look_at | rpy_deg }");
      } else {
        for (std::size_t i = 0; i < cams.size(); ++i) {
          const auto& c = cams[i];
          const std::string key = "cameras[" + std::to_string(i) + "]";
          if (!c.IsMap()) {
            r.error(c, key, "expected a map { frame, position, look_at | rpy_deg }");
            continue;
          }
          r.only_keys(c, key, {"frame", "position", "rpy_deg", "look_at"});
          MountedCamera camera;
          const auto frame = c["frame"] ? r.text(c["frame"], key + ".frame") : std::nullopt;
          if (!c["frame"]) r.error(c, key + ".frame", "missing: the camera's optical frame id");
          const auto pose = r.pose(c, key, true);
          if (frame && pose) model.cameras.push_back({*frame, *pose});
        }
      }
    }
    if (!diagnostics.has_errors()) {
      for (const auto& p : model.problems()) diagnostics.error({file, 0, 0}, "", p);
    }
  } catch (const YAML::Exception& e) {
    diagnostics.error(yaml->at(e.mark), "", e.msg);  // a value yaml-cpp could not convert
  }
  return model;
}

CubeModel load_cube_model(const std::filesystem::path& file, files::Diagnostics& diagnostics) {
  const auto text = files::read_config_file(file, kMaxBytes, "cube model file", diagnostics);
  return text ? parse_cube_model(*text, file.string(), diagnostics) : CubeModel{};
}

CubeModel load_cube_model_or_throw(const std::filesystem::path& file) {
  return files::load_or_throw(file, load_cube_model);
}

}  // namespace ptg::marker
