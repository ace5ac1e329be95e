// Binding: each topic of the host as the plan binds it (graph::host_bindings): in-process
// delivery to the readers here, a DDS reader for writers elsewhere, a DDS writer for readers
// elsewhere, on the LAN participant or, for a heavy type that must not leave the host, on a
// participant of this host only; frames.topics into the transform buffer.
#include "graph/runtime/host_runtime_impl.hpp"

#include <algorithm>
#include <cmath>

#include "graph/runtime/edge_policy.hpp"

namespace ptg::runtime {

dds::Participant& HostRuntime::Impl::host_participant() {
  if (!host_local) {
    auto config = options.participant;
    config.domain = static_cast<std::uint32_t>(graph.domain);
    config.reach = dds::Reach::kHost;
    config.host = options.host;
    config.name = "ptgraph/" + graph.name + "/" + options.host + "/local";
    config.user_data =
        participant_user_data({graph.name, options.host, self.pid, graph::ParticipantRole::kLocal});
    host_local = std::make_unique<dds::Participant>(config);
  }
  return *host_local;
}

void HostRuntime::Impl::bind_topics() {
  for (const auto& b : graph::host_bindings(graph, plan, options.host)) {
    const TypeOps* ops = find_type_ops(b.type);
    if (ops == nullptr) {
      if (b.writers.empty() && b.readers.empty()) continue;  // followed for transforms only
      throw RuntimeError("topic '" + b.topic + "': type '" + b.type +
                         "' is not a message type of the catalog");
    }
    const auto crossing = [&](const std::vector<std::string>& other_hosts, bool writing) {
      std::string hosts;
      for (const auto& h : other_hosts) hosts += (hosts.empty() ? "" : ", ") + h;
      return "topic '" + b.topic + "' (" + b.type + ") " +
             (writing ? "from host " + options.host + " to " + hosts
                      : "from " + hosts + " to host " + options.host);
    };
    const auto participant_for = [&](graph::DdsReach reach) -> dds::Participant& {
      return reach == graph::DdsReach::kThisHost ? host_participant() : *lan;
    };
    const auto dds_name = [&](graph::DdsReach reach) {
      return dds_topic_name(graph.name, b.topic,
                            reach == graph::DdsReach::kThisHost ? options.host : "");
    };

    const auto topic = graph.topics.find(b.topic);
    const std::size_t writers = topic == graph.topics.end() ? 1 : topic->second.writers.size();
    // Readers here: one in-process subscription each; writers elsewhere through one DDS reader.
    for (const auto& r : b.readers) bind_input(r, b.topic, b.type, *ops, writers);
    if (b.feeds_transforms) {
      bus.subscribe(b.topic, ops->type, [this, type = b.type](const SharedAny& m) {
        add_transforms(transforms, type, m, [this](const std::string& refusal) {
          if (transform_errors.fetch_add(1) == 0) {
            log(refusal + " (further refusals are counted)");
          }
        });
      });
    }
    if (b.dds_reader != graph::DdsReach::kNone) {
      const auto qos = b.readers.empty() ? graph::default_qos(b.type)
                                         : qos_for(b.type, b.readers.front(), writers);
      try {
        readers.push_back(ops->make_reader(
            participant_for(b.dds_reader), dds_name(b.dds_reader), to_dds(qos),
            [this, topic_name = b.topic, type = ops->type](
                const SharedAny& m, const dds::SampleMeta&) { bus.publish(topic_name, type, m); }));
      } catch (const dds::DdsError& e) {
        throw RuntimeError(crossing(b.other_writer_hosts, false) + ": " + e.what());
      }
    }
    // Writers here: in process to the readers here, DDS for everyone else.
    for (const auto& w : b.writers) {
      auto* slot = slot_of(w.component);
      auto out = std::make_unique<OutputBinding>();
      out->port = w.port;
      out->topic = b.topic;
      out->ops = ops;
      out->local_readers = !b.readers.empty() || b.feeds_transforms;
      out->observable = b.observable;
      out->inline_readers = std::any_of(b.readers.begin(), b.readers.end(), [&](const auto& r) {
        return graph.components[r.component].contract->runs_inline();
      });
      if (b.dds_writer != graph::DdsReach::kNone) {
        try {
          out->dds = ops->make_writer(participant_for(b.dds_writer), dds_name(b.dds_writer),
                                      to_dds(qos_for(b.type, w)));
        } catch (const dds::DdsError& e) {
          throw RuntimeError(crossing(b.other_reader_hosts, true) + ": " + e.what());
        }
      }
      slot->outputs.emplace(w.port, std::move(out));
    }
  }
}
void HostRuntime::Impl::bind_input(const graph::Endpoint& binding, const std::string& topic,
                                   const std::string& type, const TypeOps& ops,
                                   std::size_t writers) {
  auto* slot = slot_of(binding.component);
  auto in = std::make_unique<InputBinding>();
  in->port = binding.port;
  in->topic = topic;
  in->ops = &ops;
  const auto depth = static_cast<std::size_t>(std::max(1, qos_for(type, binding, writers).depth));
  auto* raw = in.get();
  in->queue = InputPort<Delivery>::create(
      slot->strand, depth, [this, slot, raw](const Delivery& d) { dispatch(*slot, *raw, d); }, {},
      binding.drop_newest ? DropPolicy::kNewest : DropPolicy::kOldest,
      slot->def->contract->runs_inline());
  in->queue->pause();  // until the component has started
  bus.subscribe(topic, ops.type, [this, raw](const SharedAny& m) {
    raw->stats.messages.fetch_add(1, std::memory_order_relaxed);
    raw->stats.bytes.fetch_add(raw->ops->serialized_size(m.get()), std::memory_order_relaxed);
    raw->stats.intervals.record(host_detail::steady_now_ns());
    const std::int64_t latency = options.clock.now_ns() - raw->ops->stamp_ns(m.get());
    {
      const std::lock_guard lock(raw->stats.latency_mutex);
      raw->stats.latency.record(latency);
    }
    if (accepting.load()) {
      raw->queue->deliver(Delivery{m});
    } else {
      raw->stats.discarded.fetch_add(1, std::memory_order_relaxed);  // after the stop began
    }
  });
  slot->inputs.push_back(std::move(in));
}

std::int64_t host_detail::steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void host_detail::IntervalStats::record(std::int64_t now_ns) {
  const std::lock_guard lock(mutex);
  if (last_ns != 0) {
    const std::int64_t d = now_ns - last_ns;
    min_ns = count == 0 ? d : std::min(min_ns, d);
    max_ns = count == 0 ? d : std::max(max_ns, d);
    sum_ns += static_cast<double>(d);
    sum_sq_ns += static_cast<double>(d) * static_cast<double>(d);
    ++count;
  }
  last_ns = now_ns;
}

host_detail::IntervalStats::Summary host_detail::IntervalStats::take() {
  const std::lock_guard lock(mutex);
  Summary s;
  if (count > 0) {
    const double n = static_cast<double>(count);
    const double mean = sum_ns / n;
    s.min_ms = static_cast<double>(min_ns) / 1e6;
    s.max_ms = static_cast<double>(max_ns) / 1e6;
    s.jitter_ms = std::sqrt(std::max(0.0, sum_sq_ns / n - mean * mean)) / 1e6;
  }
  min_ns = max_ns = 0;
  sum_ns = sum_sq_ns = 0;
  count = 0;
  return s;
}

void HostRuntime::Impl::publish(Slot& from, OutputBinding& out, const SharedAny& message) {
  out.stats.messages.fetch_add(1, std::memory_order_relaxed);
  out.stats.bytes.fetch_add(out.ops->serialized_size(message.get()), std::memory_order_relaxed);
  out.stats.intervals.record(host_detail::steady_now_ns());
  if (out.inline_readers) {
    // Their time is theirs: taken out of the emitter's (guarded). Two clock reads, so only
    // where an inline reader may run here.
    const std::int64_t cpu0 = host_detail::thread_cpu_ns();
    const auto wall0 = SteadyClock::now();
    bus.publish(out.topic, out.ops->type, message);
    from.handed_on_cpu_ns += host_detail::thread_cpu_ns() - cpu0;
    from.handed_on_wall_ns +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - wall0).count();
  } else if (out.local_readers) {
    bus.publish(out.topic, out.ops->type, message);
  }
  if (out.dds && (!out.observable || out.dds->matched_readers() > 0) && !out.dds->write(message)) {
    if (out.write_failures.fetch_add(1) == 0) {
      log("topic '" + out.topic + "': DDS refused a sample (further refusals are counted)");
    }
  }
}

}  // namespace ptg::runtime
