#include "graph/loader/loader.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "components/files/yaml_reading.hpp"

namespace ptg::graph {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTopKeys[] = {"graph", "dds",        "include",   "hosts",
                                    "lan",   "components", "replicate", "frames"};
constexpr const char* kComponentKeys[] = {"type", "host", "params", "inputs", "outputs", "restart"};

std::vector<std::string> names_of(const auto& keys) {
  return {std::begin(keys), std::end(keys)};
}

// Checks done on the raw bytes, before yaml-cpp sees them: yaml-cpp 0.7 accepts invalid UTF-8,
// and recurses once per nesting level, so garbage nested deep enough would overflow the stack.
bool check_text(const std::string& text, const std::string& file, const LoadLimits& limits,
                Diagnostics& diags) {
  int line = 1;
  int column = 1;
  int flow_depth = 0;
  bool at_line_start = true;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {  // UTF-8 sequence: lead byte + continuation bytes
      const int length = (c & 0xE0U) == 0xC0U   ? 2
                         : (c & 0xF0U) == 0xE0U ? 3
                         : (c & 0xF8U) == 0xF0U ? 4
                                                : 0;
      bool valid = length != 0 && c >= 0xC2U && c <= 0xF4U && i + length <= text.size();
      for (int k = 1; valid && k < length; ++k) {
        valid = (static_cast<unsigned char>(text[i + k]) & 0xC0U) == 0x80U;
      }
      if (!valid) {
        diags.error(
            {file, line, column}, "",
            "not UTF-8: byte 0x" +
                [&] {
                  constexpr char kHex[] = "0123456789abcdef";
                  return std::string{kHex[c >> 4U], kHex[c & 15U]};
                }() +
                " starts no valid character",
            "save the file as UTF-8");
        return false;
      }
      i += static_cast<std::size_t>(length - 1);
      ++column;
      at_line_start = false;
      continue;
    }
    if (c == '\n') {
      ++line;
      column = 1;
      at_line_start = true;
      comment = false;  // a quoted scalar may go on over the line break
      continue;
    }
    if (at_line_start && c == '\t') {
      diags.error({file, line, column}, "", "tab in indentation: YAML indents with spaces only",
                  "replace the tab with spaces");
      return false;
    }
    if (at_line_start && c != ' ') {
      at_line_start = false;
      if (column - 1 > 4 * limits.max_nesting) {
        diags.error({file, line, column}, "",
                    "indented " + std::to_string(column - 1) + " columns: nested deeper than " +
                        std::to_string(limits.max_nesting) + " levels",
                    "a graph file needs a few levels; is this the right file?");
        return false;
      }
    }
    if (!comment && quote == 0) {
      if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\n')) {
        comment = true;
      } else if (c == '"' || c == '\'') {
        quote = static_cast<char>(c);
      } else if (c == '[' || c == '{') {
        if (++flow_depth > limits.max_nesting) {
          diags.error(
              {file, line, column}, "",
              "brackets nested deeper than " + std::to_string(limits.max_nesting) + " levels",
              "a graph file needs a few levels; is this the right file?");
          return false;
        }
      } else if (c == ']' || c == '}') {
        flow_depth = std::max(0, flow_depth - 1);
      }
    } else if (quote != 0 && !comment && c == static_cast<unsigned char>(quote) &&
               (quote == '\'' || text[i - 1] != '\\')) {
      quote = 0;
    }
    ++column;
  }
  return true;
}

