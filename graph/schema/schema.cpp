#include "graph/schema/schema.hpp"

#include <array>
#include <charconv>
#include <cstdio>

#include "graph/model/json.hpp"
#include "graph/model/message_kinds.hpp"
#include "graph/model/names.hpp"

namespace ptg::graph {

namespace {

using component::ParamKind;

// {"type": "string", "pattern": ...} for a name of `kind` (names.hpp), before or after {i}.
std::string name_schema(NameKind kind, bool in_template) {
  return "{\"type\": \"string\", \"pattern\": " +
         json::quote(std::string(in_template ? template_name_pattern(kind) : name_pattern(kind))) +
         "}";
}

std::string param_schema(const component::ParamSpec& p, bool in_template) {
  std::string doc = p.doc + (p.unit.empty() ? "" : " [" + p.unit + "]");
  std::string s = "{";
  switch (p.kind) {
    case ParamKind::kBool:
      s += "\"type\": \"boolean\"";
      break;
    case ParamKind::kString:
      s += "\"type\": \"string\"";
      if (!p.choices.empty()) s += ", \"enum\": " + json::list(p.choices);
      break;
    case ParamKind::kInt:
    case ParamKind::kDouble:
      s += std::string("\"type\": \"") + (p.kind == ParamKind::kInt ? "integer" : "number") + "\"";
      if (p.min) s += ", \"minimum\": " + json::number(*p.min);
      if (p.max) s += ", \"maximum\": " + json::number(*p.max);
      break;
  }
  if (p.default_value) {
    const auto& v = *p.default_value;
    std::string def;
    if (const auto* b = std::get_if<bool>(&v)) def = *b ? "true" : "false";
    if (const auto* i = std::get_if<std::int64_t>(&v)) def = std::to_string(*i);
    if (const auto* d = std::get_if<double>(&v)) def = json::number(*d);
    if (const auto* t = std::get_if<std::string>(&v)) def = json::quote(*t);
    s += ", \"default\": " + def;
  }
  s += ", \"description\": " + json::quote(doc) + "}";
  if (!in_template || p.kind == ParamKind::kString) return s;
  // In a replicate block a value may be a placeholder, quoted for YAML's sake: "{i}".
  return "{\"anyOf\": [" + s + ", {\"type\": \"string\", \"pattern\": \"\\\\{i\\\\}\"}]}";
}

std::string ports_schema(const std::vector<component::PortSpec>& ports, const char* binding,
                         bool inputs) {
  std::string s = "{\"type\": \"object\", \"additionalProperties\": false, \"properties\": {";
  std::vector<std::string> required;
  for (std::size_t i = 0; i < ports.size(); ++i) {
    const auto& p = ports[i];
    s += std::string(i ? ", " : "") + json::quote(p.name) + ": {\"$ref\": \"#/$defs/" + binding +
         "\", \"description\": " + json::quote(p.message_type + ": " + p.doc) + "}";
    if (inputs && p.required) required.push_back(p.name);
  }
  s += "}";
  if (!required.empty()) s += ", \"required\": " + json::list(required);
  return s + "}";
}

// What a component of one type must look like, as the `then` of an if/then on its type.
std::string type_schema(const component::Contract& c, bool in_template) {
  std::string s = "{\"properties\": {";
  s += "\"params\": {\"type\": \"object\", \"additionalProperties\": false, \"properties\": {";
  std::vector<std::string> required_params;
  for (std::size_t i = 0; i < c.params().size(); ++i) {
    const auto& p = c.params()[i];
    s += std::string(i ? ", " : "") + json::quote(p.name) + ": " + param_schema(p, in_template);
    if (!p.default_value) required_params.push_back(p.name);
  }
  s += "}";
  if (!required_params.empty()) s += ", \"required\": " + json::list(required_params);
  s += "}, \"inputs\": " +
       ports_schema(c.inputs(), in_template ? "input_binding_template" : "input_binding", true);
  s +=
      ", \"outputs\": " +
      ports_schema(c.outputs(), in_template ? "output_binding_template" : "output_binding", false) +
      "}";
  std::vector<std::string> required;
  if (!required_params.empty()) required.push_back("params");
  for (const auto& p : c.inputs()) {
    if (p.required) {
      required.push_back("inputs");
      break;
    }
  }
  if (!required.empty()) s += ", \"required\": " + json::list(required);
  return s + "}";
}

std::string component_schema(const component::Registry& registry, bool in_template) {
  std::string s =
      "{\"type\": \"object\", \"required\": [\"type\", \"host\"], \"additionalProperties\": false,"
      " \"properties\": {"
      "\"type\": {\"enum\": " +
      json::list(registry.types()) +
      ", \"description\": \"component type (ptgraph components)\"}, "
      "\"host\": " +
      name_schema(NameKind::kHost, in_template) +
      ", "
      "\"restart\": {\"enum\": [\"never\", \"on-failure\"]}, "
      "\"params\": {\"type\": \"object\"}, \"inputs\": {\"type\": \"object\"}, "
      "\"outputs\": {\"type\": \"object\"}}, \"allOf\": [";
  const auto types = registry.types();
  for (std::size_t i = 0; i < types.size(); ++i) {
    const auto& c = *registry.find(types[i]);
    s += std::string(i ? ", " : "") +
         "{\"if\": {\"properties\": {\"type\": {\"const\": " + json::quote(c.type()) +
         "}}, \"required\": [\"type\"]}, \"then\": " + type_schema(c, in_template) + "}";
  }
  return s + "]}";
}

}  // namespace

// The QoS overrides a port binding may carry (see PortBinding).
constexpr const char* kQosProperties =
    "\"reliable\": {\"type\": \"boolean\"}, \"transient_local\": {\"type\": \"boolean\"}, "
    "\"depth\": {\"type\": \"integer\", \"minimum\": 1, \"maximum\": 100000}";

std::string graph_json_schema(const component::Registry& registry) {
  std::string s = "{\n";
  s += "  \"$schema\": \"https://json-schema.org/draft/2020-12/schema\",\n";
  s += "  \"$id\": \"urn:ptgraph:graph-file\",\n";
  s += "  \"title\": \"ptgraph graph file\",\n";
  s += "  \"description\": \"Generated by `ptgraph schema` from the component registry.\",\n";
  s += "  \"type\": \"object\",\n  \"additionalProperties\": false,\n";
  s += "  \"properties\": {\n";
  s +=
      "    \"graph\": {\"type\": \"string\", \"minLength\": 1, \"description\": \"graph name\"},\n";
  s += "    \"dds\": {\"type\": \"object\", \"additionalProperties\": false, \"properties\": "
       "{\"domain\": {\"type\": \"integer\", \"minimum\": 0, \"maximum\": 232}}},\n";
  s += "    \"include\": {\"anyOf\": [{\"type\": \"string\"}, {\"type\": \"array\", \"items\": "
       "{\"type\": \"string\"}}], \"description\": \"graph files merged into this one\"},\n";
  const std::string host = name_schema(NameKind::kHost, false);
  const std::string topic = name_schema(NameKind::kTopic, false);
  s += "    \"hosts\": {\"anyOf\": [" + host + ", {\"type\": \"array\", \"items\": " + host +
       ", \"uniqueItems\": true}]},\n";
  s += "    \"lan\": {\"type\": \"object\", \"additionalProperties\": false, \"properties\": {"
       "\"budget_mbps\": {\"type\": \"number\", \"exclusiveMinimum\": 0}, "
       "\"max_clock_offset_ms\": {\"type\": \"number\", \"exclusiveMinimum\": 0}, "
       "\"forbid\": {\"type\": \"array\", \"items\": {\"enum\": " +
       json::list(topic_message_types()) + "}}}},\n";
  s += "    \"components\": {\"type\": \"object\", \"propertyNames\": " +
       name_schema(NameKind::kComponent, false) +
       ", \"additionalProperties\": {\"$ref\": \"#/$defs/component\"}},\n";
  s += "    \"replicate\": {\"type\": \"array\", \"items\": {\"type\": \"object\", "
       "\"additionalProperties\": false, \"required\": [\"count\", \"components\"], "
       "\"properties\": {\"count\": {\"type\": \"integer\", \"minimum\": 1, \"maximum\": 1024}, "
       "\"start\": {\"type\": \"integer\"}, \"components\": {\"type\": \"object\", "
       "\"propertyNames\": " +
       name_schema(NameKind::kComponent, true) +
       ", \"additionalProperties\": {\"$ref\": \"#/$defs/component_template\"}}}}},\n";
  s += "    \"frames\": {\"type\": \"object\", \"additionalProperties\": false, \"properties\": {"
       "\"calibration\": {\"anyOf\": [{\"type\": \"string\"}, {\"type\": \"array\", \"items\": "
       "{\"type\": \"string\"}}], \"description\": \"calibration files: static transforms\"}, "
       "\"topics\": {\"anyOf\": [" +
       topic + ", {\"type\": \"array\", \"items\": " + topic +
       "}], \"description\": \"Transform topics every host follows\"}}}\n";
  s += "  },\n  \"$defs\": {\n";
  for (const bool in_template : {false, true}) {
    const std::string t = name_schema(NameKind::kTopic, in_template);
    const std::string suffix = in_template ? "_template" : "";
    s += "    \"input_binding" + suffix + "\": {\"anyOf\": [" + t +
         ", {\"type\": \"object\", \"additionalProperties\": false, \"required\": [\"topic\"], "
         "\"properties\": {\"topic\": " +
         t +
         ", \"feedback\": {\"type\": \"boolean\"}, \"external\": {\"type\": \"boolean\"}, "
         "\"drop\": {\"enum\": [\"oldest\", \"newest\"]}, " +
         std::string(kQosProperties) + "}}]},\n";
    s += "    \"output_binding" + suffix + "\": {\"anyOf\": [" + t +
         ", {\"type\": \"object\", \"additionalProperties\": false, \"required\": [\"topic\"], "
         "\"properties\": {\"topic\": " +
         t + ", \"external\": {\"type\": \"boolean\"}, " + std::string(kQosProperties) + "}}]},\n";
  }
  s += "    \"component\": " + component_schema(registry, false) + ",\n";
  s += "    \"component_template\": " + component_schema(registry, true) + "\n";
  s += "  }\n}\n";
  return s;
}

}  // namespace ptg::graph
