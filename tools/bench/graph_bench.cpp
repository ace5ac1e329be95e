// ptg_bench_graph: time to load, validate and plan a large graph (200 components on 51 hosts:
// 50 camera hosts with a camera, a detector, a tag detector and a ToF propagator... see below),
// against yaml-cpp parsing the same text alone, in the same run.
//
//   ptg_bench_graph [--components N] [--budget-ms MS]
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <string>

#include "components/api/registry.hpp"
#include "graph/loader/loader.hpp"
#include "graph/plan/planner.hpp"
#include "graph/validate/validator.hpp"
#include "tools/bench/harness.hpp"

namespace {

// N/4 camera hosts, each with an RGB-D camera, a people detector, a ToF camera and its
// propagator; the master tracks and fuses. About N components in all.
std::string make_graph(int components) {
  const int hosts = std::max(1, components / 4);
  std::string y = "graph: bench\nhosts: [master";
  for (int i = 1; i <= hosts; ++i) y += ", client" + std::to_string(i);
  y += "]\nlan: { budget_mbps: 1000 }\nreplicate:\n  - count: " + std::to_string(hosts) +
       "\n    components:\n"
       "      kinect{i}:\n        type: sim.rgbd\n        host: client{i}\n"
       "        params: { scenario: s.yaml, camera: \"kinect{i}\" }\n"
       "        outputs:\n          cloud: kinect{i}/points\n"
       "      people{i}:\n        type: detector.ground_based\n        host: client{i}\n"
       "        inputs:\n          cloud: kinect{i}/points\n"
       "        outputs: { detections: detections }\n"
       "      tof{i}:\n        type: sim.tof\n        host: client{i}\n"
       "        params: { scenario: s.yaml, camera: \"tof{i}\" }\n"
       "        outputs:\n          frame: tof{i}/frame\n"
       "      propagator{i}:\n        type: tof.propagator\n        host: client{i}\n"
       "        inputs:\n          frame: tof{i}/frame\n          ground_truth: humans\n"
       "        outputs:\n          segmentation: { topic: \"tof{i}/humans\", external: true }\n"
       "components:\n"
       "  tracker: { type: tracker.people, host: master, inputs: { detections: detections },\n"
       "             outputs: { tracks: { topic: tracks, external: true } } }\n"
       "  truth: { type: sim.truth, host: master, params: { scenario: s.yaml, rate_hz: 10, "
       "max_people: 2 },\n"
       "           outputs: { human_clouds: humans } }\n";
  return y;
}

}  // namespace

int main(int argc, char** argv) {
  int components = 200;
  std::chrono::milliseconds budget(1000);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--components" && i + 1 < argc) {
      components = std::stoi(argv[++i]);
    } else if (arg == "--budget-ms" && i + 1 < argc) {
      budget = std::chrono::milliseconds(std::stol(argv[++i]));
    } else {
      std::cerr << "usage: ptg_bench_graph [--components N] [--budget-ms MS]\n";
      return arg == "--help" ? 0 : 1;
    }
  }
  const std::string text = make_graph(components);
  const auto& registry = ptg::component::builtin_registry();
  {
    ptg::files::Diagnostics d;
    const auto doc = ptg::graph::load_graph_text(text, "bench.yaml", d);
    const auto g = ptg::graph::validate(doc, registry, d);
    const auto plan = ptg::graph::make_plan(g, d);
    std::cout << "ptg_bench_graph: " << g.components.size() << " components on " << g.hosts.size()
              << " hosts, " << g.topics.size() << " topics, " << text.size() << " bytes of YAML; "
              << d.errors() << " errors, " << d.warnings() << " warnings; LAN "
              << plan.lan_mbit_per_second << " Mbit/s\n";
    if (d.has_errors()) {
      std::cerr << d.format();
      return 1;
    }
  }
  ptg::bench::print_table(
      "load + validate + plan, against yaml-cpp parsing the same text",
      {ptg::bench::measure(
           "YAML::Load only (reference)", [&] { ptg::bench::keep(YAML::Load(text)); }, 0, budget),
       ptg::bench::measure(
           "load_graph_text (checks, replicate)",
           [&] {
             ptg::files::Diagnostics d;
             ptg::bench::keep(ptg::graph::load_graph_text(text, "bench.yaml", d));
           },
           0, budget),
       ptg::bench::measure(
           "load + validate + plan (ptgraph validate)",
           [&] {
             ptg::files::Diagnostics d;
             const auto doc = ptg::graph::load_graph_text(text, "bench.yaml", d);
             const auto g = ptg::graph::validate(doc, registry, d);
             ptg::bench::keep(ptg::graph::make_plan(g, d));
           },
           0, budget)});
  return 0;
}
