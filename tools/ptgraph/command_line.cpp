#include "tools/ptgraph/command_line.hpp"

#include "tools/cli/exit_codes.hpp"
#include "tools/cli/manual.hpp"
#include "tools/cli/text.hpp"

namespace ptg::tools {

namespace {

constexpr const char* kProgram = "ptgraph";

constexpr const char* kDescription =
    R"(ptgraph tracks people and robots with many cameras on several computers: typed components
exchange IDL messages over DDS, and a YAML graph file places each component on a host.

This build checks, plans, draws and runs graph files. Runnable components: the simulator
(sim.*), recording and playback (sink.record, source.replay), real data (source.pcd,
source.images, source.openni2), the people detectors (detector.*, fusion.users), the ToF
propagator (tof.propagator), the robot's marker (marker.tag_detector, marker.fusion), the
tracker and the flow counter (tracker.people, counter.flow), live scores (eval.tracks) and
utilities (util.*). Components not built yet (safety.distance) are registered for their
contracts: their graphs validate and plan, `run` refuses them by name and `run
--runnable-only` leaves them out (`ptgraph components` says which).)";

constexpr const char* kValidate =
    R"(Loads FILE (with its include: files and replicate: blocks), checks it against the
registered component contracts, and plans its placement. Every error and warning is
printed as FILE:LINE:COLUMN: error: KEY: MESSAGE, with a hint. Checks: top-level keys,
component types, params (unknown, mistyped, out of range, not among the choices,
missing), ports (unknown, required input unconnected), topics (two writers where one
is allowed, two types), hosts (undeclared, missing), duplicate names, include cycles,
cycles without a feedback edge, QoS a reader asks but its writer does not offer,
forbidden types crossing hosts (lan.forbid), and the LAN budget (lan.budget_mbps).
Warnings: topics nobody reads or nobody writes.)";

constexpr const char* kPlan =
    R"(The placement: each host's components; each topic's type, transport (in-process or
LAN), estimated Mbit/s and route; the LAN traffic per host pair against the budget.
Diagnostics go to stderr. --json prints the plan as JSON for scripts.)";

constexpr const char* kDeploy =
    R"(Deploys GRAPH onto the machines of the inventory (FILE: each host's address and ssh
target) with Ansible (Debian's ansible-core), over ssh. Every VERB first checks GRAPH as
validate does and the inventory (every host of the graph in it, with an ssh target),
collects every file the graph uses (the graph file, its includes and calibration files
for every host; each file or folder a component reads, such as a scenario, zones or a
cube model, for that component's host), names the release (the package's version and a
hash of those files and the inventory), and writes Ansible's files to DIR, kept for an
operator to read and run by hand (cd DIR && ansible-playbook push.yml). A missing file,
a file outside the directory deploy runs in, or a host without an ssh target is an
error before anything is written (exit 2).
VERBs: plan prints what goes where (--json: one object a host). check runs the checks
every other playbook runs first, on every host before any changes: reachable over ssh,
the inventory address on one of its interfaces, free disk for the release, the version
the plan needs. push installs the package (--package) where a host has another version
and copies the host's files into /var/lib/ptgraph/GRAPH/releases/RELEASE, linked as
current (the release before it as previous). up, down and restart start, stop and
restart ptgraph@GRAPH.service (where systemd is not PID 1: the same command under
daemon(1)). status is `ptgraph status GRAPH` on this machine. rollout goes one host at
a time, the master first: push, restart, and `ptgraph spy check` until the rig is
healthy (--healthy-within); a host that is not sends it and every host before it back
to what they ran, and stops. logs HOST prints the last --lines of its log. push, up,
down and restart take a HOST to act on that host only. ssh uses this user's ssh
settings and keys (Ansible's ANSIBLE_PRIVATE_KEY_FILE and other variables apply).)";

constexpr const char* kPreflight =
    R"(Checks, before GRAPH starts, that the machines of the inventory can run it, and prints a
pass/fail table. Over ssh (Ansible, as deploy): each host answers; it runs the plan's
ptgraph version and release (as deploy pushed them); its inventory address is one of its
interfaces'; no two hosts share an address or a machine; chrony is synchronised; the
disk where its components write has --min-free-mb. Then a probe graph runs on every host
at once (DIR/preflight/probe.yaml): for each LAN edge of the plan (a topic from its
writer's host to a reader's host) a util.probe_source sends messages of the edge's size,
with its QoS, at --rate-factor times its planned rate for --seconds, and a
util.probe_sink on the reader counts them: DDS discovery between every host pair the
plan connects, each edge's delivery (reliable edges: every message; best effort: 99%)
and latency p99 (below --max-latency-ms), and each host's clock offset to the master as
the runtime measures it, against the graph's lan.max_clock_offset_ms. Changes nothing on
a host but /tmp/ptgraph-preflight. Exit 0 when every check passes, 3 when one fails.)";

constexpr const char* kDot =
    R"(The graph as a Graphviz picture: one box per host, a node per component (yellow: not
runnable in this build), an edge per writer -> reader labelled with the topic, its type
and estimated Mbit/s. Edges crossing the LAN are blue; forbidden crossings red. Prints
DOT; --svg renders SVG with Graphviz's dot (apt-get install graphviz). Writes to OUT
with -o. An invalid graph is drawn too, and the exit status is 2.)";

