// What a component is at run time (DESIGN section 9): a class built from a Setup, in which it
// declares a handler per input and a timer per periodic job, and which then only reacts. The
// runtime owns every thread, queue and transport: a component never looks up a topic or creates
// a transport, and never runs two of its callbacks at once.
//
//   class Relay final : public Component {
//    public:
//     explicit Relay(Setup& setup) {
//       setup.on<msg::Probe>("in", [](const msg::Probe& p, Context& ctx) { ctx.emit("out", p); });
//     }
//   };
//   ... Contract("util.relay", "...").input(...).output(...).implementation<Relay>();
//
// Plain C++: no DDS, no YAML. Messages are the catalog's generated structs.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeindex>

#include "components/api/contract.hpp"
#include "components/api/param_table.hpp"
#include "components/api/transform.hpp"
#include "idl/msgs/header.hpp"
#include "idl/msgs/traits.hpp"

namespace ptg::component {

// Nanoseconds since the Unix epoch on the graph's clock: wall time, or simulated time that runs
// faster than real time with `ptgraph run --clock sim`. Every stamp a component makes uses it.
using TimeNs = std::int64_t;

// One message shared by every reader in a process; never modified after it is emitted.
template <class T>
using Shared = std::shared_ptr<const T>;
using SharedAny = std::shared_ptr<const void>;

enum class LogLevel { kInfo, kWarning, kError };

// A port was used with a type or name its contract does not declare: a programming error in the
// component, reported when the component is built or the port first used.
class PortError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// The short catalog name of a message type ("Detections"), as contracts name port types.
template <msgs::TopicMessage T>
constexpr std::string_view port_type_name() {
  return msgs::short_type_name(msgs::type_name<T>());
}

// Typed port handles, declared once per port and used by the contract, by Setup::on and by
// Context::emit: the name is written in one place and the type is the handle's, so a port used
// with another type does not compile.
//
//   constexpr In<msg::Detections> kDetections{"detections"};
//   constexpr Out<msg::Tracks> kTracks{"tracks"};
//   Contract(...).input(kDetections, "doc").output(kTracks, traffic, "doc")
//   setup.on(kDetections, [this](const msg::Detections& d, Context& ctx) { ... });
//   ctx.emit(kTracks, std::move(tracks));
template <msgs::TopicMessage T>
struct In {
  using Message = T;
  std::string_view name;
  operator PortName() const { return {std::string(name), std::string(port_type_name<T>())}; }
};
template <msgs::TopicMessage T>
struct Out {
  using Message = T;
  std::string_view name;
  operator PortName() const { return {std::string(name), std::string(port_type_name<T>())}; }
};

// What a running component may do. Handed to every callback; valid only during it.
class Context {
 public:
  virtual ~Context() = default;

  // Sends a message on an output port. The runtime fills the header's sequence number and source
  // (the component's name); the component sets the acquisition stamp and the frame.
  template <msgs::TopicMessage T>
  void emit(std::string_view port, T message) {
    emit(port, std::make_shared<T>(std::move(message)));
  }
  template <msgs::TopicMessage T>
  void emit(const Out<T>& port, T message) {
    emit(port.name, std::make_shared<T>(std::move(message)));
  }
  template <msgs::TopicMessage T>
  void emit(const Out<T>& port, std::shared_ptr<T> message) {
    emit(port.name, std::move(message));
  }
  template <msgs::TopicMessage T>
  void emit_shared(const Out<T>& port, Shared<T> message) {
    emit_shared(port.name, std::move(message));
  }
  // For large messages built in place (a FullHD image is 6 MB): no copy on the way out.
  template <msgs::TopicMessage T>
  void emit(std::string_view port, std::shared_ptr<T> message) {
    message->header().seq(next_sequence(port));
    msgs::set_source(*message, name());
    emit_shared(port, Shared<T>(std::move(message)));
  }
  // Forwards a message as it is, without a copy (a relay, a player).
  template <msgs::TopicMessage T>
  void emit_shared(std::string_view port, Shared<T> message) {
    emit_erased(port, typeid(T), port_type_name<T>(), std::move(message));
  }

