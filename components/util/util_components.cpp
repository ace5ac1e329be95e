// Utility components: a numbered probe stream, a relay, a checking sink, and a synthetic FullHD
// camera with a checker next to it. They exercise and measure the runtime (delivery, order,
// latency, keeping images on their host) and let a new rig be tested before any camera works.
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/util/core/probe_check.hpp"
#include "components/util/core/test_pattern.hpp"
#include "idl/fastdds/plain.h"
#include "idl/fastdds/system.h"

namespace ptg::component {
namespace {

constexpr double kProbeBytes = traffic::kHeaderBytes + 20;  // index, sent_ns, payload length

struct ProbeSourceParams {
  double rate_hz = 10.0;
  std::int64_t count = 0;
  std::int64_t payload_bytes = 0;
  double start_after_s = 0;
};

const ParamTable<ProbeSourceParams>& probe_source_params() {
  using P = ProbeSourceParams;
  static const auto table =
      ParamTable<P>()
          .param("rate_hz", &P::rate_hz, "Hz", {0.01, 100000}, "messages per second")
          .param("count", &P::count, "", {0, 1e12}, "messages to send, then stay quiet; 0: no end")
          .param("payload_bytes", &P::payload_bytes, "B", {0, 1048576},
                 "payload size of each message")
          .param("start_after_s", &P::start_after_s, "s", {0, 3600},
                 "quiet this long after the start (discovery of the readers first)");
  return table;
}

constexpr Out<msg::Probe> kProbes{"probes"};

class ProbeSource final : public Component {
 public:
  explicit ProbeSource(Setup& setup)
      : ProbeSource(setup, probe_source_params().from(setup.params())) {}
  ProbeSource(Setup& setup, const ProbeSourceParams& p)
      : count_(p.count),
        payload_(static_cast<std::size_t>(p.payload_bytes)),
        start_after_ns_(static_cast<TimeNs>(std::llround(p.start_after_s * 1e9))) {
    setup.every(period_of(p.rate_hz), [this](TimeNs at, Context& ctx) { tick(at, ctx); });
  }

 private:
  void tick(TimeNs at, Context& ctx) {
    if (!first_tick_) first_tick_ = at;
    if (at - *first_tick_ < start_after_ns_) return;
    if (count_ > 0 && next_ >= static_cast<std::uint64_t>(count_)) {
      if (!announced_) ctx.log(LogLevel::kInfo, "sent all " + std::to_string(count_) + " probes");
      announced_ = true;
      return;
    }
    msg::Probe p;
    p.header().stamp_ns(at);
    msgs::set_frame_id(p, "none");
    p.index(next_++);
    p.sent_ns(ctx.now_ns());
    p.payload().resize(payload_, 0xA5);
    ctx.emit(kProbes, std::move(p));
  }

  std::int64_t count_;
  std::size_t payload_;
  TimeNs start_after_ns_;
  std::optional<TimeNs> first_tick_;
  std::uint64_t next_ = 0;
  bool announced_ = false;
};

Contract probe_source() {
  return Contract("util.probe_source",
                  "numbered Probe messages at a fixed rate (tests, benchmarks)")
      .output(
          kProbes,
          [](const Params& params, const InputTraffic&) {
            const auto p = probe_source_params().from(params);
            return Traffic{kProbeBytes + static_cast<double>(p.payload_bytes), p.rate_hz};
          },
          "index 0, 1, 2, ...; stamp: the tick's graph time; sent_ns: the clock at emit")
      .params(probe_source_params())
      .inline_handlers()
      .implementation<ProbeSource>();
}
PTG_REGISTER_COMPONENT(probe_source)

constexpr In<msg::Probe> kRelayIn{"in"};
constexpr Out<msg::Probe> kRelayOut{"out"};

class Relay final : public Component {
 public:
  explicit Relay(Setup& setup) {
    setup.on(kRelayIn,
             [](const Shared<msg::Probe>& p, Context& ctx) { ctx.emit_shared(kRelayOut, p); });
  }
};

Contract relay() {
  return Contract("util.relay", "forwards each Probe unchanged, without a copy")
      .input(kRelayIn, "any Probe stream")
      .output(kRelayOut, traffic::forwarded(std::string(kRelayIn.name)),
              "the same messages, at their size and rate")
      .inline_handlers()
      .implementation<Relay>();
}
PTG_REGISTER_COMPONENT(relay)

struct ProbeSinkParams {
  std::string report;
};

const ParamTable<ProbeSinkParams>& probe_sink_params() {
  static const auto table = ParamTable<ProbeSinkParams>()
                                .text("report", &ProbeSinkParams::report, {},
                                      "file written on stop (YAML); empty: log only")
                                .writes_file();
  return table;
}

constexpr In<msg::Probe> kSinkProbes{"probes"};

class ProbeSink final : public Component {
 public:
  explicit ProbeSink(Setup& setup) : report_file_(probe_sink_params().from(setup.params()).report) {
    setup.on(kSinkProbes, [this](const msg::Probe& p, Context& ctx) {
      check_.add(std::string(msgs::source(p)), p.index(), ctx.now_ns() - p.header().stamp_ns());
    });
  }
  void stop(Context& ctx) override {
    const auto reports = check_.report();
    for (const auto& r : reports) {
      ctx.log(r.complete_in_order() ? LogLevel::kInfo : LogLevel::kWarning,
              r.source + ": " + std::to_string(r.received) + " probes, " +
                  std::to_string(r.missing) + " missing, " + std::to_string(r.out_of_order) +
                  " out of order, " + std::to_string(r.duplicates) + " duplicates");
    }
    if (report_file_.empty()) return;
    std::ofstream out(report_file_);
    out << util::to_yaml(reports);
    if (!out) ctx.log(LogLevel::kError, "cannot write report " + report_file_);
  }