constexpr const char* kSchema =
    R"(Prints a JSON Schema (2020-12) of graph files, generated from the registered
components: with it, an editor's YAML language server completes and checks component
types, params (type, range, choices) and ports. Put it next to your graphs and add
`# yaml-language-server: $schema=graph.schema.json` as a graph's first line. What ties
values together (declared hosts, one writer per topic, cycles, includes, LAN traffic)
only `ptgraph validate` checks.)";

constexpr const char* kRun =
    R"(Checks FILE like validate (an invalid graph starts nothing, exit 2), then runs it.
--host NAME starts the components placed on NAME in this process: each on its own
strand (never two of its callbacks at once) over a thread pool sized to the cores;
readers on this host get each message in process, readers on other hosts over Fast
DDS (UDP). A heavy type (lan.forbid) is never bound to a participant that reaches the
LAN, even when validation was skipped. Before it builds anything the host listens to
the graph's heartbeats until it hears the master (at most 3 s): a process already
running NAME refuses this one (exit 3, naming its pid, machine, address and start),
a host on another kind or speed of clock is refused, and without --clock-origin the
run's origin is taken from the hosts already up (the master's first), so that a host
started late or restarted joins the scenario where it is; the first host up takes
its own start. Publishes this host's status at 1 Hz and heartbeats at 4 Hz, logs
every other host's joining, loss (within 2 s), return and restart (and two processes
claiming one host, once), and prints the live table of all hosts: in place on a
terminal, every 5 s otherwise. A component that throws is marked failed and
isolated; with restart: on-failure it is rebuilt after a backoff (0.5 s, doubling, at
most 30 s). SIGINT or SIGTERM stops within about 2 s: queued messages are handled,
components' stop() runs (sinks flush), then DDS closes.
--local starts every host of FILE as a child process of this machine (on loopback),
all with one origin, the moment they are up (about 3.5 s after the launch; --duration
counts from there), prints their table, and stops them all on SIGINT, SIGTERM,
--duration, or when one exits.)";

constexpr const char* kStatus =
    R"(Listens on FILE's DDS domain for --wait seconds (default 2.5) and prints the status of
every host of the graph that is running: its clock offset to the master (marked beyond
the graph's lan.max_clock_offset_ms), CPU, memory, each component's state, CPU time,
errors and restarts, each port's messages/s, bytes/s, drops and receive latency
p50/p99; and names the hosts it did not hear from. --view full prints all of it;
--view summary one line per host (its components by state, messages/s in and out,
drops, worst input p99), a line for the rig, and one line per thing that needs
attention (a lost host, a failed component, errors, restarts, drops, a clock over the
limit); --view auto (default) is full up to 4 hosts and the summary beyond. --json
prints everything as JSON for scripts; --watch keeps printing every second until
SIGINT. Takes --inventory (every host a peer), --interface, --peer and --loopback
like run. Exit 0 when every host of the graph is up, 3 when one is silent.)";

constexpr const char* kComponents =
    R"(Every registered component type with its ports, params (type, default, unit, range or
