// What a component sees of whatever runs it, shared by the host runtime (threads, DDS) and the
// deterministic harness (one thread, a manual clock): the Setup that checks each declared
// handler against the contract, the Context that checks each emit against it and answers
// transforms and the stored floor, and the build that checks every connected input is handled.
// No DDS, no threads.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <typeindex>
#include <vector>

#include "components/api/component.hpp"
#include "graph/model/resolved_graph.hpp"
#include "graph/runtime/transform_buffer.hpp"

namespace ptg::runtime {

using component::SharedAny;
using component::TimeNs;

// A timer the component asked for: every `period_ns` of graph time.
struct TimerRequest {
  std::int64_t period_ns = 0;
  component::TickHandler tick;
};

// The topic `def`'s port reads (input) or writes in `graph`; "" when unconnected.
std::string topic_of(const graph::ResolvedGraph& graph, const graph::ResolvedComponent& def,
                     std::string_view port, bool input);

// The first graph instant of a timer with this period after `now_ns` on the run's grid
// (origin + k period): timers of one period tick together on every host of a run, so simulated
// cameras of equal rates take their frames together, as if triggered.
std::int64_t first_tick_after(std::int64_t now_ns, std::int64_t origin_ns, std::int64_t period_ns);

class SlotSetup final : public component::Setup {
 public:
  SlotSetup(const graph::ResolvedGraph& graph, const graph::ResolvedComponent& def,
            TimeNs run_origin_ns)
      : graph_(graph), def_(def), run_origin_ns_(run_origin_ns) {}

  const component::Params& params() const override { return def_.params; }
  const std::string& name() const override { return def_.name; }
  TimeNs run_origin_ns() const override { return run_origin_ns_; }
  std::string input_topic(std::string_view port) const override {
    return topic_of(graph_, def_, port, true);
  }
  std::string output_topic(std::string_view port) const override {
    return topic_of(graph_, def_, port, false);
  }
  void every(std::chrono::nanoseconds period, component::TickHandler tick) override;

  std::map<std::string, component::ErasedHandler, std::less<>> handlers;
  std::vector<TimerRequest> timers;

 protected:
  void add_input(std::string_view input, std::type_index type, std::string_view type_name,
                 component::ErasedHandler handler) override;

 private:
  const graph::ResolvedGraph& graph_;
  const graph::ResolvedComponent& def_;
  TimeNs run_origin_ns_;
};

// A built component: the instance, its input handlers and the timers it asked for.
struct BuiltComponent {
  std::unique_ptr<component::Component> instance;
  std::map<std::string, component::ErasedHandler, std::less<>> handlers;
  std::vector<TimerRequest> timers;
};

// Builds `def` through its contract's factory; throws component::PortError when an input that
// the graph connects (`connected_inputs`) has no handler, or whatever the factory throws.
BuiltComponent build_component(const graph::ResolvedGraph& graph,
                               const graph::ResolvedComponent& def, TimeNs run_origin_ns,
                               const std::vector<std::string>& connected_inputs);

// "component NAME (TYPE) failed: WHAT", with what happens next.
std::string failure_text(const graph::ResolvedComponent& def, std::string_view what,
                         bool restarting);

// A Context with everything but the clock and where emitted messages go.
class SlotContext : public component::Context {
 public:
  using LogSink = std::function<void(const std::string& line)>;
  SlotContext(const graph::ResolvedGraph& graph, const graph::ResolvedComponent& def,
              const TransformBuffer& transforms, LogSink log)
      : graph_(graph), def_(def), transforms_(transforms), log_(std::move(log)) {}

  component::TransformResult transform(const std::string& target, const std::string& source,
                                       TimeNs stamp_ns) const override {
    return transforms_.lookup(target, source, stamp_ns);
  }
  std::optional<TimeNs> newest_transform_ns(const std::string& target,
                                            const std::string& source) const override {
    return transforms_.newest_stamp(target, source);
  }
  std::optional<std::array<double, 4>> stored_ground_plane(const std::string& frame) const override;
  // "NAME: warning: TEXT" to the sink.
  void log(component::LogLevel level, std::string_view text) override;
  const std::string& name() const override { return def_.name; }
  const graph::ResolvedComponent& definition() const { return def_; }

 protected:
  std::uint64_t next_sequence(std::string_view port) override;
  // Checks the port and type against the contract, then publish()es.
  void emit_erased(std::string_view port, std::type_index type, std::string_view type_name,
                   SharedAny message) final;
  // A checked message on a declared output port; it may be unbound in this graph.
  virtual void publish(std::string_view port, const SharedAny& message) = 0;

 private:
  const graph::ResolvedGraph& graph_;
  const graph::ResolvedComponent& def_;
  const TransformBuffer& transforms_;
  LogSink log_;
  std::map<std::string, std::uint64_t, std::less<>> sequence_;
};

// The graph's static transforms (frames.calibration) into the buffer.
void set_static_transforms(TransformBuffer& buffer, const graph::ResolvedGraph& graph);

// A Transform or Transforms message of a frames.topics topic into the buffer; `refused` hears
// "transform PARENT -> CHILD refused: WHY" for each one the buffer refuses.
void add_transforms(TransformBuffer& buffer, std::string_view message_type,
                    const SharedAny& message,
                    const std::function<void(const std::string& refusal)>& refused);

}  // namespace ptg::runtime
