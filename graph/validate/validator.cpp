#include "graph/validate/validator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <set>

#include "graph/loader/calibration.hpp"
#include "graph/model/message_kinds.hpp"

namespace ptg::graph {

namespace {

using component::ParamKind;
using component::ParamSpec;
using component::ParamValue;

std::vector<std::string> port_names(const std::vector<component::PortSpec>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.name);
  return names;
}

std::string range_with_unit(const ParamSpec& spec) {
  const std::string range = component::range_text(spec);
  return (range.empty() ? "any" : range) + (spec.unit.empty() ? "" : " " + spec.unit);
}

// Types one param literal against its spec; nullopt after reporting why it does not fit.
std::optional<ParamValue> typed(const ParamLiteral& p, const ParamSpec& spec,
                                const std::string& key, Diagnostics& diags) {
  if (!p.is_scalar) {
    diags.error(
        p.where, key,
        std::string("expected a ") + component::kind_name(spec.kind) + ", got a list or mapping");
    return std::nullopt;
  }
  const std::string& t = p.text;
  using files::ScalarKind;
  // A string that reads as a number or boolean was quoted: say so, that is the mistake.
  const bool quoted =
      p.kind == ScalarKind::kString && files::plain_scalar_kind(t) != ScalarKind::kString;
  const std::string got = p.kind == ScalarKind::kNull ? "nothing (the value is missing)"
                          : quoted                    ? "the string \"" + t + "\""
                          : p.kind == ScalarKind::kString
                              ? "'" + t + "'"
                              : std::string(files::scalar_kind_name(p.kind)) + " '" + t + "'";
  switch (spec.kind) {
    case ParamKind::kBool:
      if (p.kind == ScalarKind::kBool) return ParamValue(files::plain_true(t));
      diags.error(p.where, key, "expected true or false, got " + got);
      return std::nullopt;
    case ParamKind::kString:
      // `camera: 7` is an integer to YAML and to the schema: a name that looks like a number is
      // quoted.
      if (p.kind != ScalarKind::kString) {
        diags.error(p.where, key, "expected a string, got " + got,
                    p.kind == ScalarKind::kNull ? "" : "quote it to mean the text: \"" + t + "\"");
        return std::nullopt;
      }
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end()) {
        diags.error(p.where, key, "'" + t + "' is not among the choices",
                    suggestion(t, spec.choices));
        return std::nullopt;
      }
      return ParamValue(t);
    case ParamKind::kInt:
    case ParamKind::kDouble: {
      double value = 0;
      bool ok = p.kind == ScalarKind::kInteger || p.kind == ScalarKind::kFloat;
      if (ok) {
        const int base = t.starts_with("0x") ? 16 : t.starts_with("0o") ? 8 : 10;
        std::string_view digits = t;
        if (base != 10) digits.remove_prefix(2);
        if (digits.starts_with('+')) digits.remove_prefix(1);
        const char* end = digits.data() + digits.size();
        if (base == 10) {
          const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
          ok = ec == std::errc{} && ptr == end && std::isfinite(value);
        } else {
          std::int64_t whole = 0;
          const auto [ptr, ec] = std::from_chars(digits.data(), end, whole, base);
          ok = ec == std::errc{} && ptr == end;
          value = static_cast<double>(whole);
        }
      }
      if (ok && spec.kind == ParamKind::kInt && std::floor(value) != value) ok = false;
      if (!ok) {
        diags.error(p.where, key,
                    std::string("expected ") +
                        (spec.kind == ParamKind::kInt ? "an integer" : "a number") +
                        (spec.unit.empty() ? "" : " in " + spec.unit) + ", got " + got);
        return std::nullopt;
      }
      if ((spec.min && value < *spec.min) || (spec.max && value > *spec.max)) {
        diags.error(p.where, key, t + " is out of range " + range_with_unit(spec));
        return std::nullopt;
      }
      if (spec.kind == ParamKind::kInt) return ParamValue(static_cast<std::int64_t>(value));
      return ParamValue(value);
    }
  }
  return std::nullopt;
}

class Validator {
 public:
  Validator(const GraphDocument& doc, const component::Registry& registry, Diagnostics& diags)
      : doc_(doc), registry_(registry), diags_(diags) {}