choices) and whether it is runnable in this build.
--readme FILE... rewrites the port and param tables of the READMEs given, each between a
`<!-- contract: TYPE -->` line and a `<!-- end contract -->` line, from the contracts;
with --check it changes nothing and exits 2 when a table differs (as the READMEs' test
does).)";

constexpr const char* kSelfcheck =
    R"(Starts a second ptgraph process, sends it N Heartbeat messages over DDS (shared-memory
transport, as between two processes of one host), and checks that each echo comes back
with the same counter and send time, from the other process. Prints the round-trip
time. Touches no network interface.)";

constexpr const char* kSpyCommon =
    R"(

The spy is Cyclone DDS watching the rig that Fast DDS runs: it reads discovery, the
runtime's heartbeats and 1 Hz status, and subscribes to nothing heavy. It listens --wait
seconds, then prints a table, or with --json one JSON object a line. Without a graph it
watches --domain and every ptgraph graph it discovers; with one, its domain, and it
knows what should run. Takes --inventory, --interface, --peer and --loopback like
run.)";

constexpr const char* kSpyHosts =
    R"(Every participant of the domain: its host, graph and role (host; local: the host's
participant for heavy topics; status; spy), machine (host name and addresses), process
and pid, vendor (ptgraph on Fast DDS, other Fast DDS, Cyclone DDS, RTI, ...), ptgraph
version and graph-files hash (* when unlike the graph's other hosts), clock offset to
the master with its jitter (! above --max-offset-ms), when it was last heard, and its
state: up, joining, lost since T, returned T, replaced by pid P, or not seen (a host of
GRAPH nobody runs). JSON fields: host, graph, role, machine, process, pid, vendor,
version, graph_hash, differs, clock_offset_ms, clock_jitter_ms, clock_over_limit,
heard_s_ago, state, up, guid_prefix.)";

constexpr const char* kSpyTopics =
    R"(Every topic of the domain: its DDS name and type, each writer and reader with its host,
process, component (from the host's status) and QoS; and, marked !, readers that match
no writer with the policy that refuses (reliability, durability, deadline, ownership,
liveliness, partition, data representation, or the type) and both sides' hosts and
processes, and writers nobody reads. Topics of other programs are listed with their
types. JSON fields: topic, type, graph_topic, ptgraph, writers and readers (host,
process, component, qos, foreign), problems.)";

constexpr const char* kSpyEcho =
    R"(Prints the samples of TOPIC (a graph topic, "tracks", or a DDS name, "ptg/demo/tracks")
decoded as YAML documents, or JSON lines with --json. --field PATH prints one field
("header.stamp_ns", "items[0].centroid", "items[*].confidence"); --filter EXPR prints
only samples where it holds: PATH OP VALUE conditions joined by &&, OP one of == != <
<= > >=, true when any element of a [*] path matches. Stops after -n samples, or one
with --once, or at SIGINT. A heavy type (GRAPH's lan.forbid; without a graph Image,
DepthImage, PointCloud, ToFFrame) is never subscribed across the LAN: echo prints its
rate and size from the writer's status, names the host to run on, and exits 2. A type
that is not in ptgraph's catalog is named with its writers and, when a writer announces
its type information (XTypes: Cyclone DDS programs do), its samples are counted for
--timeout seconds (default 3) and their rate and sizes printed, undecoded; exit 2.)";

constexpr const char* kSpyTop =
    R"(A live view of the rig from its hosts' 1 Hz status, redrawn every second: each host
with its state, clock offset to the master and jitter (! above 33 ms), CPU and memory,
and when it was last heard; the LAN's use against GRAPH's lan.budget_mbps with each host
pair's share (! 50% above the plan); then one row per component: host, type, state
(running, starting, failed, stopped, lost), CPU share of one core between its host's
last two statuses, messages in and out per second, drops, the worst input's latency p50
and p99 from the acquisition stamp, and restarts. On a terminal it redraws in place and
reads keys: s the next sort (cpu, rate, latency, drops, host), f the next host only, a
all hosts, q quit. Piped, it prints one plain screen a second, for logs.)";

constexpr const char* kSpyRecord =
    R"(Records the topics of GRAPH that reach this machine into an MCAP file laid out as
