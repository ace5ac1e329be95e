#include "components/counter/zones_file.hpp"

#include <cmath>
#include <stdexcept>

#include "components/files/yaml_reading.hpp"

namespace ptg::counting {
namespace {

constexpr std::uintmax_t kMaxBytes = 1 << 20;

Polygon read_polygon(const YAML::Node& node, const std::string& key,
                     const files::YamlDocument& yaml, files::Diagnostics& diags) {
  Polygon p;
  if (!node) {
    diags.error({yaml.file(), 0, 0}, key, "missing: expected a polygon [[x, y], ...] in metres");
    return p;
  }
  if (!node.IsSequence()) {
    diags.error(yaml.at(node.Mark()), key, "expected a list of [x, y] points in metres");
    return p;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const auto& v = node[i];
    const std::string where = key + "[" + std::to_string(i) + "]";
    try {
      if (!v.IsSequence() || v.size() != 2) throw YAML::Exception(v.Mark(), "");
      const FloorPoint point{v[0].as<double>(), v[1].as<double>()};
      if (!std::isfinite(point.x) || !std::isfinite(point.y)) throw YAML::Exception(v.Mark(), "");
      p.vertices.push_back(point);
    } catch (const YAML::Exception&) {
      diags.error(yaml.at(v.Mark()), where, "expected a point [x, y] of two finite numbers (m)");
    }
  }
  if (const auto problem = polygon_problem(p)) diags.error(yaml.at(node.Mark()), key, *problem);
  return p;
}

}  // namespace

Zones parse_zones(const std::string& text, const std::string& file,
                  files::Diagnostics& diagnostics) {
  Zones z;
  const auto yaml =
      files::parse_yaml(file, text, "zones file", {.max_bytes = kMaxBytes}, diagnostics);
  if (!yaml) return z;
  const YAML::Node& root = yaml->root();
  if (!root.IsMap()) {
    diagnostics.error(yaml->at(root.Mark()), "", "expected a map with keys a and b");
    return z;
  }
  for (const auto& kv : root) {
    const auto k = kv.first.Scalar();
    if (k != "a" && k != "b") {
      diagnostics.error(yaml->at(kv.first.Mark()), k, "unknown key '" + k + "'",
                        files::suggestion(k, {"a", "b"}));
    }
  }
  const std::size_t before = diagnostics.errors();
  z.a = read_polygon(root["a"], "a", *yaml, diagnostics);
  z.b = read_polygon(root["b"], "b", *yaml, diagnostics);
  if (diagnostics.errors() == before) {
    if (const auto problem = zones_problem(z)) {
      diagnostics.error(yaml->at(root["b"].Mark()), "b", *problem);
    }
  }
  return z;
}

Zones load_zones(const std::filesystem::path& file, files::Diagnostics& diagnostics) {
  const auto text = files::read_config_file(file, kMaxBytes, "zones file", diagnostics);
  return text ? parse_zones(*text, file.string(), diagnostics) : Zones{};
}

Zones load_zones_or_throw(const std::filesystem::path& file) {
  return files::load_or_throw(file, load_zones);
}

}  // namespace ptg::counting