  ResolvedGraph run() {
    const std::string top = doc_.files.empty() ? "" : doc_.files.front();
    if (!doc_.name || doc_.name->value.empty()) {
      diags_.error({top, 0, 0}, "graph", "missing: the graph needs a name (graph: NAME)");
    } else {
      g_.name = doc_.name->value;
    }
    g_.domain = doc_.domain.value;
    for (const auto& h : doc_.hosts) g_.hosts.push_back(h.value);
    if (doc_.hosts.empty()) {
      diags_.error({top, 0, 0}, "hosts", "missing: declare the hosts (hosts: [master, client1])");
    }
    if (doc_.lan_budget_mbps) g_.lan_budget_mbps = doc_.lan_budget_mbps->value;
    if (doc_.lan_max_clock_offset_ms) {
      g_.max_clock_offset_ms = doc_.lan_max_clock_offset_ms->value;
    }
    read_forbidden();
    for (const auto& c : doc_.components) resolve_component(c);
    warn_idle_hosts();
    check_topics();
    check_cycles();
    read_frames();
    return std::move(g_);
  }

 private:
  // A host that runs nothing is likely a misspelt host: or a component forgotten. Where a
  // component's host is itself wrong, that error explains the idle host.
  void warn_idle_hosts() {
    if (g_.components.empty() ||
        std::any_of(g_.components.begin(), g_.components.end(),
                    [](const ResolvedComponent& c) { return c.host.empty(); })) {
      return;
    }
    for (const auto& h : doc_.hosts) {
      if (std::any_of(doc_.components.begin(), doc_.components.end(),
                      [&](const ComponentDecl& c) { return c.host && c.host->value == h.value; })) {
        continue;
      }
      diags_.warning(h.where, "hosts", "host '" + h.value + "' runs no component",
                     "place a component on it (host: " + h.value + ") or remove it from hosts:");
    }
  }

  void read_frames() {
    std::set<std::string> children;
    for (const auto& f : doc_.calibration_files) {
      auto file = load_calibration_file(f.value, f.where, diags_);
      for (auto& g : file.ground_planes) {
        const auto same =
            std::find_if(g_.ground_planes.begin(), g_.ground_planes.end(),
                         [&](const StoredGroundPlane& o) { return o.frame == g.frame; });
        if (same != g_.ground_planes.end()) {
          diags_.error(
              g.where, "ground_planes",
              "frame '" + g.frame + "' already has a ground plane in another calibration file",
              "first given at " + same->where.file + ":" + std::to_string(same->where.line));
          continue;
        }
        g_.ground_planes.push_back(std::move(g));
      }
      for (auto& t : file.transforms) {
        if (!children.insert(t.child).second) {
          diags_.error(t.where, "transforms",
                       "frame '" + t.child + "' already has a parent in another calibration file");
          continue;
        }
        g_.static_transforms.push_back(std::move(t));
      }
    }
    for (const auto& t : doc_.transform_topics) {
      const auto it = g_.topics.find(t.value);
      if (it == g_.topics.end()) {
        diags_.error(t.where, "frames.topics",
                     "no component writes or reads topic '" + t.value + "'",
                     "name a topic of type Transform or Transforms that a component writes");
        continue;
      }
      if (it->second.type != "Transform" && it->second.type != "Transforms" &&
          !it->second.type.empty()) {
        diags_.error(t.where, "frames.topics",
                     "topic '" + t.value + "' carries " + it->second.type +
                         ", expected Transform or Transforms");
        continue;
      }
      g_.transform_topics.push_back(t.value);
    }
  }

  void read_forbidden() {
    if (!doc_.lan_forbid) {
      g_.forbidden_types.insert(default_forbidden_types().begin(), default_forbidden_types().end());
      return;
    }
    for (const auto& t : *doc_.lan_forbid) {
      if (!is_topic_message_type(t.value)) {
        diags_.error(t.where, "lan.forbid", "unknown message type '" + t.value + "'",
                     suggestion(t.value, topic_message_types()));
        continue;
      }
      g_.forbidden_types.insert(t.value);
    }
  }

  void resolve_component(const ComponentDecl& c) {
    const std::string key = "components." + c.name;
    ResolvedComponent rc;
    rc.name = c.name;
    rc.where = c.where;
    rc.type = c.type.value;
    if (!c.host) {
      diags_.error(
          c.where, key + ".host", "missing: every component runs on a host",
          g_.hosts.empty() ? "" : "add host: " + g_.hosts.front() + " (or another of hosts:)");
    } else if (c.host->value.empty()) {
      // Not a host name (`host: 7`): the loader reported it.
    } else if (std::find(g_.hosts.begin(), g_.hosts.end(), c.host->value) == g_.hosts.end()) {
      diags_.error(c.host->where, key + ".host",
                   "host '" + c.host->value + "' is not declared in hosts:",
                   suggestion(c.host->value, g_.hosts));
    } else {
      rc.host = c.host->value;
    }
    if (c.restart && c.restart->value != "never" && c.restart->value != "on-failure") {
      diags_.error(c.restart->where, key + ".restart",
                   "'" + c.restart->value + "' is not a restart policy",
                   suggestion(c.restart->value, {"never", "on-failure"}));
    } else if (c.restart) {
      rc.restart = c.restart->value;
    }
    if (!c.type.value.empty()) {
      rc.contract = registry_.find(c.type.value);
      if (rc.contract == nullptr) {
        diags_.error(c.type.where, key + ".type", "unknown component type '" + c.type.value + "'",
                     suggestion(c.type.value, registry_.types()));
      }
    }
    const std::size_t index = g_.components.size();
    if (rc.contract != nullptr) {
      rc.params = resolve_params(c, *rc.contract, key);
      bind_ports(c, *rc.contract, key, index);
    }
    g_.components.push_back(std::move(rc));
  }