sink.record lays it out (one channel per topic, CDR messages, the catalog's OMG IDL as
each channel's schema, metadata ptgraph.type and ptgraph.recorder "spy"), so pteval,
source.replay and Foxglove read it. A heavy topic of another host is never subscribed:
it is named and left out. The log time is this machine's clock at arrival, the publish
time the message's header stamp. Prints, at the end, the messages and bytes per
topic.)";

constexpr const char* kSpySnapshot =
    R"(Writes one frame of a heavy topic (an Image, DepthImage, ToFFrame or PointCloud) to a
file, on the host that writes it: the runtime keeps a writer of every heavy topic that
reaches this machine's shared memory only, and sends to it only while a reader such as
this one matches, so the frame never crosses a network interface. Images are written as
PNG as they are (rgb8, bgr8, mono8, mono16); depth and ToF frames as a colour-mapped
PNG (turbo over the frame's range, invalid pixels black) at FILE, the depth in
millimetres as a 16-bit PNG at FILE with ".raw" before the extension, and a ToF frame's
amplitude at ".amplitude"; point clouds as binary PCD (x y z, and rgb when the cloud has
colours).
Needs the graph: the topic's type, the host that writes it and the DDS domain come from
it. Prints each file written with its size. Exit 3 when no frame came within --timeout,
2 when the topic is not a heavy one of the graph.)";

constexpr const char* kSpyHz =
    R"(The rate of TOPIC (every topic without one) measured where it is written: messages/s,
minimum and maximum interval and jitter over the last second, bytes/s, drops, from each
writer's status, without subscribing to the data; then each reader's figures (receive
latency p50), so a difference shows loss on the way. With --graph, the plan's estimate
beside it, marked ! when the writer is 50% above it. JSON fields: topic, host,
component, port, side, messages_per_s, bytes_per_s, interval_min_ms, interval_max_ms,
interval_jitter_ms, drops, latency_p50_ms, plan_messages_per_s, over_estimate.)";

constexpr const char* kSpyBw =
    R"(LAN bandwidth per host pair: what each host's writers sent to readers on another host,
measured at the writers (their status, not subscribing), as payload and as an estimate
on the wire (RTPS, UDP, IP and Ethernet headers, discovery and reliability traffic, the
runtime's own status and heartbeats); what the readers got; and with GRAPH the plan's
estimate (! when 50% above it) and the LAN total against lan.budget_mbps. Then, per
host, what its components write wherever it goes (in process, shared memory, LAN), of it
what went to other hosts, and its heaviest topic. JSON fields: from, to, payload_mbps,
wire_mbps, received_mbps, plan_mbps, over_estimate, topics; per host: host,
written_mbps, lan_payload_mbps, heaviest_topic, heaviest_mbps; then a total line: total
("lan"), time_ns, wire_mbps, budget_mbps, over_budget.)";

constexpr const char* kSpyCheck =
    R"(What runs against what GRAPH says, one finding a line: hosts silent or lost (2 s after
a host dies: heartbeats every 250 ms, lost after 1.5 s), components missing, failed,
starting or restarted, writers the graph does not have, participants that are not
ptgraph's, version or graph-file mismatches, clock offsets over --max-offset-ms,
readers matching no writer, and any heavy type on the LAN. Exit 0 healthy, 3 degraded,
4 broken, so that monitoring can call it; --watch prints the verdict every second with
its time. JSON fields: severity (degraded, broken), subject, what.)";

constexpr const char* kEnvironment =
    R"(FASTRTPS_DEFAULT_PROFILES_FILE   Fast DDS XML profiles; ptgraph sets every QoS it relies on
                                 in code, so profiles are not needed.)";

}  // namespace

ProgramOptions::ProgramOptions()
    : table({.program = kProgram,
             .command = "",
             .operands = "",
             .summary = "run and check ptgraph dataflow graphs",
             .description = kDescription}),
      version(
          table.flag("--version").help("print the version, the git revision and the build type")) {}

ValidateOptions::ValidateOptions()
    : table({.program = kProgram,
             .command = "validate",
             .operands = "FILE",
             .summary = "check a graph file against the component contracts",
             .description = kValidate}) {}

