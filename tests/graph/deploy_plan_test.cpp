// What `ptgraph deploy` puts where: files per host from the contracts' file params, the release
// name, and the errors that stop a deployment before it writes anything.
#include "graph/deploy/deploy_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/deploy/ansible.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A rig laid out as an operator's checkout: the graph under configs/graphs, its include and
// calibration beside it, a zones file, a folder of clouds.
struct Rig {
  testing::TempDir dir{"ptg_deploy_"};
  fs::path base = dir.file("rig");

  Rig() {
    write(base / "configs/graphs/lab.yaml",
          "graph: lab\n"
          "hosts: [master, client1]\n"
          "include: parts.yaml\n"
          "frames: { calibration: ../calibration/lab.yaml }\n"
          "components:\n"
          "  cloud1: { type: source.pcd, host: client1, params: { path: data/clouds },\n"
          "            outputs: { cloud: kinect1/points } }\n"
          "  detector1: { type: detector.ground_based, host: client1,\n"
          "               inputs: { cloud: kinect1/points }, outputs: { detections: "
          "detections } }\n");
    write(base / "configs/graphs/parts.yaml",
          "components:\n"
          "  tracker: { type: tracker.people, host: master,\n"
          "             inputs: { detections: detections }, outputs: { tracks: tracks } }\n"
          "  counter: { type: counter.flow, host: master, params: { zones: "
          "configs/zones/door.yaml },\n"
          "             inputs: { tracks: tracks },\n"
          "             outputs: { events: { topic: flow/events, external: true },\n"
          "                        count: { topic: flow/count, external: true } } }\n");
    write(base / "configs/calibration/lab.yaml",
          "transforms:\n  - { parent: world, child: kinect1_optical, translation: [0, 0, 2], "
          "rotation: [0, 0, 0, 1] }\n");
    write(base / "configs/zones/door.yaml", "zones: {}\n");
    write(base / "data/clouds/frame_1.pcd", std::string(1000, 'x'));
    write(base / "data/clouds/frame_2.pcd", std::string(2000, 'y'));
    write(base / "inventory.yaml",
          "hosts:\n  master: { address: 10.0.0.1, ssh: root@m1 }\n"
          "  client1: { address: 10.0.0.2, ssh: ptg@c1 }\n");
  }

  graph::CheckedGraph check() const {
    return graph::check_graph_file(base / "configs/graphs/lab.yaml", component::builtin_registry());
  }
  deploy::DeployPlan plan(graph::Diagnostics& d, const std::string& inventory_text = "") const {
    if (!inventory_text.empty()) write(base / "inventory.yaml", inventory_text);
    const auto checked = check();
    EXPECT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
    graph::Diagnostics inventory_d;
    const auto inventory = graph::load_inventory_file(base / "inventory.yaml", inventory_d);
    EXPECT_FALSE(inventory_d.has_errors()) << inventory_d.format();
    return deploy::plan_deploy(checked.document, checked.graph, inventory, base / "inventory.yaml",
                               base, "0.1.0+gabc", d);
  }
};

std::vector<std::string> paths(const deploy::HostDeploy& h) {
  std::vector<std::string> out;
  for (const auto& f : h.files) out.push_back(f.path + (f.directory ? "/" : ""));
  return out;
}

