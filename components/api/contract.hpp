// A component type's static contract (DESIGN section 2): typed ports, typed params with units and
// limits, and a traffic model per output. The graph tools derive validation, planning, the JSON
// Schema and the docs from it. Plain C++: no DDS, no YAML.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace ptg::component {

using ParamValue = std::variant<bool, std::int64_t, double, std::string>;
enum class ParamKind { kBool, kInt, kDouble, kString };

const char* kind_name(ParamKind kind);  // "bool", "int", "double", "string"
std::string to_string(const ParamValue& value);
struct ParamSpec;
// A string param that names a file or a folder, relative to the directory ptgraph runs in:
// `ptgraph deploy` pushes what components read to their host, and leaves what they write.
enum class FileRole { kNone, kReads, kWrites };
// "1..200" (integers for int params), or "" when the param has no range.
std::string range_text(const ParamSpec& spec);

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::kDouble;
  std::optional<ParamValue> default_value;  // nullopt: the graph must set it
  std::string unit;                         // "Hz", "m", "px", "" for none
  std::optional<double> min;                // inclusive, numbers only
  std::optional<double> max;
  std::vector<std::string> choices;  // strings only; empty: any
  std::string doc;                   // one line
  FileRole file = FileRole::kNone;
};

// A component's params after validation: every declared param, with defaults applied.
class Params {
 public:
  Params() = default;
  explicit Params(std::map<std::string, ParamValue> values) : values_(std::move(values)) {}
  bool has(const std::string& name) const { return values_.contains(name); }
  double number(const std::string& name) const;  // int or double; throws std::out_of_range
  std::int64_t integer(const std::string& name) const;
  bool flag(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

// Estimated traffic of one output.
struct Traffic {
  double bytes_per_message = 0;
  double messages_per_second = 0;
  double mbit_per_second() const { return bytes_per_message * messages_per_second * 8e-6; }
};

// What arrives on each input port, from the models of its topic's writers: messages per second
// and their mean size. The planner computes it writers first, so a model may pass it on.
using InputTraffic = std::map<std::string, Traffic>;
using TrafficModel = std::function<Traffic(const Params&, const InputTraffic&)>;

struct PortSpec {
  std::string name;
  std::string message_type;  // catalog short name: "Detections", "PointCloud"
  bool required = true;      // inputs only
  std::string doc;
  TrafficModel traffic;  // outputs only
};

class Component;
class Setup;
// Builds a running instance (components/api/component.hpp); it declares its inputs and timers
// on the Setup.
using Factory = std::function<std::unique_ptr<Component>(Setup&)>;

struct Range {
  double min;
  double max;
};

// A port's name and message type, as a typed port handle gives them (component.hpp: In, Out).
struct PortName {
  std::string name;
  std::string message_type;
};

class Contract {
 public:
  Contract(std::string type, std::string doc);

  Contract& input(std::string name, std::string message_type, std::string doc);
  Contract& optional_input(std::string name, std::string message_type, std::string doc);
  Contract& output(std::string name, std::string message_type, TrafficModel traffic,
                   std::string doc);
  Contract& input(const PortName& port, std::string doc) {
    return input(port.name, port.message_type, std::move(doc));
  }
  Contract& optional_input(const PortName& port, std::string doc) {
    return optional_input(port.name, port.message_type, std::move(doc));
  }
  Contract& output(const PortName& port, TrafficModel traffic, std::string doc) {
    return output(port.name, port.message_type, std::move(traffic), std::move(doc));
  }

  Contract& param(std::string name, double default_value, std::string unit, Range range,
                  std::string doc);
  Contract& param(std::string name, std::int64_t default_value, std::string unit, Range range,
                  std::string doc);
  Contract& param(std::string name, bool default_value, std::string doc);
  Contract& param(std::string name, std::string default_value, std::vector<std::string> choices,
                  std::string doc);
  Contract& required_param(std::string name, ParamKind kind, std::string unit, std::string doc);
  // Params declared elsewhere (a ParamTable bound to a config struct: param_table.hpp).
  Contract& params(const std::vector<ParamSpec>& specs);
  template <class Table>
  requires requires(const Table& t) { t.specs(); }
  Contract& params(const Table& table) { return params(table.specs()); }

  // The class that runs it: constructible from Setup&, derived from Component.
  Contract& implementation(Factory factory);
  template <class C>
  Contract& implementation() {
    return implementation(Factory(
        [](Setup& setup) -> std::unique_ptr<Component> { return std::make_unique<C>(setup); }));
  }
  // Its callbacks take microseconds and never block (a relay, a sink that counts, a probe
  // source): the runtime may run an input handler on the thread that delivers the message, and
  // a timer tick on the timer thread, when the component is idle, saving a thread hand-over per
  // call. Never for anything that computes or does I/O.
  Contract& inline_handlers() {
    inline_handlers_ = true;
    return *this;
  }
  bool runs_inline() const { return inline_handlers_; }
  // Registered for its contract only: graphs using it validate and plan, `run` refuses it.
  Contract& not_runnable(std::string reason);

  const std::string& type() const { return type_; }
  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  bool runnable() const { return factory_ && !not_runnable_reason_; }
  // Why it is not runnable: the reason given, or that no implementation was registered.
  const std::string& not_runnable_reason() const;
  const Factory& factory() const { return factory_; }

  const PortSpec* find_input(const std::string& name) const;
  const PortSpec* find_output(const std::string& name) const;
  const ParamSpec* find_param(const std::string& name) const;

 private:
  void check_new_name(const std::string& name, const char* what) const;
  Contract& number_param(std::string name, ParamKind kind, ParamValue default_value,
                         std::string unit, Range range, std::string doc);

  std::string type_;
  std::string doc_;
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  std::vector<ParamSpec> params_;
  std::optional<std::string> not_runnable_reason_;
  Factory factory_;
  bool inline_handlers_ = false;
};

// Traffic models for the common cases.
namespace traffic {
// Header and CDR framing of a message: stamps, names, lengths (added to payload estimates).
inline constexpr double kHeaderBytes = 192;
// Messages per second arriving on `input`; 0 when it is not connected.
double input_rate(const InputTraffic& inputs, const std::string& input);

// A fixed message size at the rate given by a param (e.g. "fps").
TrafficModel at_param_rate(double bytes_per_message, std::string rate_param);
// Image-like: width_param x height_param x bytes_per_pixel (+ header) at rate_param.
TrafficModel image(std::string width_param, std::string height_param, double bytes_per_pixel,
                   std::string rate_param);
// One message of about `bytes_per_message` per message arriving on `input`.
TrafficModel per_input_message(double bytes_per_message, std::string input);
// What arrives on `input`, passed on: a relay, a filter, a throttle up to its rate. A graph that
// routes a stream through such a component carries the stream's own size and rate onward.
TrafficModel forwarded(std::string input);
// A fixed size at a fixed rate (heartbeats, status).
TrafficModel fixed(double bytes_per_message, double messages_per_second);
}  // namespace traffic

}  // namespace ptg::component