PlanOptions::PlanOptions()
    : table({.program = kProgram,
             .command = "plan",
             .operands = "FILE",
             .summary = "print where each component runs and what crosses the LAN",
             .description = kPlan}),
      json(table.flag("--json").help("print the plan as JSON for scripts")) {}

DotOptions::DotOptions()
    : table({.program = kProgram,
             .command = "dot",
             .operands = "FILE",
             .summary = "draw a graph with Graphviz",
             .description = kDot}),
      svg(table.flag("--svg").help(
          "render SVG with Graphviz's dot (apt-get install graphviz) instead of printing DOT")),
      out(table.path("-o", "OUT").help("write to OUT").default_text("stdout")) {}

SchemaOptions::SchemaOptions()
    : table({.program = kProgram,
             .command = "schema",
             .operands = "",
             .summary = "print the JSON Schema of graph files, for editors",
             .description = kSchema}) {}

ComponentsOptions::ComponentsOptions()
    : table({.program = kProgram,
             .command = "components",
             .operands = "[--readme FILE...]",
             .summary = "list every registered component type",
             .description = kComponents}),
      markdown(table.flag("--markdown").help("print Markdown: a section and a table per type")),
      readme(table.flag("--readme")
                 .help("rewrite the contract tables of the README FILEs given as operands")
                 .not_in_synopsis()),
      check(table.flag("--check").help(
          "with --readme: change nothing, say which tables differ, exit 2 if any does")) {}

NetworkOptions::NetworkOptions(cli::OptionTable& table, std::string inventory_help)
    : inventory(table.path("--inventory", "FILE").help(std::move(inventory_help))),
      interfaces(table.text("--interface", "ADDR")
                     .help("an IPv4 address of this host's LAN interface")
                     .default_text("every interface")
                     .repeatable()),
      peers(table.text("--peer", "ADDR")
                .help("unicast discovery peer")
                .default_text("multicast discovery")
                .repeatable()),
      loopback(table.flag("--loopback")
                   .help("--interface 127.0.0.1 --peer 127.0.0.1: hosts on this machine only")) {}

RunOptions::RunOptions()
    : table({.program = kProgram,
             .command = "run",
             .operands = "FILE (--host NAME | --local)",
             .summary = "run a graph's components on this host, or every host on this machine",
             .description = kRun}),
      host(table.text("--host", "NAME")
               .help("start the components placed on NAME in this process")
               .not_in_synopsis()),
      local(table.flag("--local")
                .help("start every host of FILE as a child process of this machine (on loopback)")
                .not_in_synopsis()),
      duration(table.number("--duration", "S", cli::NumberRange::above(0), "s")
                   .help("stop after this long")),
      clock(table.choice("--clock", {"wall", "sim"})
                .help("the graph clock. sim runs --speed X times faster than real time; timers "
                      "tick faster and every stamp is the tick's own graph time, consistent "
                      "across --local hosts")
                .default_value("wall")),
      speed(table.number("--speed", "X", cli::NumberRange::above_up_to(0, 1000))
                .help("with --clock sim: how many times faster than real time the clock runs")
                .default_value(10)),
      report(table.path("--report", "DIR")
                 .help("with --local: write the last status of every host (per-component CPU "
                       "time, message rates, drops, skipped ticks) to DIR/status.txt and "
                       "DIR/status.json when the run ends")),
      runnable_only(table.flag("--runnable-only")
                        .help("leave out the components this build cannot run yet (each named "
                              "on stderr) instead of refusing to start; their topics keep only "
                              "the endpoints that run")),
      clock_origin(table.integer("--clock-origin", "NS", {})
                       .help("when the run started, in ns since the epoch, the same on every "
                             "host of the run (simulated cameras render the same scenario "
                             "instants, sim clocks agree); --local gives every host one")
                       .default_text("the run's, from the hosts up; else now")),
      network(table,
              "the rig's host inventory (deploy/inventory.yaml, hosts: NAME: {address: IPv4}): "
              "this host's address as the interface, the others' as unicast discovery peers; a "
              "host of the graph missing from it is an error (exit 2)"),
      threads(table.integer("--threads", "N", {1, 256})
                  .help("worker threads")
                  .default_text("one per core")),
      no_table(table.flag("--no-table").help("log lines only")) {}

