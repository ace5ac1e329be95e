#include "graph/runtime/component_slot.hpp"

#include <algorithm>

#include "idl/fastdds/perception.h"
#include "idl/msgs/geometry.hpp"
#include "idl/msgs/header.hpp"

namespace ptg::runtime {

std::string topic_of(const graph::ResolvedGraph& graph, const graph::ResolvedComponent& def,
                     std::string_view port, bool input) {
  const auto index = static_cast<std::size_t>(&def - graph.components.data());
  for (const auto& [name, topic] : graph.topics) {
    for (const auto& e : input ? topic.readers : topic.writers) {
      if (e.component == index && e.port == port) return name;
    }
  }
  return {};
}

std::int64_t first_tick_after(std::int64_t now_ns, std::int64_t origin_ns, std::int64_t period_ns) {
  const std::int64_t since = now_ns - origin_ns;
  const std::int64_t periods =
      (since >= 0 ? since / period_ns : -((-since + period_ns - 1) / period_ns)) + 1;
  return origin_ns + periods * period_ns;
}

void SlotSetup::every(std::chrono::nanoseconds period, component::TickHandler tick) {
  if (period.count() <= 0) {
    throw component::PortError("component " + def_.name + ": timer period must be > 0");
  }
  timers.push_back({period.count(), std::move(tick)});
}

namespace {

// A port that `def`'s code uses: declared by its contract, of the type the code gives it.
void check_port(const graph::ResolvedComponent& def, std::string_view port,
                std::string_view type_name, bool input) {
  const std::string name(port);
  const auto* spec = input ? def.contract->find_input(name) : def.contract->find_output(name);
  const char* direction = input ? "input" : "output";
  if (spec == nullptr) {
    throw component::PortError("component " + def.name + " (" + def.type + ") has no " + direction +
                               " port '" + name + "'");
  }
  if (spec->message_type != type_name) {
    throw component::PortError(
        "component " + def.name + ": " + direction + " '" + name + "' carries " +
        spec->message_type + (input ? ", the handler takes " : ", not ") + std::string(type_name));
  }
}

}  // namespace

void SlotSetup::add_input(std::string_view input, std::type_index /*type*/,
                          std::string_view type_name, component::ErasedHandler handler) {
  check_port(def_, input, type_name, true);
  handlers[std::string(input)] = std::move(handler);
}

BuiltComponent build_component(const graph::ResolvedGraph& graph,
                               const graph::ResolvedComponent& def, TimeNs run_origin_ns,
                               const std::vector<std::string>& connected_inputs) {
  SlotSetup setup(graph, def, run_origin_ns);
  BuiltComponent built;
  built.instance = def.contract->factory()(setup);
  for (const auto& port : connected_inputs) {
    if (!setup.handlers.contains(port)) {
      throw component::PortError("component " + def.name + " (" + def.type +
                                 ") does not handle its connected input '" + port + "'");
    }
  }
  built.handlers = std::move(setup.handlers);
  built.timers = std::move(setup.timers);
  return built;
}

std::string failure_text(const graph::ResolvedComponent& def, std::string_view what,
                         bool restarting) {
  return "component " + def.name + " (" + def.type + ") failed: " + std::string(what) +
         (restarting ? "" : "; it stays stopped (restart: " + def.restart + ")");
}

std::optional<std::array<double, 4>> SlotContext::stored_ground_plane(
    const std::string& frame) const {
  for (const auto& g : graph_.ground_planes) {
    if (g.frame == frame) return g.plane;
  }
  return std::nullopt;
}

void SlotContext::log(component::LogLevel level, std::string_view text) {
  const char* tag = level == component::LogLevel::kError     ? "error: "
                    : level == component::LogLevel::kWarning ? "warning: "
                                                             : "";
  log_(def_.name + ": " + tag + std::string(text));
}

std::uint64_t SlotContext::next_sequence(std::string_view port) {
  auto it = sequence_.find(port);
  if (it == sequence_.end()) it = sequence_.emplace(std::string(port), 0).first;
  return it->second++;
}

void SlotContext::emit_erased(std::string_view port, std::type_index /*type*/,
                              std::string_view type_name, SharedAny message) {
  check_port(def_, port, type_name, false);
  publish(port, message);
}

namespace {

void add_one(TransformBuffer& buffer, const msg::Transform& t,
             const std::function<void(const std::string&)>& refused) {
  const Eigen::Isometry3d pose = msgs::to_isometry(t);
  const std::string parent(msgs::frame_id(t));
  const std::string child = t.child_frame_id().to_string();
  try {
    if (t.is_static()) {
      buffer.set_static(parent, child, pose);
    } else {
      buffer.add(parent, child, t.header().stamp_ns(), pose);
    }
  } catch (const std::exception& e) {
    refused("transform " + parent + " -> " + child + " refused: " + e.what());
  }
}

}  // namespace

void set_static_transforms(TransformBuffer& buffer, const graph::ResolvedGraph& graph) {
  for (const auto& t : graph.static_transforms) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(t.rotation[3], t.rotation[0], t.rotation[1], t.rotation[2])
                        .normalized()
                        .toRotationMatrix();
    pose.translation() = Eigen::Vector3d(t.translation[0], t.translation[1], t.translation[2]);
    buffer.set_static(t.parent, t.child, pose);
  }
}

void add_transforms(TransformBuffer& buffer, std::string_view message_type,
                    const SharedAny& message,
                    const std::function<void(const std::string& refusal)>& refused) {
  if (message_type == "Transforms") {
    for (const auto& t : static_cast<const msg::Transforms*>(message.get())->items()) {
      add_one(buffer, t, refused);
    }
  } else {
    add_one(buffer, *static_cast<const msg::Transform*>(message.get()), refused);
  }
}

}  // namespace ptg::runtime