  component::Params resolve_params(const ComponentDecl& c, const component::Contract& contract,
                                   const std::string& key) {
    std::map<std::string, ParamValue> values;
    std::vector<std::string> names;
    for (const auto& spec : contract.params()) names.push_back(spec.name);
    for (const auto& p : c.params) {
      const auto* spec = contract.find_param(p.name);
      const std::string pkey = key + ".params." + p.name;
      if (spec == nullptr) {
        diags_.error(p.name_where, pkey, "unknown param of " + contract.type(),
                     suggestion(p.name, names));
        continue;
      }
      if (auto v = typed(p, *spec, pkey, diags_)) values[p.name] = *v;
    }
    for (const auto& spec : contract.params()) {
      if (values.contains(spec.name)) continue;
      if (spec.default_value) {
        values[spec.name] = *spec.default_value;
      } else if (std::none_of(c.params.begin(), c.params.end(),
                              [&](const auto& p) { return p.name == spec.name; })) {
        diags_.error(c.where, key + ".params." + spec.name,
                     "missing required param (" + std::string(component::kind_name(spec.kind)) +
                         (spec.unit.empty() ? "" : ", " + spec.unit) + "): " + spec.doc);
      }
    }
    return component::Params(std::move(values));
  }

  void bind_ports(const ComponentDecl& c, const component::Contract& contract,
                  const std::string& key, std::size_t index) {
    for (const auto& b : c.inputs) {
      const auto* port = contract.find_input(b.port);
      if (port == nullptr) {
        diags_.error(b.port_where, key + ".inputs." + b.port,
                     "unknown input port of " + contract.type(),
                     suggestion(b.port, port_names(contract.inputs())));
        continue;
      }
      add_endpoint(b, port->message_type, index, false);
    }
    for (const auto& b : c.outputs) {
      const auto* port = contract.find_output(b.port);
      if (port == nullptr) {
        diags_.error(b.port_where, key + ".outputs." + b.port,
                     "unknown output port of " + contract.type(),
                     suggestion(b.port, port_names(contract.outputs())));
        continue;
      }
      add_endpoint(b, port->message_type, index, true);
    }
    for (const auto& port : contract.inputs()) {
      const bool bound = std::any_of(c.inputs.begin(), c.inputs.end(),
                                     [&](const auto& b) { return b.port == port.name; }) ||
                         std::find(c.refused_ports.begin(), c.refused_ports.end(), port.name) !=
                             c.refused_ports.end();
      if (port.required && !bound) {
        diags_.error(
            c.where, key + ".inputs." + port.name,
            "required input '" + port.name + "' (" + port.message_type + ") is not connected",
            "add inputs: { " + port.name + ": TOPIC }");
      }
    }
  }

  void add_endpoint(const PortBinding& b, const std::string& type, std::size_t index, bool writer) {
    auto& topic = g_.topics[b.topic];
    topic.name = b.topic;
    const auto& component = doc_.components[index];
    const std::string key =
        "components." + component.name + (writer ? ".outputs." : ".inputs.") + b.port;
    if (topic.type.empty()) {
      topic.type = type;
    } else if (topic.type != type) {
      const auto& first = !topic.writers.empty() ? topic.writers.front() : topic.readers.front();
      diags_.error(b.topic_where, key,
                   "topic '" + b.topic + "' would carry two types: " + type + " here, " +
                       topic.type + " at " + first.where.file + ":" +
                       std::to_string(first.where.line) + ":" + std::to_string(first.where.column),
                   "give one of them another topic name");
      return;
    }
    topic.external = topic.external || b.external;
    (writer ? topic.writers : topic.readers)
        .push_back({index, b.port, b.topic_where, b.feedback, b.reliable, b.depth,
                    b.transient_local, b.drop_newest});
  }