StatusOptions::StatusOptions()
    : table({.program = kProgram,
             .command = "status",
             .operands = "FILE",
             .summary = "print the status of every host of a running graph",
             .description = kStatus}),
      json(table.flag("--json").help("print the same as JSON for scripts")),
      watch(table.flag("--watch").help("keep printing every second until SIGINT")),
      wait(table.number("--wait", "S", cli::NumberRange::above_up_to(0, 600), "s")
               .help("listen this long before printing")
               .default_value(2.5)),
      view(table.choice("--view", {"auto", "full", "summary"})
               .help("every port, one line per host, or full up to 4 hosts")
               .default_value("auto")),
      network(table,
              "the rig's host inventory (deploy/inventory.yaml): every host's address as a "
              "unicast discovery peer; a host of the graph missing from it is an error (exit "
              "2)") {}

SelfcheckOptions::SelfcheckOptions()
    : table({.program = kProgram,
             .command = "selfcheck",
             .operands = "",
             .summary = "check DDS between two ptgraph processes of this machine",
             .description = kSelfcheck}),
      messages(
          table.integer("--messages", "N", {1, 100000}).help("messages to send").default_value(20)),
      timeout_ms(table.integer("--timeout-ms", "MS", {100, 600000})
                     .help("for discovery and for the echoes")
                     .default_value(10000)),
      domain(table.integer("--domain", "D", {1, 232})
                 .help("DDS domain id")
                 .default_text("100 + pid % 100")),
      echo(table.flag("--echo")
               .help("be the second process: echo --messages Heartbeats on --topic in --domain "
                     "(selfcheck starts itself so)")
               .not_in_synopsis()),
      topic(table.text("--topic", "NAME")
                .help("with --echo: the topic the Heartbeats come on")
                .not_in_synopsis()) {}

SpyCommonOptions::SpyCommonOptions(cli::OptionTable& table, bool graph_option)
    : network(table,
              "the rig's host inventory (deploy/inventory.yaml): every host's address as a "
              "unicast discovery peer"),
      domain(table.integer("--domain", "D", {0, 232})
                 .help("DDS domain id when no graph is given")
                 .default_value(0)),
      wait(table.number("--wait", "S", cli::NumberRange::above_up_to(0, 600), "s")
               .help("listen this long before printing")
               .default_value(2.5)),
      json(table.flag("--json").help("one JSON object a line, for scripts")) {
  if (graph_option) {
    graph = table.path("--graph", "FILE").help("the graph that runs: its domain, topics, plan");
  }
}

SpyOptions::SpyOptions(const char* verb, const char* operands, const char* summary,
                       const char* description, bool graph_option)
    : table({.program = kProgram,
             .command = std::string("spy ") + verb,
             .operands = operands,
             .summary = summary,
             .description = std::string(description) + kSpyCommon}),
      common(table, graph_option) {}

SpyHostsOptions::SpyHostsOptions()
    : SpyOptions("hosts", "[GRAPH]", "every participant of a running rig, its host and state",
                 kSpyHosts, false),
      max_offset(
          table.number("--max-offset-ms", "MS", cli::NumberRange::above_up_to(0, 60000), "ms")
              .help("clock offset to the master above which a host is flagged")
              .default_text("GRAPH's lan.max_clock_offset_ms, else 33 ms")),
      watch(table.flag("--watch").help("keep printing every second until SIGINT")) {}

SpyTopicsOptions::SpyTopicsOptions()
    : SpyOptions("topics", "[GRAPH]", "every topic, its writers and readers and why they match",
                 kSpyTopics, false) {}

SpyEchoOptions::SpyEchoOptions()
    : SpyOptions("echo", "TOPIC", "print the samples of a topic, decoded", kSpyEcho, true),
      field(table.text("--field", "PATH").help("print only this field of each sample")),
      filter(table.text("--filter", "EXPR").help("print only samples where EXPR holds")),
      count(table.integer("-n", "N", {1, 100000000}).help("stop after N samples")),
      once(table.flag("--once").help("stop after one sample (-n 1)")),
      yaml(table.flag("--yaml").help("YAML documents (the default)")),
      timeout(table.number("--timeout", "S", cli::NumberRange::above_up_to(0, 86400), "s")
                  .help("give up when no sample came for this long (exit 3)")
                  .default_text("wait until SIGINT")) {}