class FileLoader {
 public:
  FileLoader(GraphDocument& doc, Diagnostics& diags, const LoadLimits& limits)
      : doc_(doc), diags_(diags), limits_(limits) {}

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
    const auto size = fs::file_size(path, ec);
    if (!ec && size > limits_.max_file_bytes) {
      diags_.error({name, 0, 0}, "",
                   "file is " + std::to_string(size) + " bytes, more than the " +
                       std::to_string(limits_.max_file_bytes) + " a graph file may have");
      doc_.parsed_all = false;
      return;
    }
    std::ifstream in(path, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    if (!in && !in.eof()) {
      diags_.error({name, 0, 0}, "", "cannot read '" + name + "'");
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
    stack_.push_back(canonical);
    load_text(buffer.str(), name, path.parent_path());
    stack_.pop_back();
  }

  void load_text(const std::string& text, const std::string& name, const fs::path& dir) {
    doc_.files.push_back(name);
    file_ = name;
    if (text.size() > limits_.max_file_bytes) {
      diags_.error({name, 0, 0}, "",
                   "text is " + std::to_string(text.size()) + " bytes, more than the " +
                       std::to_string(limits_.max_file_bytes) + " a graph file may have");
      doc_.parsed_all = false;
      return;
    }
    if (!check_text(text, name, limits_, diags_)) {
      doc_.parsed_all = false;
      return;
    }
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      const bool placeholder = text.find("{i}") != std::string::npos;
      diags_.error(at(e.mark), "", "not valid YAML: " + e.msg,
                   placeholder ? "inside { } flow mappings, quote values that hold {i}: "
                                 "\"kinect{i}/points\""
                               : "");
      doc_.parsed_all = false;
      return;
    }
    if (!root || root.IsNull()) {
      diags_.error({name, 0, 0}, "",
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
      if (key == "graph") {
        if (!doc_.name) doc_.name = Located<std::string>{scalar(value, "graph"), at(value.Mark())};
      } else if (key == "dds") {
        read_dds(value);
      } else if (key == "include") {
        read_includes(value, dir);
        file_ = name;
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

 private:
  SourceLocation at(const YAML::Mark& m) const { return files::location(file_, m); }

  std::string scalar_key(const YAML::Node& key) {
    if (!key.IsScalar()) {
      diags_.error(at(key.Mark()), "", "keys must be plain names");
      return "";
    }
    return key.Scalar();
  }

  void check_duplicate_keys(const YAML::Node& node, const std::string& path) {
    if (node.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) continue;
        const std::string& key = kv.first.Scalar();
        const auto [it, inserted] = seen.emplace(key, kv.first.Mark());
        if (!inserted) {
          const auto first = at(it->second);
          diags_.error(at(kv.first.Mark()), join(path, key), "duplicate key",
                       "first given at line " + std::to_string(first.line) +
                           "; YAML keeps only one of them");
        }
        check_duplicate_keys(kv.second, join(path, key));
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        check_duplicate_keys(node[i], path + "[" + std::to_string(i) + "]");
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  std::string substitute(const std::string& text, const std::optional<int>& replica,
                         const YAML::Node& node, const std::string& key) {
    if (!replica) return text;
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '{') {
        const auto end = text.find('}', i);
        const std::string placeholder = text.substr(i, end == std::string::npos ? 1 : end - i + 1);
        if (placeholder == "{i}") {
          out += std::to_string(*replica);
          i = end;
          continue;
        }
        diags_.error(at(node.Mark()), key,
                     "unknown placeholder '" + placeholder + "' in a replicate block",
                     "only {i} is replaced (by the replica number)");
        return text;
      }
      out += text[i];
    }
    return out;
  }

  std::string scalar(const YAML::Node& node, const std::string& key,
                     const std::optional<int>& replica = std::nullopt) {
    if (!node.IsScalar()) {
      diags_.error(at(node.Mark()), key, "expected a single value (a name or number)");
      return "";
    }
    return substitute(node.Scalar(), replica, node, key);
  }

  std::optional<long> integer(const YAML::Node& node, const std::string& key) {
    const std::string text = scalar(node, key);
    try {
      std::size_t used = 0;
      const long v = std::stol(text, &used);
      if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
    if (!text.empty())
      diags_.error(at(node.Mark()), key, "expected an integer, got '" + text + "'");
    return std::nullopt;
  }

  std::optional<double> number(const YAML::Node& node, const std::string& key) {
    const std::string text = scalar(node, key);
    try {
      std::size_t used = 0;
      const double v = std::stod(text, &used);
      if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
    if (!text.empty()) diags_.error(at(node.Mark()), key, "expected a number, got '" + text + "'");
    return std::nullopt;
  }

  bool expect_map(const YAML::Node& node, const std::string& key, const char* what) {
    if (node.IsMap()) return true;
    diags_.error(at(node.Mark()), key, std::string("expected a mapping of ") + what);
    return false;
  }

  std::vector<YAML::Node> list_or_single(const YAML::Node& node, const std::string& key) {
    std::vector<YAML::Node> items;
    if (node.IsSequence()) {
      for (const auto& item : node) items.push_back(item);
    } else if (node.IsScalar()) {
      items.push_back(node);
    } else {
      diags_.error(at(node.Mark()), key, "expected a list");
    }
    return items;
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
          } else {
            doc_.domain = {*d, at(kv.second.Mark())};
          }
        }
      } else {
        diags_.error(at(kv.first.Mark()), "dds." + key, "unknown key", suggestion(key, {"domain"}));
      }
    }
  }

  void read_includes(const YAML::Node& node, const fs::path& dir) {
    for (const auto& item : list_or_single(node, "include")) {
      const std::string rel = scalar(item, "include");
      if (rel.empty()) continue;
      const auto where = at(item.Mark());
      load_file(dir / rel, where);
    }
  }

  void read_hosts(const YAML::Node& node) {
    for (const auto& item : list_or_single(node, "hosts")) {
      const std::string host = scalar(item, "hosts");
      if (host.empty()) continue;
      const auto dup = std::find_if(doc_.hosts.begin(), doc_.hosts.end(),
                                    [&](const auto& h) { return h.value == host; });
      if (dup != doc_.hosts.end()) {
        diags_.error(
            at(item.Mark()), "hosts", "host '" + host + "' is declared twice",
            "first declared at " + dup->where.file + ":" + std::to_string(dup->where.line));
        continue;
      }
      doc_.hosts.push_back({host, at(item.Mark())});
    }
  }

  void read_lan(const YAML::Node& node) {
    if (!expect_map(node, "lan", "LAN settings (budget_mbps:, forbid:)")) return;
    for (const auto& kv : node) {
      const std::string key = scalar_key(kv.first);
      if (key == "budget_mbps") {
        if (const auto v = number(kv.second, "lan.budget_mbps")) {
          if (*v <= 0) {
            diags_.error(at(kv.second.Mark()), "lan.budget_mbps",
                         "the LAN budget must be more than 0 Mbit/s");
          } else if (!doc_.lan_budget_mbps) {
            doc_.lan_budget_mbps = Located<double>{*v, at(kv.second.Mark())};
          }
        }
      } else if (key == "forbid") {
        std::vector<Located<std::string>> types;
        for (const auto& item : list_or_single(kv.second, "lan.forbid")) {
          types.push_back({scalar(item, "lan.forbid"), at(item.Mark())});
        }
        if (!doc_.lan_forbid) doc_.lan_forbid = std::move(types);
      } else {
        diags_.error(at(kv.first.Mark()), "lan." + key, "unknown key",
                     suggestion(key, {"budget_mbps", "forbid"}));
      }
    }
  }

  void read_frames(const YAML::Node& node, const fs::path& dir) {
    if (!expect_map(node, "frames", "frame settings (calibration:, topics:)")) return;
    for (const auto& kv : node) {
      const std::string key = scalar_key(kv.first);
      if (key == "calibration") {
        for (const auto& item : list_or_single(kv.second, "frames.calibration")) {
          const auto rel = scalar(item, "frames.calibration");
          if (rel.empty()) continue;
          doc_.calibration_files.push_back(
              {(dir / rel).lexically_normal().string(), at(item.Mark())});
        }
      } else if (key == "topics") {
        for (const auto& item : list_or_single(kv.second, "frames.topics")) {
          doc_.transform_topics.push_back({scalar(item, "frames.topics"), at(item.Mark())});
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
          diags_.error(at(kv.first.Mark()), key + "." + k, "unknown key",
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
      const auto dup = std::find_if(doc_.components.begin(), doc_.components.end(),
                                    [&](const auto& other) { return other.name == c.name; });
      if (dup != doc_.components.end()) {
        diags_.error(c.where, key, "duplicate component name '" + c.name + "'",
                     "first declared at " + dup->where.file + ":" +
                         std::to_string(dup->where.line) + ":" + std::to_string(dup->where.column));
        continue;
      }
      if (!expect_map(kv.second, key, "type:, host:, params:, inputs:, outputs:")) continue;
      for (const auto& field : kv.second) {
        const std::string f = scalar_key(field.first);
        const YAML::Node& v = field.second;
        const std::string fkey = key + "." + f;
        if (f == "type") {
          c.type = {scalar(v, fkey, replica), at(v.Mark())};
        } else if (f == "host") {
          c.host = Located<std::string>{scalar(v, fkey, replica), at(v.Mark())};
        } else if (f == "restart") {
          c.restart = Located<std::string>{scalar(v, fkey, replica), at(v.Mark())};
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
      doc_.components.push_back(std::move(c));
    }
  }

  void read_params(const YAML::Node& node, const std::string& key, std::optional<int> replica,
                   ComponentDecl& c) {
    if (!expect_map(node, key, "param names to values")) return;
    for (const auto& kv : node) {
      ParamLiteral p;
      p.name = scalar_key(kv.first);
      p.name_where = at(kv.first.Mark());
      p.where = at(kv.second.Mark());
      p.is_scalar = kv.second.IsScalar();
      if (p.is_scalar) {
        p.text = substitute(kv.second.Scalar(), replica, kv.second, key + "." + p.name);
        // yaml-cpp tags quoted scalars "!" and plain ones "?". A value quoted only so that
        // YAML accepts its {i} placeholder ("{i}", "cam{i}") is typed as if written plain.
        const bool placeholder = replica && kv.second.Scalar().find("{i}") != std::string::npos;
        p.quoted = kv.second.Tag() == "!" && !placeholder;
      }
      c.params.push_back(std::move(p));
    }
  }

  void read_ports(const YAML::Node& node, const std::string& key, std::optional<int> replica,
                  bool inputs, ComponentDecl& c) {
    if (!expect_map(node, key, "port names to topics")) return;
    for (const auto& kv : node) {
      PortBinding b;
      b.port = scalar_key(kv.first);
      b.port_where = at(kv.first.Mark());
      const std::string pkey = key + "." + b.port;
      if (kv.second.IsMap()) {
        for (const auto& opt : kv.second) {
          const std::string o = scalar_key(opt.first);
          if (o == "topic") {
            b.topic = scalar(opt.second, pkey + ".topic", replica);
            b.topic_where = at(opt.second.Mark());
          } else if ((o == "feedback" && inputs) || o == "external" || o == "reliable" ||
                     o == "transient_local") {
            const std::string flag = scalar(opt.second, pkey + "." + o);
            if (flag != "true" && flag != "false") {
              diags_.error(at(opt.second.Mark()), pkey + "." + o,
                           "expected true or false, got '" + flag + "'");
              continue;
            }
            const bool value = flag == "true";
            if (o == "feedback") b.feedback = value;
            if (o == "external") b.external = value;
            if (o == "reliable") b.reliable = value;
            if (o == "transient_local") b.transient_local = value;
          } else if (o == "drop" && inputs) {
            const std::string policy = scalar(opt.second, pkey + ".drop");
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
            diags_.error(at(opt.first.Mark()), pkey + "." + o, "unknown key", suggestion(o, keys));
          }
        }
        if (b.topic.empty()) {
          diags_.error(at(kv.second.Mark()), pkey, "missing topic:");
          continue;
        }
      } else {
        b.topic = scalar(kv.second, pkey, replica);
        b.topic_where = at(kv.second.Mark());
      }
      if (b.topic.empty()) continue;
      (inputs ? c.inputs : c.outputs).push_back(std::move(b));
    }
  }

  GraphDocument& doc_;
  Diagnostics& diags_;
  const LoadLimits& limits_;
  std::vector<std::string> stack_;  // canonical paths of the files being loaded
  std::string file_;                // the file whose nodes are being read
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