 private:
  std::string report_file_;
  util::ProbeCheck check_;
};

Contract probe_sink() {
  return Contract("util.probe_sink",
                  "checks Probe streams: count, gaps, order, duplicates, latency per source")
      .input(kSinkProbes, "from util.probe_source, possibly relayed")
      .params(probe_sink_params())
      .inline_handlers()
      .implementation<ProbeSink>();
}
PTG_REGISTER_COMPONENT(probe_sink)

constexpr std::uint32_t kWidth = 1920;
constexpr std::uint32_t kHeight = 1080;

class ImageSource final : public Component {
 public:
  explicit ImageSource(Setup& setup) : frame_id_(setup.params().text("frame")) {
    setup.every(period_of(setup.params().number("fps")),
                [this](TimeNs at, Context& ctx) { tick(at, ctx); });
  }

 private:
  void tick(TimeNs at, Context& ctx) {
    auto image = std::make_shared<msg::ImageRgb8FullHd>();
    image->header().stamp_ns(at);
    msgs::set_frame_id(*image, frame_id_);
    image->width(kWidth);
    image->height(kHeight);
    image->step(kWidth * 3);
    util::draw_test_pattern(image->data(), kWidth, kHeight, frame_++);
    ctx.emit("image", std::move(image));
  }

  std::string frame_id_;
  std::uint64_t frame_ = 0;
};

Contract image_source() {
  return Contract("util.image_source", "synthetic 1920x1080 rgb8 camera: a numbered test pattern")
      .output("image", "ImageRgb8FullHd",
              traffic::at_param_rate(traffic::kHeaderBytes + 1920.0 * 1080 * 3, "fps"),
              "frame number in the first row, moving gradient elsewhere")
      .param("fps", 30.0, "Hz", {0.1, 240}, "frames per second")
      .param("frame", std::string("camera"), {}, "frame id written in each header")
      .implementation<ImageSource>();
}
PTG_REGISTER_COMPONENT(image_source)

class ImageCheck final : public Component {
 public:
  explicit ImageCheck(Setup& setup) {
    setup.on<msg::ImageRgb8FullHd>(
        "image", [this](const msg::ImageRgb8FullHd& image, Context& ctx) {
          const auto frame = util::read_test_pattern(image.data(), image.width(), image.height());
          if (!frame) {
            ++corrupt_;
            ctx.log(LogLevel::kWarning, "frame seq " + std::to_string(image.header().seq()) +
                                            " is not an intact test pattern (" +
                                            std::to_string(corrupt_) + " so far)");
            return;
          }
          msg::Probe p;
          p.header().stamp_ns(image.header().stamp_ns());
          msgs::set_frame_id(p, msgs::frame_id(image));
          p.index(*frame);
          p.sent_ns(ctx.now_ns());
          ctx.emit("frames", std::move(p));
        });
  }

 private:
  std::uint64_t corrupt_ = 0;
};

Contract image_check() {
  return Contract("util.image_check",
                  "verifies util.image_source frames where they are made; sends a small Probe per "
                  "intact frame")
      .input("image", "ImageRgb8FullHd", "from util.image_source")
      .output("frames", "Probe", traffic::per_input_message(kProbeBytes, "image"),
              "index: the frame number; stamp: the image's acquisition stamp")
      .implementation<ImageCheck>();
}
PTG_REGISTER_COMPONENT(image_check)

}  // namespace
}  // namespace ptg::component