SpyHzOptions::SpyHzOptions()
    : SpyOptions("hz", "[TOPIC]", "rate, intervals and jitter of topics, measured at the writer",
                 kSpyHz, true),
      watch(table.flag("--watch").help("keep printing every second until SIGINT")) {}

SpyBwOptions::SpyBwOptions()
    : SpyOptions("bw", "[GRAPH]", "LAN bandwidth per host pair against the plan and budget", kSpyBw,
                 false),
      watch(table.flag("--watch").help("keep printing every second until SIGINT")) {}

SpyCheckOptions::SpyCheckOptions()
    : SpyOptions("check", "[GRAPH]", "what runs against what the graph says; exit 0, 3 or 4",
                 kSpyCheck, false),
      max_offset(
          table.number("--max-offset-ms", "MS", cli::NumberRange::above_up_to(0, 60000), "ms")
              .help("clock offset to the master above which a host is degraded")
              .default_text("GRAPH's lan.max_clock_offset_ms, else 33 ms")),
      watch(table.flag("--watch").help("print the verdict every second until SIGINT")),
      allow_mixed(table.flag("--allow-mixed")
                      .help("hosts on other versions or graph files than the rest are not "
                            "degraded (a rollout in progress)")) {}

SpyTopOptions::SpyTopOptions()
    : SpyOptions("top", "[GRAPH]", "a live view of hosts and components, htop-like", kSpyTop,
                 false),
      sort(table.choice("--sort", {"cpu", "rate", "latency", "drops", "host"})
               .help("the rows' order (key s cycles)")
               .default_value("cpu")),
      host(table.text("--host", "NAME").help("only this host's components (key f cycles)")),
      count(table.integer("-n", "N", {1, 1000000})
                .help("stop after N screens")
                .default_text("until q or SIGINT")) {}

SpyRecordOptions::SpyRecordOptions()
    : SpyOptions("record", "GRAPH", "record what reaches this machine, as sink.record does",
                 kSpyRecord, false),
      output(table.path("-o", "FILE").help("the MCAP file to write").required()),
      topics(table.text("--topics", "LIST")
                 .help("comma-separated graph topics to record")
                 .default_text("every topic of GRAPH that may reach this machine")),
      duration(table.number("--duration", "S", cli::NumberRange::above(0), "s")
                   .help("stop after this long")
                   .default_text("at SIGINT")) {}

SpySnapshotOptions::SpySnapshotOptions()
    : table({.program = kProgram,
             .command = "spy snapshot",
             .operands = "TOPIC",
             .summary = "one frame of a heavy topic, on the host that writes it",
             .description = kSpySnapshot}),
      graph(table.path("--graph", "FILE")
                .help("the graph that runs (its domain and the topic's "
                      "type and host)")
                .required()),
      output(table.path("-o", "FILE")
                 .help("the file to write: .png for a frame, .pcd for a "
                       "cloud")
                 .required()),
      host(table.text("--host", "NAME")
               .help("the writer's host, when several hosts write TOPIC")
               .default_text("the one host that writes it")),
      timeout(table.number("--timeout", "S", cli::NumberRange::above_up_to(0, 600), "s")
                  .help("give up when no frame came for this long (exit 3)")
                  .default_value(10)) {}

DeployOptions::DeployOptions()
    : table({.program = kProgram,
             .command = "deploy",
             .operands = "GRAPH VERB [HOST]",
             .summary = "deploy a graph onto its machines with Ansible",
             .description = kDeploy}),
      inventory(table.path("--inventory", "FILE")
                    .help("the rig's host inventory: each host's address and ssh target")
                    .required()),
      out(table.path("-o", "DIR")
              .help("where the inventory and playbooks are written")
              .default_text("deploy-GRAPH")),
      package(table.path("--package", "DEB")
                  .help("the Debian package to push (tools/package); default none: the hosts "
                        "keep the version they have")),
      interfaces(table.text("--interface", "ADDR")
                     .help("this machine's address on the rig's LAN, for status and rollout's "
                           "check")
                     .default_text("every interface")
                     .repeatable()),
      healthy_within(
          table.number("--healthy-within", "S", cli::NumberRange::above_up_to(0, 600), "s")
              .help("rollout: how long a restarted host has to be healthy")
              .default_value(30)),
      lines(table.integer("--lines", "N", {1, 1000000})
                .help("logs: how many of the last lines")
                .default_value(100)),
      json(table.flag("--json").help("plan: print the plan as one JSON object a host")) {}

