#include "graph/loader/loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "components/files/yaml_reading.hpp"
#include "graph/loader/node_reader.hpp"
#include "graph/model/names.hpp"

namespace ptg::graph {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTopKeys[] = {"graph", "dds",        "include",   "hosts",
                                    "lan",   "components", "replicate", "frames"};
constexpr const char* kComponentKeys[] = {"type", "host", "params", "inputs", "outputs", "restart"};

std::vector<std::string> names_of(const auto& keys) {
  return {std::begin(keys), std::end(keys)};
}

// What differs between two declarations of one component, for the message; empty when they
// declare the same thing.
std::string declaration_difference(const ComponentDecl& a, const ComponentDecl& b) {
  const auto host = [](const ComponentDecl& c) { return c.host ? c.host->value : ""; };
  const auto restart = [](const ComponentDecl& c) { return c.restart ? c.restart->value : ""; };
  if (a.type.value != b.type.value)
    return "type " + a.type.value + " there, " + b.type.value + " here";
  if (host(a) != host(b)) return "host " + host(a) + " there, " + host(b) + " here";
  if (restart(a) != restart(b)) return "restart differs";
  const auto params = [](const ComponentDecl& c) {
    std::map<std::string, std::string> m;
    for (const auto& p : c.params) {
      m[p.name] =
          p.text + "/" + std::to_string(static_cast<int>(p.kind)) + (p.is_scalar ? "" : "[]");
    }
    return m;
  };
  if (params(a) != params(b)) return "params differ";
  const auto ports = [](const std::vector<PortBinding>& list) {
    std::map<std::string, std::string> m;
    for (const auto& p : list) {
      m[p.port] = p.topic + (p.feedback ? " feedback" : "") + (p.external ? " external" : "") +
                  (p.reliable ? (*p.reliable ? " reliable" : " best-effort") : "") +
                  (p.depth ? " depth " + std::to_string(*p.depth) : "") +
                  (p.transient_local ? (*p.transient_local ? " transient" : " volatile") : "") +
                  (p.drop_newest ? " drop-newest" : "");
    }
    return m;
  };
  if (ports(a.inputs) != ports(b.inputs)) return "inputs differ";
  if (ports(a.outputs) != ports(b.outputs)) return "outputs differ";
  return "";
}

class FileLoader : private YamlNodeReader {
 public:
  FileLoader(GraphDocument& doc, Diagnostics& diags, const LoadLimits& limits)
      : YamlNodeReader(diags), doc_(doc), limits_(limits) {}