TEST(DeployPlan, EveryHostGetsTheGraphAndEachComponentsFilesGoToItsHost) {
  Rig rig;
  graph::Diagnostics d;
  const auto plan = rig.plan(d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  EXPECT_EQ(plan.graph, "lab");
  EXPECT_EQ(plan.graph_file, "configs/graphs/lab.yaml");
  ASSERT_EQ(plan.hosts.size(), 2U);
  EXPECT_EQ(plan.hosts[0].name, "master");
  EXPECT_TRUE(plan.hosts[0].master);
  EXPECT_EQ(paths(plan.hosts[0]),
            (std::vector<std::string>{"configs/graphs/lab.yaml", "configs/graphs/parts.yaml",
                                      "configs/calibration/lab.yaml", "configs/zones/door.yaml"}));
  EXPECT_EQ(paths(plan.hosts[1]),
            (std::vector<std::string>{"configs/graphs/lab.yaml", "configs/graphs/parts.yaml",
                                      "configs/calibration/lab.yaml", "data/clouds/"}));
  EXPECT_EQ(plan.hosts[1].files.back().bytes, 3000U);
  EXPECT_EQ(plan.hosts[1].files.back().why, "cloud1.params.path");
  EXPECT_EQ(plan.hosts[0].components,
            (std::vector<std::string>{"tracker (tracker.people)", "counter (counter.flow)"}));
  // counter.flow writes its event log (default NAME.flow.log) in the release directory.
  EXPECT_TRUE(plan.hosts[0].writes.empty());
  EXPECT_EQ(plan.hosts[1].inventory.ssh, "ptg@c1");
}

TEST(DeployPlan, TheReleaseChangesWithAnyPushedByteAndOnlyThen) {
  Rig rig;
  graph::Diagnostics d;
  const auto first = rig.plan(d);
  const auto again = rig.plan(d);
  EXPECT_EQ(first.release, again.release);
  EXPECT_TRUE(first.release.starts_with("0.1.0+gabc-")) << first.release;
  EXPECT_EQ(first.release.size(), std::string("0.1.0+gabc-").size() + 8);
  write(rig.base / "data/clouds/frame_2.pcd", std::string(2000, 'z'));
  const auto changed_cloud = rig.plan(d);
  EXPECT_NE(changed_cloud.release, first.release);
  write(rig.base / "configs/zones/door.yaml", "zones: { }\n");
  EXPECT_NE(rig.plan(d).release, changed_cloud.release);
  ASSERT_FALSE(d.has_errors()) << d.format();
}

TEST(DeployPlan, AMissingReadFileIsAnErrorAtItsParamsLine) {
  Rig rig;
  fs::remove(rig.base / "configs/zones/door.yaml");
  graph::Diagnostics d;
  rig.plan(d);
  ASSERT_TRUE(d.has_errors());
  const auto text = d.format();
  EXPECT_NE(text.find("parts.yaml:4:"), std::string::npos) << text;
  EXPECT_NE(text.find("components.counter.params.zones"), std::string::npos) << text;
  EXPECT_NE(text.find("'configs/zones/door.yaml' does not exist"), std::string::npos) << text;
}

TEST(DeployPlan, AbsoluteAndEscapingReadPathsAreRefused) {
  Rig rig;
  write(rig.dir.file("outside/door.yaml"), "zones: {}\n");
  auto parts = rig.base / "configs/graphs/parts.yaml";
  {
    std::ifstream in(parts);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto at = text.find("configs/zones/door.yaml");
    text.replace(at, std::string("configs/zones/door.yaml").size(), "../outside/door.yaml");
    write(parts, text);
  }
  graph::Diagnostics d;
  rig.plan(d);
  EXPECT_NE(d.format().find("lies outside"), std::string::npos) << d.format();

  Rig absolute;
  parts = absolute.base / "configs/graphs/parts.yaml";
  std::ifstream in(parts);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("configs/zones/door.yaml");
  text.replace(at, std::string("configs/zones/door.yaml").size(),
               (absolute.base / "configs/zones/door.yaml").string());
  write(parts, text);
  graph::Diagnostics da;
  absolute.plan(da);
  EXPECT_NE(da.format().find("is an absolute path"), std::string::npos) << da.format();
}

TEST(DeployPlan, AHostMissingFromTheInventoryOrWithoutSshIsNamed) {
  Rig rig;
  graph::Diagnostics d;
  rig.plan(d, "hosts:\n  master: { address: 10.0.0.1 }\n  other: { address: 10.0.0.3, ssh: x }\n");
  const auto text = d.format();
  EXPECT_NE(text.find("host 'client1' of graph 'lab' is not in the inventory"), std::string::npos)
      << text;
  EXPECT_NE(text.find("host 'master' has no ssh target"), std::string::npos) << text;
  EXPECT_NE(text.find("inventory.yaml:2:"), std::string::npos) << text;
}

TEST(DeployPlan, SshTargets) {
  EXPECT_EQ(deploy::parse_ssh_target("ptg@client1").user, "ptg");
  EXPECT_EQ(deploy::parse_ssh_target("ptg@client1").host, "client1");
  EXPECT_EQ(deploy::parse_ssh_target("10.0.0.2").user, "");
  EXPECT_EQ(deploy::parse_ssh_target("10.0.0.2").host, "10.0.0.2");
}

TEST(DeployAnsible, TheInventoryHoldsThePlanAndThePlaybooksNone) {
  Rig rig;
  graph::Diagnostics d;
  const auto plan = rig.plan(d);
  deploy::AnsibleSettings settings;
  settings.base = rig.base.string();
  settings.inventory_file = (rig.base / "inventory.yaml").string();
  settings.command = "ptgraph deploy configs/graphs/lab.yaml --inventory inventory.yaml plan";
  const auto files = deploy::ansible_files(plan, settings);
  std::vector<std::string> names;
  names.reserve(files.size());
  for (const auto& [name, text] : files) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{
                       "ansible.cfg", "inventory.yml", "check.yml", "push.yml", "up.yml",
                       "down.yml", "restart.yml", "rollout.yml", "logs.yml", "preflight.yml",
                       "tasks/check.yml", "tasks/push.yml", "tasks/service.yml",
                       "tasks/supervise.yml", "tasks/rollback.yml"}));
  const auto& inventory = files[1].second;
  EXPECT_NE(inventory.find("ptgraph_release: \"" + plan.release + "\""), std::string::npos);
  EXPECT_NE(inventory.find("ansible_host: \"c1\"\n              ansible_user: \"ptg\"\n"
                           "              ansible_become: true"),
            std::string::npos)
      << inventory;
  // root needs no become.
  EXPECT_NE(inventory.find("ansible_host: \"m1\"\n              ansible_user: \"root\"\n"
                           "              ptgraph_host"),
            std::string::npos)
      << inventory;
  EXPECT_NE(inventory.find("ptgraph_dirs: [\"data/clouds\"]"), std::string::npos) << inventory;
  // The disk a push needs: the host's files and twice the package, with 16 MiB to spare.
  std::uintmax_t m1_bytes = 0;
  for (const auto& f : plan.hosts[0].files) m1_bytes += f.bytes;
  settings.package_bytes = 3 << 20;
  const auto with_package = deploy::ansible_files(plan, settings)[1].second;
  EXPECT_NE(with_package.find("ptgraph_need_kb: " +
                              std::to_string((m1_bytes + (22u << 20) + 1023) / 1024) + "\n"),
            std::string::npos)
      << with_package;
  // Every playbook that changes a host runs the checks first.
  for (const auto& [name, text] : files) {
    if (name == "push.yml" || name == "up.yml" || name == "down.yml" || name == "restart.yml" ||
        name == "rollout.yml") {
      EXPECT_NE(text.find("- ansible.builtin.import_playbook: check.yml\n"), std::string::npos)
          << name;
    }
  }
  for (const auto& [name, text] : files) {
    if (name == "inventory.yml") continue;
    EXPECT_EQ(text.find(plan.release), std::string::npos) << name << " holds a value of the plan";
    EXPECT_EQ(text.find("client1"), std::string::npos) << name << " holds a host of the plan";
  }
}

}  // namespace
}  // namespace ptg