PreflightOptions::PreflightOptions()
    : table({.program = kProgram,
             .command = "preflight",
             .operands = "GRAPH",
             .summary = "check the rig's machines before a graph starts; a pass/fail table",
             .description = kPreflight}),
      inventory(table.path("--inventory", "FILE")
                    .help("the rig's host inventory: each host's address and ssh target")
                    .required()),
      out(table.path("-o", "DIR")
              .help("where the Ansible files and the results (DIR/preflight/) are written")
              .default_text("deploy-GRAPH")),
      package(table.path("--package", "DEB")
                  .help("the package the hosts must run (its version); default this ptgraph's")),
      interfaces(table.text("--interface", "ADDR")
                     .help("this machine's address on the rig's LAN, to hear the probe run")
                     .default_text("every interface")
                     .repeatable()),
      seconds(table.number("--seconds", "S", cli::NumberRange::above_up_to(0, 60), "s")
                  .help("how long each link is probed")
                  .default_value(2)),
      rate_factor(table.number("--rate-factor", "X", cli::NumberRange::above_up_to(0, 100), "")
                      .help("the probes' rate over each edge's planned rate")
                      .default_value(2)),
      max_latency(
          table.number("--max-latency-ms", "MS", cli::NumberRange::above_up_to(0, 60000), "ms")
              .help("a link whose latency p99 is above this fails")
              .default_value(100)),
      min_free_mb(table.integer("--min-free-mb", "MB", {0, 100000000})
                      .help("free disk a host needs where its components write")
                      .default_value(1024)),
      json(table.flag("--json").help("one JSON object a check: check, subject, ok, detail")) {}

std::vector<const cli::OptionTable*> CommandLine::commands() const {
  return {&validate.table,  &plan.table,       &dot.table,          &schema.table,
          &run.table,       &status.table,     &components.table,   &selfcheck.table,
          &spy_hosts.table, &spy_topics.table, &spy_echo.table,     &spy_hz.table,
          &spy_bw.table,    &spy_check.table,  &spy_snapshot.table, &spy_record.table,
          &spy_top.table,   &deploy.table,     &preflight.table};
}

std::string manual(const CommandLine& command_line) {
  const auto& program = command_line.program.table;
  std::string page = "NAME\n    ptgraph - " + program.info().summary + "\n\n";
  page += "SYNOPSIS\n    ptgraph --version\n    ptgraph --help\n";
  for (const auto* command : command_line.commands()) page += command->synopsis(4, cli::kPageWidth);
  page += "\nDESCRIPTION\n" + cli::indented(program.info().description, 4) + "\nCOMMANDS\n";
  for (const auto* command : command_line.commands())
    page += cli::command_entry(*command, 4) + "\n";
  page += "OPTIONS\n" + program.options_text(4, cli::kPageWidth) +
          "    Every command takes --help too: `ptgraph run --help` prints the page of run.\n\n";
  page += "EXIT STATUS\n" + cli::exit_status_text(cli::exit_status::ptgraph::kManual, 4);
  page += "\nENVIRONMENT\n" + cli::indented(kEnvironment, 4);
  page +=
      "\nSEE ALSO\n    ptsim(1), pteval(1), ptfloor(1); the README.md of the repository, installed "
      "as\n    /usr/share/doc/ptgraph/README.md\n";
  return page;
}

std::string command_page(const cli::OptionTable& table) {
  return cli::command_page(table, cli::exit_status::ptgraph::kManual,
                           "ptgraph --help: every command; README.md, ../shared/DESIGN.md");
}

}  // namespace ptg::tools
