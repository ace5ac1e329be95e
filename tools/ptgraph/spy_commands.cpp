// `ptgraph spy VERB`: the rig as the spy sees it (graph/spy), printed.
#include "tools/ptgraph/spy_commands.hpp"

#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <span>
#include <thread>

#include "components/record/core/mcap_writer.hpp"
#include "graph/model/clock_limit.hpp"
#include "graph/model/wire_names.hpp"
#include "graph/runtime/clock.hpp"
#include "graph/spy/domain_watch.hpp"
#include "graph/spy/echo.hpp"
#include "graph/spy/reports.hpp"
#include "graph/spy/snapshot.hpp"
#include "idl/msgs/schema.hpp"
#include "idl/msgs/serialize.hpp"
#include "tools/cli/exit_codes.hpp"
#include "tools/ptgraph/graph_commands.hpp"
#include "tools/ptgraph/rig_access.hpp"
#include "tools/ptgraph/snapshot_files.hpp"

namespace ptg::tools {

namespace {

namespace exit_status = cli::exit_status;
using Clock = std::chrono::steady_clock;

std::string this_machine() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "";
  return name.data();
}

// A spy attached to the domain, with the graph when one was given.
struct Session {
  std::optional<graph::CheckedGraph> checked;
  spy::RigView view;
  std::unique_ptr<spy::DomainWatch> watch;
  double max_offset_ms = graph::kDefaultMaxClockOffsetMs;
  bool allow_mixed = false;
  std::vector<std::string> interfaces;  // the spy's own, as given

  spy::SpyContext context() const {
    spy::SpyContext c;
    c.view = &view;
    if (checked) {
      c.graph = &checked->graph;
      c.plan = &checked->plan;
    }
    c.now_ns = runtime::wall_now_ns();
    c.max_clock_offset_ms = max_offset_ms;
    c.allow_mixed = allow_mixed;
    // The host whose machine has the spy's interface address.
    for (const auto& [key, rec] : view.hosts()) {
      if (!rec.status || interfaces.empty()) continue;
      const std::string machine = rec.status->machine().to_string();
      const auto open = machine.find('(');
      if (open == std::string::npos) continue;
      const std::string addresses = machine.substr(open + 1, machine.find(')') - open - 1);
      std::size_t at = 0;
      while (at <= addresses.size()) {
        const auto comma = addresses.find(", ", at);
        const std::string a = addresses.substr(at, comma == std::string::npos ? comma : comma - at);
        if (a == interfaces.front()) c.spy_host = rec.host;
        if (comma == std::string::npos) break;
        at = comma + 2;
      }
    }
    return c;
  }
  void poll() { watch->poll(view, runtime::wall_now_ns()); }
  // Polls every 100 ms for `seconds`; false when a stop signal came.
  bool listen(double seconds, const StopSignals& signals) {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    do {
      poll();
      if (signals.wait(std::chrono::milliseconds(100)) != 0) return false;
    } while (Clock::now() < until);
    poll();
    return true;
  }
};

// Opens the session: the graph (operand or --graph), the domain and network, then listens.
// nullopt with the exit status set when something is wrong.
std::optional<int> open_session(const SpyOptions& o, const cli::ParsedArgs& args,
                                const std::optional<std::filesystem::path>& graph_file,
                                Session& s) {
  const std::string command = o.table.info().command;
  std::vector<std::string> interfaces;
  std::vector<std::string> peers;
  network_of(o.common.network, args, interfaces, peers);
  std::uint32_t domain = static_cast<std::uint32_t>(args.value(o.common.domain));
  if (graph_file) {
    int status = exit_status::kSuccess;
    s.checked = checked_graph(*graph_file, command.c_str(), status);
    if (!s.checked) return status;
    domain = static_cast<std::uint32_t>(s.checked->graph.domain);
    s.view = spy::RigView();
  }
  if (const auto inventory = args.get(o.common.network.inventory)) {
    if (!s.checked) return usage_error("--inventory needs the graph", command);
    if (!apply_inventory(*inventory, s.checked->graph, "", interfaces, peers)) {
      return exit_status::ptgraph::kInvalidGraph;
    }
  }
  s.interfaces = interfaces;
  spy::WatchConfig config;
  config.domain = domain;
  config.interfaces = interfaces;
  config.peers = peers;
  // Unicast discovery: the hosts on this machine (the master, where the spy usually runs) are
  // found at its own addresses.
  if (!peers.empty()) {
    for (const auto& a : interfaces) {
      if (std::find(peers.begin(), peers.end(), a) == peers.end()) config.peers.push_back(a);
    }
  }
  config.user_data = graph::participant_user_data({s.checked ? s.checked->graph.name : "-", "",
                                                   static_cast<std::uint32_t>(getpid()),
                                                   graph::ParticipantRole::kSpy});
  try {
    s.watch = std::make_unique<spy::DomainWatch>(config);
    if (s.checked) s.watch->follow_graph(s.checked->graph.name);
  } catch (const spy::SpyError& e) {
    std::cerr << "ptgraph " << command << ": " << e.what() << "\n";
    return exit_status::ptgraph::kUnexpectedError;
  }
  return std::nullopt;
}

// The verbs whose one operand is the optional GRAPH: open the session on it.
std::optional<int> open_session_on_operand(const SpyOptions& o, const cli::ParsedArgs& args,
                                           Session& s) {
  const auto& ops = args.operands();
  if (ops.size() > 1) {
    return usage_error("unexpected argument '" + ops[1] + "'", o.table.info().command);
  }
  const auto file = ops.empty() ? std::nullopt : std::optional(std::filesystem::path(ops[0]));
  return open_session(o, args, file, s);
}

// Prints what `report` makes once after --wait, or every second with --watch.
template <class Report>
int listen_and_print(Session& s, const SpyOptions& o, const cli::ParsedArgs& args, bool watch,
                     Report report) {
  const StopSignals signals;
  if (!s.listen(args.value(o.common.wait), signals)) return exit_status::kSuccess;
  int status = report();
  if (!watch) return status;
  while (s.listen(1.0, signals)) {
    if (!args.has(o.common.json)) std::cout << "\n";
    status = report();
  }
  return status;
}

// --max-offset-ms when given, else the graph's lan.max_clock_offset_ms, else 33 ms.
double offset_limit_ms(const Session& s, const std::optional<double>& given) {
  if (given) return *given;
  return s.checked ? s.checked->graph.max_clock_offset_ms : graph::kDefaultMaxClockOffsetMs;
}

}  // namespace