  void load_file(const fs::path& path, const SourceLocation& included_from) {
    const std::string name = path.lexically_normal().string();
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status)) {
      diags_.error(included_from.file.empty() ? SourceLocation{name, 0, 0} : included_from,
                   included_from.file.empty() ? "" : "include",
                   "cannot open '" + name + "': no such file");
      doc_.parsed_all = false;
      return;
    }
    if (fs::is_directory(status)) {
      diags_.error(included_from.file.empty() ? SourceLocation{name, 0, 0} : included_from,
                   included_from.file.empty() ? "" : "include",
                   "'" + name + "' is a directory, expected a graph file (.yaml)");
      doc_.parsed_all = false;
      return;
    }
    const auto canonical = fs::weakly_canonical(path, ec).string();
    if (std::find(stack_.begin(), stack_.end(), canonical) != stack_.end()) {
      std::string chain;
      for (const auto& f : stack_) chain += fs::path(f).filename().string() + " -> ";
      diags_.error(included_from, "include",
                   "include cycle: " + chain + fs::path(canonical).filename().string(),
                   "remove one of the include: entries of the cycle");
      return;
    }
    if (static_cast<int>(stack_.size()) >= limits_.max_include_depth) {
      diags_.error(included_from, "include",
                   "includes nested deeper than " + std::to_string(limits_.max_include_depth));
      return;
    }
    auto text = files::read_config_file(path, limits_.max_file_bytes, "graph file", diags_);
    if (!text) {
      doc_.parsed_all = false;
      return;
    }
    stack_.push_back(canonical);
    load_text(std::move(*text), name, path.parent_path());
    stack_.pop_back();
  }

  void load_text(std::string text, const std::string& name, const fs::path& dir) {
    doc_.files.push_back(name);
    const auto parsed = files::parse_yaml(name, std::move(text), "graph file",
                                          {.max_bytes = limits_.max_file_bytes,
                                           .max_nesting = limits_.max_nesting,
                                           .max_nodes = limits_.max_nodes},
                                          diags_);
    if (!parsed) {
      doc_.parsed_all = false;
      return;
    }
    // An include reads another file in the middle of this one: its positions are its own.
    const auto* const outer = std::exchange(yaml_, &*parsed);
    const auto outer_copy = std::exchange(copied_at_, std::nullopt);
    read_root(parsed->root(), dir);
    yaml_ = outer;
    copied_at_ = outer_copy;
  }

 private:
  void read_root(const YAML::Node& root, const fs::path& dir) {
    if (!root || root.IsNull()) {
      diags_.error({yaml_->file(), 0, 0}, "",
                   "the file is empty, expected a mapping with graph:, hosts:, components:");
      return;
    }
    if (!root.IsMap()) {
      diags_.error(at(root.Mark()), "",
                   "expected a mapping with graph:, hosts:, components: at the top");
      return;
    }
    check_duplicate_keys(root, "");
    for (const auto& kv : root) {
      const std::string key = scalar_key(kv.first);
      const YAML::Node& value = kv.second;
      const auto copy = value_of(kv.first);
      if (key == "graph") {
        read_name(value);
      } else if (key == "dds") {
        read_dds(value);
      } else if (key == "include") {
        read_includes(value, dir);
      } else if (key == "hosts") {
        read_hosts(value);
      } else if (key == "lan") {
        read_lan(value);
      } else if (key == "components") {
        read_components(value, std::nullopt, "components");
      } else if (key == "replicate") {
        read_replicate(value);
      } else if (key == "frames") {
        read_frames(value, dir);
      } else {
        diags_.error(at(kv.first.Mark()), key, "unknown top-level key",
                     suggestion(key, names_of(kTopKeys)));
      }
    }
  }

  // Problems inside a value written as an alias (`t2: *tracker`) are reported at the alias:
  // the nodes it reaches carry the marks of the anchor, another component's lines.
  class CopyScope {
   public:
    CopyScope(FileLoader& loader, std::optional<SourceLocation> saved)
        : loader_(loader), saved_(std::move(saved)) {}
    CopyScope(const CopyScope&) = delete;
    CopyScope& operator=(const CopyScope&) = delete;
    ~CopyScope() { loader_.copied_at_ = std::move(saved_); }

   private:
    FileLoader& loader_;
    std::optional<SourceLocation> saved_;
  };
  [[nodiscard]] CopyScope value_of(const YAML::Node& key) {
    auto inner = copied_at_ ? copied_at_ : yaml_->alias_of_value(key);
    return {*this, std::exchange(copied_at_, std::move(inner))};
  }

  bool top_file() const { return stack_.size() <= 1; }

  // The top file names the graph; an included file's name is its own (a rig file's), kept only
  // when the top file gives none.
  void read_name(const YAML::Node& node) {
    const std::string value = text(node, "graph");
    if (value.empty() && node.IsScalar()) {
      diags_.error(at(node.Mark()), "graph", "the graph's name is empty");
      return;
    }
    if (top_file() || !doc_.name) doc_.name = Located<std::string>{value, at(node.Mark())};
  }

  // Where two files of one graph give the same setting: equal values merge, different ones are
  // an error naming both places.
  template <class T>
  bool agrees(const std::optional<Located<T>>& first, const T& value, const SourceLocation& where,
              const std::string& key, const std::string& shown, const std::string& first_shown) {
    if (!first || first->value == value) return true;
    diags_.error(where, key,
                 "the graph's files disagree: " + shown + " here, " + first_shown + " at " +
                     place(first->where),
                 "give " + key + " in one file only, or the same in both");
    return false;
  }

  static std::string place(const SourceLocation& where) {
    return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
  }

  void read_dds(const YAML::Node& node) {
    if (!expect_map(node, "dds", "DDS settings (domain:)")) return;
    for (const auto& kv : node) {
      const std::string key = scalar_key(kv.first);
      if (key == "domain") {
        if (const auto d = integer(kv.second, "dds.domain")) {
          if (*d < 0 || *d > 232) {
            diags_.error(at(kv.second.Mark()), "dds.domain",
                         "domain " + std::to_string(*d) + " is outside 0..232");
          } else if (agrees(domain_, *d, at(kv.second.Mark()), "dds.domain", std::to_string(*d),
                            domain_ ? std::to_string(domain_->value) : "")) {
            domain_ = Located<long>{*d, at(kv.second.Mark())};
            doc_.domain = *domain_;
          }
        }
      } else {
        diags_.error(at(kv.first.Mark()), "dds." + key, "unknown key", suggestion(key, {"domain"}));
      }
    }
  }

  void read_includes(const YAML::Node& node, const fs::path& dir) {
    for (const auto& item : list_or_single(node, "include")) {
      const std::string rel = text(item, "include");
      if (rel.empty()) continue;
      const auto where = at(item.Mark());
      load_file(dir / rel, where);
    }
  }

  // A host declared by several files is one host (a rig file and the graph that includes it);
  // twice in one file's list is a mistake.
  void read_hosts(const YAML::Node& node) {
    for (const auto& item : list_or_single(node, "hosts")) {
      const std::string host = name(item, "hosts", NameKind::kHost);
      if (host.empty()) continue;
      const auto dup = std::find_if(doc_.hosts.begin(), doc_.hosts.end(),
                                    [&](const auto& h) { return h.value == host; });
      const auto where = at(item.Mark());
      if (dup != doc_.hosts.end()) {
        if (dup->where.file != where.file) continue;
        diags_.error(where, "hosts", "host '" + host + "' is declared twice",
                     "first declared at " + place(dup->where));
        continue;
      }
      doc_.hosts.push_back({host, where});
    }
  }

  void read_lan(const YAML::Node& node) {
    if (!expect_map(node, "lan", "LAN settings (budget_mbps:, forbid:, max_clock_offset_ms:)")) {
      return;
    }
    for (const auto& kv : node) {
      const std::string key = scalar_key(kv.first);
      if (key == "budget_mbps") {
        read_positive(kv.second, "lan.budget_mbps", "Mbit/s", "the LAN budget",
                      doc_.lan_budget_mbps);
      } else if (key == "max_clock_offset_ms") {
        read_positive(kv.second, "lan.max_clock_offset_ms", "ms", "the clock offset limit",
                      doc_.lan_max_clock_offset_ms);
      } else if (key == "forbid") {
        std::vector<Located<std::string>> types;
        for (const auto& item : list_or_single(kv.second, "lan.forbid")) {
          types.push_back({text(item, "lan.forbid"), at(item.Mark())});
        }
        read_forbid(std::move(types), at(kv.second.Mark()));
      } else {
        diags_.error(at(kv.first.Mark()), "lan." + key, "unknown key",
                     suggestion(key, {"budget_mbps", "forbid", "max_clock_offset_ms"}));
      }
    }
  }

  // A number above 0 in UNIT, declared alike in every file that gives it.
  void read_positive(const YAML::Node& node, const std::string& key, const std::string& unit,
                     const std::string& what, std::optional<Located<double>>& field) {
    const auto v = number(node, key);
    if (!v) return;
    if (*v <= 0) {
      diags_.error(at(node.Mark()), key, what + " must be more than 0 " + unit);
    } else if (agrees(field, *v, at(node.Mark()), key, node.Scalar() + " " + unit,
                      field ? number_text(field->value) + " " + unit : "")) {
      if (!field) field = Located<double>{*v, at(node.Mark())};
    }
  }

  void read_forbid(std::vector<Located<std::string>> types, const SourceLocation& where) {
    const auto names = [](const std::vector<Located<std::string>>& list) {
      std::set<std::string> set;
      for (const auto& t : list) set.insert(t.value);
      return set;
    };
    const auto shown = [&](const std::vector<Located<std::string>>& list) {
      std::string out = "[";
      for (const auto& n : names(list)) out += (out.size() > 1 ? ", " : "") + n;
      return out + "]";
    };
    if (!doc_.lan_forbid) {
      doc_.lan_forbid = std::move(types);
      forbid_where_ = where;
      return;
    }
    if (names(*doc_.lan_forbid) == names(types)) return;
    diags_.error(where, "lan.forbid",
                 "the graph's files disagree: " + shown(types) + " here, " +
                     shown(*doc_.lan_forbid) + " at " + place(forbid_where_),
                 "give lan.forbid in one file only, or the same in both");
  }

  static std::string number_text(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  }

  void read_frames(const YAML::Node& node, const fs::path& dir) {
    if (!expect_map(node, "frames", "frame settings (calibration:, topics:)")) return;
    const auto add_once = [](std::vector<Located<std::string>>& list, Located<std::string> item) {
      if (std::none_of(list.begin(), list.end(),
                       [&](const auto& other) { return other.value == item.value; })) {
        list.push_back(std::move(item));
      }
    };
    for (const auto& kv : node) {
      const std::string key = scalar_key(kv.first);
      if (key == "calibration") {
        for (const auto& item : list_or_single(kv.second, "frames.calibration")) {
          const auto rel = text(item, "frames.calibration");
          if (rel.empty()) continue;
          add_once(doc_.calibration_files,
                   {(dir / rel).lexically_normal().string(), at(item.Mark())});
        }
      } else if (key == "topics") {
        for (const auto& item : list_or_single(kv.second, "frames.topics")) {
          const auto topic = name(item, "frames.topics", NameKind::kTopic);
          if (!topic.empty()) add_once(doc_.transform_topics, {topic, at(item.Mark())});
        }
      } else {
        diags_.error(at(kv.first.Mark()), "frames." + key, "unknown key",
                     suggestion(key, {"calibration", "topics"}));
      }
    }
  }

  void read_replicate(const YAML::Node& node) {
    if (!node.IsSequence()) {
      diags_.error(at(node.Mark()), "replicate",
                   "expected a list of blocks: - { count: N, components: {...} }");
      return;
    }
    for (std::size_t b = 0; b < node.size(); ++b) {
      const YAML::Node block = node[b];
      const std::string key = "replicate[" + std::to_string(b) + "]";
      if (!expect_map(block, key, "count:, start:, components:")) continue;
      long count = 0;  // 0: missing or invalid (reported)
      long start = 1;
      YAML::Node components;
      for (const auto& kv : block) {
        const std::string k = scalar_key(kv.first);
        if (k == "count") {
          const auto c = integer(kv.second, key + ".count");
          if (c && (*c < 1 || *c > limits_.max_replicas)) {
            diags_.error(at(kv.second.Mark()), key + ".count",
                         "count " + std::to_string(*c) + " is outside 1.." +
                             std::to_string(limits_.max_replicas));
          } else if (c) {
            count = *c;
          }
        } else if (k == "start") {
          start = integer(kv.second, key + ".start").value_or(1);
        } else if (k == "components") {
          components = kv.second;
        } else {
          diags_.error(at(kv.first.Mark()), join(key, k), "unknown key",
                       suggestion(k, {"count", "start", "components"}));
        }
      }
      if (count == 0) {
        if (!block["count"])
          diags_.error(at(block.Mark()), key + ".count", "missing: how many replicas");
        continue;
      }
      if (!components) {
        diags_.error(at(block.Mark()), key + ".components", "missing: the components to replicate");
        continue;
      }
      const long n = count;
      for (long i = start; i < start + n; ++i) {
        read_components(components, static_cast<int>(i), key + ".components");
      }
    }
  }

  void read_components(const YAML::Node& node, std::optional<int> replica,
                       const std::string& path) {
    if (!expect_map(node, path, "component names to their settings")) return;
    for (const auto& kv : node) {
      ComponentDecl c;
      c.name = substitute(scalar_key(kv.first), replica, kv.first, path);
      c.where = at(kv.first.Mark());
      c.replica = replica;
      const std::string key = "components." + c.name;
      if (c.name.empty()) continue;
      if ((replica && c.name.find('{') != std::string::npos) ||
          !checked_name(c.name, c.where, key, NameKind::kComponent)) {
        continue;
      }
      const auto copy = value_of(kv.first);
      if (!expect_map(kv.second, key, "type:, host:, params:, inputs:, outputs:")) continue;
      for (const auto& field : kv.second) {
        const std::string f = scalar_key(field.first);
        const YAML::Node& v = field.second;
        const std::string fkey = join(key, f);
        const auto field_copy = value_of(field.first);
        if (f == "type") {
          c.type = {text(v, fkey, replica), at(v.Mark())};
        } else if (f == "host") {
          c.host = Located<std::string>{name(v, fkey, NameKind::kHost, replica), at(v.Mark())};
        } else if (f == "restart") {
          c.restart = Located<std::string>{text(v, fkey, replica), at(v.Mark())};
        } else if (f == "params") {
          read_params(v, fkey, replica, c);
        } else if (f == "inputs" || f == "outputs") {
          read_ports(v, fkey, replica, f == "inputs", c);
        } else {
          diags_.error(at(field.first.Mark()), fkey, "unknown key",
                       suggestion(f, names_of(kComponentKeys)));
        }
      }
      if (c.type.value.empty() && !kv.second["type"]) {
        diags_.error(c.where, key + ".type", "missing: every component needs a type",
                     "see `ptgraph components` for the registered types");
      }
      add_component(std::move(c), key);
    }
  }

  // The same component in two files (a rig file and the graph including it) is one component;
  // declared differently, or twice in one file, it is an error naming both places.
  void add_component(ComponentDecl c, const std::string& key) {
    const auto dup = std::find_if(doc_.components.begin(), doc_.components.end(),
                                  [&](const auto& other) { return other.name == c.name; });
    if (dup == doc_.components.end()) {
      doc_.components.push_back(std::move(c));
      return;
    }
    if (dup->where.file == c.where.file) {
      diags_.error(c.where, key, "duplicate component name '" + c.name + "'",
                   "first declared at " + place(dup->where));
      return;
    }
    const std::string difference = declaration_difference(*dup, c);
    if (difference.empty()) return;
    diags_.error(c.where, key,
                 "component '" + c.name + "' is declared differently at " + place(dup->where) +
                     ": " + difference,
                 "declare it in one file only, or the same in both");
  }

  void read_params(const YAML::Node& node, const std::string& key, std::optional<int> replica,
                   ComponentDecl& c) {
    if (!expect_map(node, key, "param names to values")) return;
    for (const auto& kv : node) {
      const auto copy = value_of(kv.first);
      ParamLiteral p;
      p.name = scalar_key(kv.first);
      p.name_where = at(kv.first.Mark());
      p.where = at(kv.second.Mark());
      p.is_scalar = kv.second.IsScalar() || kv.second.IsNull();
      if (kv.second.IsNull()) {
        p.kind = files::ScalarKind::kNull;
      } else if (kv.second.IsScalar()) {
        p.text = substitute(kv.second.Scalar(), replica, kv.second, key + "." + p.name);
        // A value quoted only so that YAML accepts its {i} placeholder ("{i}", "cam{i}") is
        // typed as if written plain.
        const bool placeholder = replica && kv.second.Scalar().find("{i}") != std::string::npos;
        p.kind = placeholder ? files::plain_scalar_kind(p.text) : files::scalar_kind(kv.second);
      }
      c.params.push_back(std::move(p));
    }
  }

  void read_ports(const YAML::Node& node, const std::string& key, std::optional<int> replica,
                  bool inputs, ComponentDecl& c) {
    if (!expect_map(node, key, "port names to topics")) return;
    for (const auto& kv : node) {
      const auto copy = value_of(kv.first);
      PortBinding b;
      b.port = scalar_key(kv.first);
      b.port_where = at(kv.first.Mark());
      const std::string pkey = key + "." + b.port;
      bool bad_topic = false;
      if (kv.second.IsMap()) {
        for (const auto& opt : kv.second) {
          const std::string o = scalar_key(opt.first);
          if (o == "topic") {
            b.topic = name(opt.second, pkey + ".topic", NameKind::kTopic, replica);
            b.topic_where = at(opt.second.Mark());
            bad_topic = b.topic.empty();
          } else if ((o == "feedback" && inputs) || o == "external" || o == "reliable" ||
                     o == "transient_local") {
            const auto value = flag(opt.second, join(pkey, o));
            if (!value) continue;
            if (o == "feedback") b.feedback = *value;
            if (o == "external") b.external = *value;
            if (o == "reliable") b.reliable = *value;
            if (o == "transient_local") b.transient_local = *value;
          } else if (o == "drop" && inputs) {
            const std::string policy = text(opt.second, pkey + ".drop");
            if (policy != "oldest" && policy != "newest") {
              diags_.error(at(opt.second.Mark()), pkey + ".drop",
                           "expected oldest or newest (which message a full queue loses), got '" +
                               policy + "'",
                           suggestion(policy, {"oldest", "newest"}));
              continue;
            }
            b.drop_newest = policy == "newest";
          } else if (o == "depth") {
            const auto d = integer(opt.second, pkey + ".depth");
            if (d && (*d < 1 || *d > 100000)) {
              diags_.error(at(opt.second.Mark()), pkey + ".depth",
                           "depth " + std::to_string(*d) + " is outside 1..100000 messages");
            } else if (d) {
              b.depth = static_cast<int>(*d);
            }
          } else {
            std::vector<std::string> keys = {"topic", "external", "reliable", "depth",
                                             "transient_local"};
            if (inputs) keys.insert(keys.end(), {"feedback", "drop"});
            diags_.error(at(opt.first.Mark()), join(pkey, o), "unknown key", suggestion(o, keys));
          }
        }
        if (b.topic.empty()) {
          if (!bad_topic) diags_.error(at(kv.second.Mark()), pkey, "missing topic:");
          c.refused_ports.push_back(b.port);
          continue;
        }
      } else {
        b.topic = name(kv.second, pkey, NameKind::kTopic, replica);
        b.topic_where = at(kv.second.Mark());
      }
      if (b.topic.empty()) {
        c.refused_ports.push_back(b.port);
        continue;
      }
      (inputs ? c.inputs : c.outputs).push_back(std::move(b));
    }
  }

  GraphDocument& doc_;
  const LoadLimits& limits_;
  std::vector<std::string> stack_;       // canonical paths of the files being loaded
  std::optional<Located<long>> domain_;  // dds.domain where a file gives it
  SourceLocation forbid_where_;          // lan.forbid where a file gives it
};

}  // namespace

GraphDocument load_graph_file(const fs::path& file, Diagnostics& diagnostics,
                              const LoadLimits& limits) {
  GraphDocument doc;
  FileLoader(doc, diagnostics, limits).load_file(file, {});
  return doc;
}

GraphDocument load_graph_text(const std::string& text, const std::string& name,
                              Diagnostics& diagnostics, const LoadLimits& limits) {
  GraphDocument doc;
  FileLoader(doc, diagnostics, limits).load_text(text, name, fs::current_path());
  return doc;
}

}  // namespace ptg::graph