  void check_topics() {
    for (const auto& [name, topic] : g_.topics) {
      if (topic.writers.size() > 1 && !allows_several_writers(topic.type)) {
        const auto& first = topic.writers.front();
        for (std::size_t i = 1; i < topic.writers.size(); ++i) {
          const auto& w = topic.writers[i];
          diags_.error(
              w.where, "components." + g_.components[w.component].name + ".outputs." + w.port,
              "topic '" + name + "' (" + topic.type +
                  ") already has a writer: " + g_.components[first.component].name + "." +
                  first.port + " at " + first.where.file + ":" + std::to_string(first.where.line),
              topic.type + " topics take one writer; name this output's topic apart");
        }
      }
      check_qos(name, topic);
      // One warning per topic, at its first writer or reader.
      if (topic.external) continue;
      if (topic.readers.empty() && !topic.writers.empty()) {
        const auto& w = topic.writers.front();
        diags_.warning(w.where,
                       "components." + g_.components[w.component].name + ".outputs." + w.port,
                       "nobody in this graph reads topic '" + name + "'");
      }
      if (topic.writers.empty() && !topic.readers.empty()) {
        const auto& r = topic.readers.front();
        const auto near = closest(name, written_topics());
        diags_.warning(r.where,
                       "components." + g_.components[r.component].name + ".inputs." + r.port,
                       "nobody in this graph writes topic '" + name + "'",
                       near.empty() ? "" : "did you mean '" + near + "'?");
      }
    }
  }

  // DDS matches a reader only with writers that offer at least what it requests: a reliable
  // reader never hears a best-effort writer, a transient-local reader never a volatile one.
  void check_qos(const std::string& name, const Topic& topic) {
    const auto defaults = default_qos(topic.type);
    for (const auto& r : topic.readers) {
      const bool wants_reliable = r.reliable.value_or(defaults.reliable);
      const bool wants_history = r.transient_local.value_or(defaults.transient_local);
      for (const auto& w : topic.writers) {
        const bool offers_reliable = w.reliable.value_or(defaults.reliable);
        const bool offers_history = w.transient_local.value_or(defaults.transient_local);
        if ((!wants_reliable || offers_reliable) && (!wants_history || offers_history)) continue;
        const std::string what = wants_reliable && !offers_reliable
                                     ? "reliable delivery from a best-effort writer"
                                     : "transient-local history from a volatile writer";
        diags_.error(r.where, "components." + g_.components[r.component].name + ".inputs." + r.port,
                     "reader of topic '" + name + "' asks " + what + " (" +
                         g_.components[w.component].name + "." + w.port +
                         "): DDS would never match them",
                     "make the reader's QoS weaker or the writer's stronger");
        break;
      }
    }
  }

  std::vector<std::string> written_topics() const {
    std::vector<std::string> names;
    for (const auto& [name, topic] : g_.topics) {
      if (!topic.writers.empty()) names.push_back(name);
    }
    return names;
  }

  // A cycle of components through topics, except through inputs declared `feedback: true`.
  void check_cycles() {
    const std::size_t n = g_.components.size();
    std::vector<std::vector<std::pair<std::size_t, const Endpoint*>>> next(n);
    for (const auto& [name, topic] : g_.topics) {
      for (const auto& w : topic.writers) {
        for (const auto& r : topic.readers) {
          if (!r.feedback) next[w.component].push_back({r.component, &r});
        }
      }
    }
    std::vector<int> state(n, 0);  // 0 new, 1 on the stack, 2 done
    std::vector<std::size_t> stack;
    std::function<bool(std::size_t)> visit = [&](std::size_t v) {
      state[v] = 1;
      stack.push_back(v);
      for (const auto& [w, endpoint] : next[v]) {
        if (state[w] == 1) {
          std::string path;
          const auto from = std::find(stack.begin(), stack.end(), w);
          for (auto it = from; it != stack.end(); ++it) path += g_.components[*it].name + " -> ";
          path += g_.components[w].name;
          diags_.error(
              endpoint->where, "components." + g_.components[w].name + ".inputs." + endpoint->port,
              "cycle without a declared feedback edge: " + path,
              "if the loop is intended, write the input as { topic: ..., feedback: true }");
          return true;
        }
        if (state[w] == 0 && visit(w)) return true;
      }
      stack.pop_back();
      state[v] = 2;
      return false;
    };
    for (std::size_t v = 0; v < n; ++v) {
      if (state[v] == 0 && visit(v)) return;  // one cycle report is enough to act on
    }
  }

  const GraphDocument& doc_;
  const component::Registry& registry_;
  Diagnostics& diags_;
  ResolvedGraph g_;
};

}  // namespace

ResolvedGraph validate(const GraphDocument& doc, const component::Registry& registry,
                       Diagnostics& diagnostics) {
  return Validator(doc, registry, diagnostics).run();
}

}  // namespace ptg::graph