int spy_hosts_command(const SpyHostsOptions& o, const cli::ParsedArgs& args) {
  Session s;
  if (const auto status = open_session_on_operand(o, args, s)) return *status;
  s.max_offset_ms = offset_limit_ms(s, args.get(o.max_offset));
  return listen_and_print(s, o, args, args.has(o.watch), [&] {
    const auto rows = spy::host_rows(s.context());
    std::cout << spy::format_hosts(rows, args.has(o.common.json)) << std::flush;
    if (rows.empty() && !args.has(o.common.json)) {
      std::cout << "nothing on DDS domain " << args.value(o.common.domain)
                << " (no participant discovered)\n";
    }
    return exit_status::kSuccess;
  });
}

int spy_topics_command(const SpyTopicsOptions& o, const cli::ParsedArgs& args) {
  Session s;
  if (const auto status = open_session_on_operand(o, args, s)) return *status;
  return listen_and_print(s, o, args, false, [&] {
    const auto rows = spy::topic_rows(s.context());
    std::cout << spy::format_topics(rows, args.has(o.common.json)) << std::flush;
    if (rows.empty() && !args.has(o.common.json)) std::cout << "no topic discovered\n";
    return exit_status::kSuccess;
  });
}

int spy_hz_command(const SpyHzOptions& o, const cli::ParsedArgs& args) {
  const auto& ops = args.operands();
  if (ops.size() > 1) return usage_error("unexpected argument '" + ops[1] + "'", "spy hz");
  Session s;
  if (const auto status = open_session(o, args, args.get(*o.common.graph), s)) return *status;
  const std::string topic = ops.empty() ? "" : ops[0];
  return listen_and_print(s, o, args, args.has(o.watch), [&] {
    const auto rows = spy::rate_rows(s.context(), topic);
    if (rows.empty()) {
      std::cerr << "ptgraph spy hz: no host's status reports "
                << (topic.empty() ? "any topic" : "topic '" + topic + "'") << "\n";
      return exit_status::ptgraph::kSpyRefused;
    }
    std::cout << spy::format_rates(rows, args.has(o.common.json)) << std::flush;
    return exit_status::kSuccess;
  });
}