  virtual TimeNs now_ns() const = 0;
  // target_T_source at `stamp_ns`, every dynamic edge interpolated at that stamp (a detection
  // is transformed with the camera pose at its own stamp, never the latest one); or an error
  // naming the unknown frame or the buffered window. Static edges come from the graph's
  // frames.calibration files, dynamic ones from its frames.topics.
  virtual TransformResult transform(const std::string& target, const std::string& source,
                                    TimeNs stamp_ns) const = 0;
  // The newest stamp at which transform(target, source, stamp) interpolates every dynamic edge
  // (none held past its newest sample): a detection newer than this can wait for its pose.
  // kLatestTransform when only static edges join them; nullopt when they are not connected.
  virtual std::optional<TimeNs> newest_transform_ns(const std::string& target,
                                                    const std::string& source) const = 0;
  // The floor of `frame` stored with the graph's calibration (ground_planes, written by
  // ptfloor): a, b, c, d of a x + b y + c z + d = 0 in that frame, (a, b, c) a unit normal towards
  // the camera; nullopt when no calibration file gives one.
  virtual std::optional<std::array<double, 4>> stored_ground_plane(
      const std::string& frame) const = 0;
  virtual void log(LogLevel level, std::string_view text) = 0;
  virtual const std::string& name() const = 0;  // the component's name in the graph

 protected:
  virtual std::uint64_t next_sequence(std::string_view port) = 0;
  virtual void emit_erased(std::string_view port, std::type_index type, std::string_view type_name,
                           SharedAny message) = 0;
};

using ErasedHandler = std::function<void(const SharedAny&, Context&)>;
// Called with the tick's own time on the graph clock (start + k * period), not the moment it
// happens to run: a late tick still stamps what it stands for, so stamps stay consistent when
// a simulated clock runs much faster than the machine keeps up with.
using TickHandler = std::function<void(TimeNs tick_ns, Context&)>;

// What a component declares while it is built: its params, a handler per input it reads, and
// timers. Inputs without a handler are refused at start (PortError), so are handlers for ports
// the contract does not have or of another type.
class Setup {
 public:
  virtual ~Setup() = default;

  virtual const Params& params() const = 0;
  virtual const std::string& name() const = 0;
  // Graph time at which the run started: the origin shared by every host of a `--local` or
  // `--clock-origin` run, else when this host started. Simulators count scenario time from it,
  // so that cameras on different hosts render the same instant.
  virtual TimeNs run_origin_ns() const = 0;
  // The topic an input port reads, or "" when the graph leaves it unconnected (a recorder names
  // its channels after them).
  virtual std::string input_topic(std::string_view port) const = 0;
  virtual std::string output_topic(std::string_view port) const = 0;

  // `handler` is called as handler(const T&, Context&) or handler(const Shared<T>&, Context&).
  template <msgs::TopicMessage T, class Handler>
  void on(std::string_view input, Handler handler) {
    if constexpr (std::is_invocable_v<Handler&, const Shared<T>&, Context&>) {
      add_input(input, typeid(T), port_type_name<T>(),
                [h = std::move(handler)](const SharedAny& m, Context& ctx) mutable {
                  h(std::static_pointer_cast<const T>(m), ctx);
                });
    } else {
      static_assert(std::is_invocable_v<Handler&, const T&, Context&>,
                    "handler must take (const T&, Context&) or (const Shared<T>&, Context&)");
      add_input(input, typeid(T), port_type_name<T>(),
                [h = std::move(handler)](const SharedAny& m, Context& ctx) mutable {
                  h(*static_cast<const T*>(m.get()), ctx);
                });
    }
  }

  template <msgs::TopicMessage T, class Handler>
  void on(const In<T>& input, Handler handler) {
    on<T>(input.name, std::move(handler));
  }

  // Calls `tick` every `period` of graph time (faster in wall time under a simulated clock).
  // A tick still waiting to run when the next one is due makes that one skipped and counted,
  // never queued.
  virtual void every(std::chrono::nanoseconds period, TickHandler tick) = 0;

 protected:
  virtual void add_input(std::string_view input, std::type_index type, std::string_view type_name,
                         ErasedHandler handler) = 0;
};

class Component {
 public:
  virtual ~Component() = default;
  // After every component of the host is built, before the first message or tick.
  virtual void start(Context& /*context*/) {}
  // On a clean stop, after the last message: sinks flush and close here.
  virtual void stop(Context& /*context*/) {}
};

// The period of a rate param in Hz, checked to be positive.
std::chrono::nanoseconds period_of(double rate_hz);

}  // namespace ptg::component