int spy_bw_command(const SpyBwOptions& o, const cli::ParsedArgs& args) {
  Session s;
  if (const auto status = open_session_on_operand(o, args, s)) return *status;
  return listen_and_print(s, o, args, args.has(o.watch), [&] {
    std::cout << spy::format_bandwidth(spy::bandwidth(s.context()), args.has(o.common.json))
              << std::flush;
    return exit_status::kSuccess;
  });
}

int spy_check_command(const SpyCheckOptions& o, const cli::ParsedArgs& args) {
  Session s;
  if (const auto status = open_session_on_operand(o, args, s)) return *status;
  s.max_offset_ms = offset_limit_ms(s, args.get(o.max_offset));
  s.allow_mixed = args.has(o.allow_mixed);
  const bool watch = args.has(o.watch);
  const bool json = args.has(o.common.json);
  const StopSignals signals;
  if (!s.listen(args.value(o.common.wait), signals)) return exit_status::kSuccess;
  const auto report = [&](const spy::SpyContext& c, const std::vector<spy::Finding>& findings) {
    if (watch && !json) std::cout << spy::clock_time(c.now_ns) << " ";
    if (findings.empty() && c.view->participants().size() <= 1 && c.graph == nullptr) {
      std::cout << "nothing on the domain\n" << std::flush;
      return;
    }
    std::cout << spy::format_findings(findings, json, c.now_ns) << std::flush;
  };
  auto c = s.context();
  auto findings = spy::check_rig(c);
  report(c, findings);
  int status = spy::check_exit_status(findings);
  // --watch: a report every second, and at once when the verdict changes (a host lost shows
  // within the spy's 1.5 s lost_after and one 100 ms poll).
  auto last_report = Clock::now();
  if (!watch) return status;
  while (s.listen(0.1, signals)) {
    c = s.context();
    findings = spy::check_rig(c);
    const int now_status = spy::check_exit_status(findings);
    if (now_status == status && Clock::now() - last_report < std::chrono::seconds(1)) continue;
    if (!json) std::cout << "\n";
    report(c, findings);
    status = now_status;
    last_report = Clock::now();
  }
  return status;
}

int spy_echo_command(const SpyEchoOptions& o, const cli::ParsedArgs& args) {
  const auto& ops = args.operands();
  const std::string command = "spy echo";
  if (ops.size() != 1) return usage_error("expected one TOPIC", command);
  const std::string& topic = ops[0];
  std::optional<spy::SampleFilter> filter;
  if (const auto expr = args.get(o.filter)) {
    std::string why;
    filter = spy::SampleFilter::parse(*expr, why);
    if (!filter) return usage_error("--filter: " + why, command);
  }
  const std::int64_t limit = args.has(o.once) ? 1 : args.get(o.count).value_or(0);
  const bool json = args.has(o.common.json);
  if (json && args.has(o.yaml)) return usage_error("give --json or --yaml, not both", command);
  Session s;
  if (const auto status = open_session(o, args, args.get(*o.common.graph), s)) return *status;
  const StopSignals signals;
  if (!s.listen(args.value(o.common.wait), signals)) return exit_status::kSuccess;
  std::string why;
  const auto target = spy::echo_target(s.context(), topic, this_machine(), why);
  if (!target) {
    std::cerr << "ptgraph spy echo: " << why << "\n";
    return exit_status::ptgraph::kSpyRefused;
  }
  if (!target->refusal.empty()) {
    std::cerr << "ptgraph spy echo: " << target->refusal << "\n";
    std::cout << "topic: " << target->dds_topic << "\ntype: " << target->type << "\n"
              << target->metadata << std::flush;
    return exit_status::ptgraph::kSpyRefused;
  }
  if (!spy::in_catalog(target->type)) {
    std::string hosts;
    for (const auto& h : target->writer_hosts) hosts += (hosts.empty() ? "" : ", ") + h;
    std::cerr << "ptgraph spy echo: topic '" << target->dds_topic << "' has type " << target->type
              << ", which is not in ptgraph's catalog: cannot decode it"
              << " (written on " << hosts << ")\n";
    // Its samples' sizes and rate, when a writer announces the type so that Cyclone can
    // subscribe without knowing it.
    std::unique_ptr<spy::TopicReader> foreign;
    try {
      foreign = s.watch->open_foreign_reader(target->dds_topic, target->qos);
    } catch (const spy::SpyError& e) {
      std::cerr << "ptgraph spy echo: no sizes: " << e.what() << "\n";
      return exit_status::ptgraph::kSpyRefused;
    }
    const double listen_s = args.get(o.timeout).value_or(3.0);
    const std::int64_t most = args.has(o.once) ? 1 : args.get(o.count).value_or(0);
    const auto start = Clock::now();
    std::uint64_t samples = 0;
    std::size_t smallest = 0;
    std::size_t largest = 0;
    double total = 0;
    while (std::chrono::duration<double>(Clock::now() - start).count() < listen_s &&
           (most == 0 || static_cast<std::int64_t>(samples) < most) &&
           signals.wait(std::chrono::milliseconds(0)) == 0) {
      for (const auto& sample : foreign->take(256, std::chrono::milliseconds(100))) {
        const std::size_t n = sample.cdr.size();
        smallest = samples == 0 ? n : std::min(smallest, n);
        largest = std::max(largest, n);
        total += static_cast<double>(n);
        ++samples;
      }
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    std::cout << "topic: " << target->dds_topic << "\ntype: " << target->type
              << " (not in the catalog)\nwriters: " << hosts << "\nsamples: " << samples << " in "
              << spy::format_number(seconds, 1) << " s ("
              << spy::format_number(static_cast<double>(samples) / seconds, 1) << "/s)\n";
    if (samples > 0) {
      std::cout << "size: min " << smallest << " B, mean "
                << spy::format_number(total / static_cast<double>(samples), 0) << " B, max "
                << largest << " B (CDR with its 4-byte header)\n";
    }
    return exit_status::ptgraph::kSpyRefused;
  }
  std::unique_ptr<spy::TopicReader> reader;
  try {
    reader = s.watch->open_reader(target->dds_topic, target->type, target->qos);
  } catch (const spy::SpyError& e) {
    std::cerr << "ptgraph spy echo: " << e.what() << "\n";
    return exit_status::ptgraph::kSpyRefused;
  }
  const std::optional<double> timeout_s = args.get(o.timeout);
  auto last_sample = Clock::now();
  std::int64_t printed = 0;
  std::uint64_t malformed = 0;
  while (limit == 0 || printed < limit) {
    if (signals.wait(std::chrono::milliseconds(0)) != 0) break;
    const auto samples = reader->take(256, std::chrono::milliseconds(100));
    if (!samples.empty()) last_sample = Clock::now();
    for (const auto& sample : samples) {
      std::optional<msgs::Value> value;
      try {
        value = spy::decode_catalog(target->type, sample.cdr);
      } catch (const msgs::MalformedMessage& e) {
        if (malformed++ == 0)
          std::cerr << "ptgraph spy echo: refused a sample: " << e.what() << "\n";
        continue;
      }
      if (!value) continue;
      std::string error;
      if (filter && !filter->matches(*value, error)) {
        if (!error.empty()) return usage_error("--filter: " + error, command);
        continue;
      }
      const msgs::Value* shown = &*value;
      std::vector<const msgs::Value*> fields;
      if (const auto path = args.get(o.field)) {
        fields = msgs::select(*value, *path, error);
        if (!error.empty()) return usage_error("--field: " + error, command);
      }
      if (json) {
        if (fields.empty()) {
          std::cout << msgs::to_json(*shown) << "\n";
        } else {
          for (const auto* f : fields) std::cout << msgs::to_json(*f) << "\n";
        }
      } else {
        std::cout << "---\n";
        if (fields.empty()) {
          std::cout << msgs::to_yaml(*shown);
        } else {
          for (const auto* f : fields) std::cout << msgs::to_yaml(*f);
        }
      }
      if (limit != 0 && ++printed >= limit) break;
    }
    std::cout << std::flush;  // once a batch: a flush a sample halves the rate
    if (timeout_s &&
        std::chrono::duration<double>(Clock::now() - last_sample).count() > *timeout_s) {
      std::cerr << "ptgraph spy echo: no sample of '" << target->dds_topic << "' for " << *timeout_s
                << " s (" << reader->matched_writers() << " writer(s) matched)\n";
      return exit_status::ptgraph::kRigDegraded;
    }
  }
  return exit_status::kSuccess;
}

int spy_snapshot_command(const SpySnapshotOptions& o, const cli::ParsedArgs& args) {
  const std::string command = "spy snapshot";
  const auto& ops = args.operands();
  if (ops.size() != 1) return usage_error("expected one TOPIC", command);
  const std::string& topic = ops[0];
  int status = exit_status::kSuccess;
  const auto checked = checked_graph(args.value(o.graph), command.c_str(), status);
  if (!checked) return status;
  const auto& g = checked->graph;
  const auto it = g.topics.find(topic);
  if (it == g.topics.end()) {
    std::vector<std::string> names;
    for (const auto& [name, t] : g.topics) names.push_back(name);
    const std::string near = cli::closest_name(topic, names);
    std::cerr << "ptgraph spy snapshot: graph " << g.name << " has no topic '" << topic << "'"
              << (near.empty() ? "" : "; did you mean '" + near + "'?") << "\n";
    return exit_status::ptgraph::kSpyRefused;
  }
  const auto& t = it->second;
  if (!spy::snapshot_type(t.type)) {
    std::cerr << "ptgraph spy snapshot: topic '" << topic << "' is of type " << t.type
              << (g.forbidden_types.contains(t.type)
                      ? ", which snapshot does not write (Image, DepthImage, ToFFrame, PointCloud)"
                      : ", a small type: `ptgraph spy echo " + topic + "` prints it")
              << "\n";
    return exit_status::ptgraph::kSpyRefused;
  }
  std::vector<std::string> hosts;
  for (const auto& w : t.writers) {
    const std::string& h = g.components[w.component].host;
    if (std::find(hosts.begin(), hosts.end(), h) == hosts.end()) hosts.push_back(h);
  }
  std::string host = args.get(o.host).value_or("");
  std::string listed;
  for (const auto& h : hosts) listed += (listed.empty() ? "" : ", ") + h;
  if (hosts.empty()) {
    std::cerr << "ptgraph spy snapshot: no component of graph " << g.name << " writes '" << topic
              << "'\n";
    return exit_status::ptgraph::kSpyRefused;
  }
  if (host.empty() && hosts.size() > 1) {
    return usage_error("topic '" + topic + "' is written on " + listed + ": give --host", command);
  }
  if (host.empty()) host = hosts.front();
  if (std::find(hosts.begin(), hosts.end(), host) == hosts.end()) {
    return usage_error("host " + host + " does not write '" + topic + "' (" + listed + " do)",
                       command);
  }
  const std::string extension = t.type == "PointCloud" ? ".pcd" : ".png";
  if (args.value(o.output).extension() != extension) {
    return usage_error(
        "-o: a " + t.type + " is written as " + extension.substr(1) + ": give FILE" + extension,
        command);
  }
  spy::SnapshotRequest request;
  request.domain = static_cast<std::uint32_t>(g.domain);
  request.graph = g.name;
  request.host = host;
  request.topic = topic;
  request.type = t.type;
  request.timeout = std::chrono::milliseconds(std::lround(args.value(o.timeout) * 1000));
  std::string error;
  const auto sample = spy::snapshot(request, error);
  if (!sample) {
    std::cerr << "ptgraph spy snapshot: " << error << "\n";
    return exit_status::ptgraph::kRigDegraded;
  }
  const auto files = write_snapshot(*sample, args.value(o.output), error);
  if (files.empty()) {
    std::cerr << "ptgraph spy snapshot: " << error << "\n";
    return exit_status::ptgraph::kUnexpectedError;
  }
  std::visit(
      [&](const auto& m) {
        std::cout << topic << ": " << t.type << " " << m.width() << "x" << m.height()
                  << " from host " << host << ", stamp " << m.header().stamp_ns() << " ns\n";
      },
      *sample);
  for (const auto& f : files) {
    std::cout << "  " << f.string() << " (" << std::filesystem::file_size(f) << " bytes)\n";
  }
  return exit_status::kSuccess;
}

int spy_record_command(const SpyRecordOptions& o, const cli::ParsedArgs& args) {
  const std::string command = "spy record";
  const auto& ops = args.operands();
  if (ops.size() != 1) return usage_error("expected one GRAPH", command);
  Session s;
  if (const auto status = open_session(o, args, std::filesystem::path(ops[0]), s)) {
    return *status;
  }
  const auto& g = s.checked->graph;
  std::vector<std::string> wanted;
  if (const auto list = args.get(o.topics)) {
    std::size_t at = 0;
    while (at <= list->size()) {
      const auto comma = list->find(',', at);
      const std::string name =
          list->substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      if (!g.topics.contains(name)) {
        return usage_error("--topics: graph " + g.name + " has no topic '" + name + "'", command);
      }
      wanted.push_back(name);
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
  } else {
    for (const auto& [name, t] : g.topics) wanted.push_back(name);
  }
  const StopSignals signals;
  if (!s.listen(args.value(o.common.wait), signals)) return exit_status::kSuccess;

  struct Recorded {
    std::string topic;
    std::unique_ptr<spy::TopicReader> reader;
    std::uint16_t channel = 0;
    std::uint64_t messages = 0;
    std::uint64_t bytes = 0;
  };
  std::vector<std::pair<std::string, spy::EchoTarget>> targets;
  for (const auto& name : wanted) {
    std::string why;
    const auto target = spy::echo_target(s.context(), name, this_machine(), why);
    if (!target) {
      std::cerr << "ptgraph spy record: " << name << ": no writer seen, not recorded\n";
    } else if (!target->refusal.empty()) {
      std::cerr << "ptgraph spy record: " << name << ": " << target->refusal << "; not recorded\n";
    } else {
      targets.emplace_back(name, *target);
    }
  }
  if (targets.empty()) {
    std::cerr << "ptgraph spy record: nothing of graph " << g.name
              << " to record here; nothing written\n";
    return exit_status::ptgraph::kSpyRefused;
  }
  std::vector<Recorded> recorded;
  std::unique_ptr<record::McapWriter> writer;
  try {
    writer = std::make_unique<record::McapWriter>(args.value(o.output));
  } catch (const std::exception& e) {
    std::cerr << "ptgraph spy record: " << e.what() << "\n";
    return exit_status::ptgraph::kUnexpectedError;
  }
  std::map<std::string, std::uint16_t> schemas;
  const auto& idl = msgs::catalog_idl_schema();
  for (const auto& [name, target] : targets) {
    const std::string short_type = target.type.substr(target.type.rfind(':') + 1);
    auto& schema = schemas[short_type];
    if (schema == 0) {
      schema = writer->add_schema(msgs::schema_name(short_type), "omgidl",
                                  std::as_bytes(std::span<const char>(idl.data(), idl.size())));
    }
    Recorded r;
    r.topic = name;
    try {
      r.reader = s.watch->open_reader(target.dds_topic, target.type, target.qos);
    } catch (const spy::SpyError& e) {
      std::cerr << "ptgraph spy record: " << name << ": " << e.what() << "\n";
      continue;
    }
    r.channel = writer->add_channel(schema, name, "cdr",
                                    {{"ptgraph.type", short_type}, {"ptgraph.recorder", "spy"}});
    recorded.push_back(std::move(r));
  }
  std::cerr << "ptgraph spy record: recording " << recorded.size() << " topic(s) into "
            << args.value(o.output).string() << "\n";
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(args.get(o.duration).value_or(1e9)));
  auto last_flush = Clock::now();
  while (Clock::now() < until && signals.wait(std::chrono::milliseconds(0)) == 0) {
    bool any = false;
    for (auto& r : recorded) {
      for (const auto& sample : r.reader->take(256, std::chrono::milliseconds(any ? 0 : 20))) {
        any = true;
        // The header stamp: every catalog message starts with its MessageHeader, whose first
        // field is stamp_ns, right after the 4-byte encapsulation.
        std::int64_t stamp = 0;
        if (sample.cdr.size() >= 12) std::memcpy(&stamp, sample.cdr.data() + 4, sizeof stamp);
        writer->write(r.channel, static_cast<std::uint64_t>(runtime::wall_now_ns()),
                      static_cast<std::uint64_t>(std::max<std::int64_t>(stamp, 0)), sample.cdr);
        ++r.messages;
        r.bytes += sample.cdr.size();
      }
    }
    if (Clock::now() - last_flush > std::chrono::seconds(1)) {
      writer->flush();
      last_flush = Clock::now();
    }
  }
  try {
    writer->close();
  } catch (const std::exception& e) {
    std::cerr << "ptgraph spy record: " << e.what() << "\n";
    return exit_status::ptgraph::kUnexpectedError;
  }
  for (const auto& r : recorded) {
    std::cout << r.topic << ": " << r.messages << " messages, " << r.bytes << " bytes\n";
  }
  std::cout << "wrote " << writer->messages_written() << " messages to "
            << args.value(o.output).string() << "\n";
  return exit_status::kSuccess;
}

namespace {

// Keys from a terminal without Enter or echo while it lives; nothing when stdin is not one.
class TerminalKeys {
 public:
  TerminalKeys() {
    if (isatty(STDIN_FILENO) == 0 || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~TerminalKeys() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;
  // The next key pressed, or 0.
  char key() const {
    char c = 0;
    if (!active_ || read(STDIN_FILENO, &c, 1) != 1) return 0;
    return c;
  }

 private:
  termios saved_{};
  bool active_ = false;
};

}  // namespace

int spy_top_command(const SpyTopOptions& o, const cli::ParsedArgs& args) {
  Session s;
  if (const auto status = open_session_on_operand(o, args, s)) return *status;
  const std::vector<spy::TopSort> sorts = {spy::TopSort::kCpu, spy::TopSort::kRate,
                                           spy::TopSort::kLatency, spy::TopSort::kDrops,
                                           spy::TopSort::kHost};
  std::size_t sort = 0;
  while (spy::top_sort_name(sorts[sort]) != args.value(o.sort)) ++sort;
  std::string host = args.get(o.host).value_or("");
  const bool terminal = isatty(STDOUT_FILENO) != 0;
  const TerminalKeys keys;
  const StopSignals signals;
  spy::TopModel model;
  const auto limit = args.get(o.count).value_or(0);
  if (!s.listen(std::min(args.value(o.common.wait), 1.5), signals)) return exit_status::kSuccess;
  for (std::int64_t shown = 0; limit == 0 || shown < limit; ++shown) {
    const auto c = s.context();
    const auto rows = model.rows(c, sorts[sort], host);
    const std::string screen = spy::format_top(c, rows, spy::bandwidth(c), sorts[sort], host) +
                               (terminal ? "keys: s sort  f next host  a all hosts  q quit\n" : "");
    std::cout << (terminal ? "\x1b[H\x1b[2J" : (shown == 0 ? "" : "\n")) << screen << std::flush;
    if (limit != 0 && shown + 1 >= limit) break;
    // A second of listening, with the keys read every 100 ms.
    const auto until = Clock::now() + std::chrono::seconds(1);
    bool redraw = false;
    while (Clock::now() < until && !redraw) {
      if (!s.listen(0.1, signals)) return exit_status::kSuccess;
      for (char k = keys.key(); k != 0; k = keys.key()) {
        if (k == 'q') return exit_status::kSuccess;
        if (k == 's') sort = (sort + 1) % sorts.size();
        if (k == 'a') host.clear();
        if (k == 'f') {
          std::vector<std::string> names;
          for (const auto& [key, rec] : s.view.hosts()) names.push_back(rec.host);
          const auto at = std::find(names.begin(), names.end(), host);
          host = names.empty()                                ? ""
                 : at == names.end() || at + 1 == names.end() ? names.front()
                                                              : *(at + 1);
        }
        redraw = true;
      }
    }
  }
  return exit_status::kSuccess;
}

}  // namespace ptg::tools
