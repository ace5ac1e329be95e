#include "graph/deploy/ansible.hpp"

#include <sstream>

#include "graph/model/json.hpp"

namespace ptg::deploy {

namespace {

using graph::json::quote;

// JSON strings and lists are YAML flow scalars and sequences: the values need no other quoting.
std::string yaml_list(const std::vector<std::string>& items) {
  return graph::json::list(items);
}

std::string header(const AnsibleSettings& settings, const std::string& what) {
  return "# " + what + "\n# Written by `" + settings.command +
         "`; deploy writes it again each time it runs.\n";
}

std::string inventory_yml(const DeployPlan& plan, const AnsibleSettings& settings) {
  std::ostringstream out;
  out << header(settings, "The hosts of graph " + plan.graph +
                              " and every value of its deployment; the playbooks hold none.");
  out << "all:\n  vars:\n";
  out << "    ptgraph_graph: " << quote(plan.graph) << "\n";
  out << "    ptgraph_graph_file: " << quote(plan.graph_file) << "\n";
  out << "    ptgraph_version: " << quote(plan.version) << "\n";
  out << "    ptgraph_release: " << quote(plan.release) << "\n";
  out << "    ptgraph_root: " << quote(plan.graph_root()) << "\n";
  out << "    ptgraph_release_dir: " << quote(plan.release_dir()) << "\n";
  out << "    ptgraph_base: " << quote(settings.base) << "\n";
  out << "    ptgraph_inventory_file: " << quote(settings.inventory_file) << "\n";
  out << "    ptgraph_package: " << quote(settings.package) << "\n";
  out << "    ptgraph_cli: " << quote(settings.ptgraph) << "\n";
  out << "    ptgraph_healthy_within_s: " << settings.healthy_within_s << "\n";
  out << "  children:\n    ptgraph:\n      children:\n";
  for (const bool master : {true, false}) {
    std::ostringstream hosts;
    for (const auto& h : plan.hosts) {
      if (h.master != master) continue;
      const auto ssh = parse_ssh_target(h.inventory.ssh);
      std::vector<std::string> files;
      std::vector<std::string> dirs;
      for (const auto& f : h.files) (f.directory ? dirs : files).push_back(f.path);
      hosts << "            " << h.name << ":\n";
      hosts << "              ansible_host: " << quote(ssh.host) << "\n";
      if (!ssh.user.empty()) {
        hosts << "              ansible_user: " << quote(ssh.user) << "\n";
        if (ssh.user != "root") hosts << "              ansible_become: true\n";
      }
      hosts << "              ptgraph_host: " << quote(h.name) << "\n";
      hosts << "              ptgraph_address: " << quote(h.inventory.address) << "\n";
      hosts << "              ptgraph_files: " << yaml_list(files) << "\n";
      hosts << "              ptgraph_dirs: " << yaml_list(dirs) << "\n";
    }
    out << "        " << (master ? "ptgraph_master" : "ptgraph_clients") << ":\n";
    const auto text = hosts.str();
    out << "          hosts:" << (text.empty() ? " {}\n" : "\n" + text);
  }
  return out.str();
}

// Shared by push.yml and rollout.yml.
constexpr const char* kPushTasks =
    R"yml(# The package (when the host has another version), then the release directory with every file
# the graph uses on this host, then the `current` link; the release that ran is kept as
# `previous`, so that a rollback is one link.
- name: the installed version of ptgraph
  ansible.builtin.command: dpkg-query -W -f=${Version} ptgraph
  register: ptgraph_installed
  changed_when: false
  failed_when: false
- name: install the package
  when: ptgraph_package | length > 0 and ptgraph_installed.stdout != ptgraph_version
  block:
    - name: its folder
      ansible.builtin.file: { path: /var/cache/ptgraph, state: directory, mode: "0755" }
    - name: copy the package
      ansible.builtin.copy:
        src: "{{ ptgraph_package }}"
        dest: "/var/cache/ptgraph/{{ ptgraph_package | basename }}"
        mode: "0644"
    - name: apt-get install ./PACKAGE (its dependencies from the host's apt sources)
      ansible.builtin.command:
        argv: [apt-get, install, -y, -q, --no-install-recommends,
               "/var/cache/ptgraph/{{ ptgraph_package | basename }}"]
      environment: { DEBIAN_FRONTEND: noninteractive }
- name: the release directory
  ansible.builtin.file:
    path: "{{ ptgraph_release_dir }}"
    state: directory
    owner: ptgraph
    group: ptgraph
    mode: "0750"
- name: its folders
  ansible.builtin.file:
    path: "{{ ptgraph_release_dir }}/{{ item | dirname }}"
    state: directory
    owner: ptgraph
    group: ptgraph
    mode: "0750"
  loop: "{{ ptgraph_files + ptgraph_dirs }}"
- name: the files the graph uses here
  ansible.builtin.copy:
    src: "{{ ptgraph_base }}/{{ item }}"
    dest: "{{ ptgraph_release_dir }}/{{ item }}"
    owner: ptgraph
    group: ptgraph
    mode: "0640"
  loop: "{{ ptgraph_files }}"
- name: the folders components read here
  ansible.builtin.copy:
    src: "{{ ptgraph_base }}/{{ item }}/"
    dest: "{{ ptgraph_release_dir }}/{{ item }}/"
    owner: ptgraph
    group: ptgraph
    mode: "0640"
    directory_mode: "0750"
  loop: "{{ ptgraph_dirs }}"
- name: the rig's inventory
  ansible.builtin.copy:
    src: "{{ ptgraph_inventory_file }}"
    dest: "{{ ptgraph_release_dir }}/inventory.yaml"
    owner: ptgraph
    group: ptgraph
    mode: "0640"
- name: this host's settings for the unit
  ansible.builtin.copy:
    dest: "{{ ptgraph_release_dir }}/host.env"
    content: |
      PTGRAPH_HOST={{ ptgraph_host }}
      PTGRAPH_GRAPH={{ ptgraph_graph_file }}
      PTGRAPH_INVENTORY=inventory.yaml
    owner: ptgraph
    group: ptgraph
    mode: "0640"
- name: the release that runs now
  ansible.builtin.stat: { path: "{{ ptgraph_root }}/current" }
  register: ptgraph_current
- name: keep it as previous
  when: ptgraph_current.stat.islnk is defined and ptgraph_current.stat.islnk and
        ptgraph_current.stat.lnk_target != "releases/" + ptgraph_release
  ansible.builtin.file:
    src: "{{ ptgraph_current.stat.lnk_target }}"
    dest: "{{ ptgraph_root }}/previous"
    state: link
    force: true
- name: link this release as current
  ansible.builtin.file:
    src: "releases/{{ ptgraph_release }}"
    dest: "{{ ptgraph_root }}/current"
    state: link
    force: true
)yml";

// Shared by up.yml, down.yml, restart.yml and rollout.yml: ptgraph_state is started, stopped
// or restarted.
constexpr const char* kServiceTasks =
    R"yml(# The service of graph {{ ptgraph_graph }} on this host: ptgraph@GRAPH.service where systemd
# is PID 1, else the same command under daemon(1), which restarts it when it dies.
- name: "ptgraph@{{ ptgraph_graph }}.service {{ ptgraph_state }}"
  when: ansible_service_mgr == "systemd"
  ansible.builtin.systemd:
    name: "ptgraph@{{ ptgraph_graph }}.service"
    state: "{{ ptgraph_state }}"
    enabled: "{{ ptgraph_state != 'stopped' }}"
    daemon_reload: true
- name: where systemd is not PID 1
  when: ansible_service_mgr != "systemd"
  block:
    - name: is it running under daemon(1)
      ansible.builtin.command:
        argv: [daemon, "--name=ptgraph@{{ ptgraph_graph }}", --pidfiles=/run/ptgraph, --running]
      register: ptgraph_running
      changed_when: false
      failed_when: false
    - name: stop it
      when: ptgraph_running.rc == 0 and ptgraph_state in ["stopped", "restarted"]
      ansible.builtin.command:
        argv: [daemon, "--name=ptgraph@{{ ptgraph_graph }}", --pidfiles=/run/ptgraph, --stop]
    - name: wait until it has stopped
      when: ptgraph_running.rc == 0 and ptgraph_state in ["stopped", "restarted"]
      ansible.builtin.command:
        argv: [daemon, "--name=ptgraph@{{ ptgraph_graph }}", --pidfiles=/run/ptgraph, --running]
      register: ptgraph_still
      until: ptgraph_still.rc != 0
      retries: 30
      delay: 0.5
      changed_when: false
      failed_when: false
    - name: start it (restarted within 10 s when it dies)
      when: ptgraph_state == "restarted" or (ptgraph_state == "started" and ptgraph_running.rc != 0)
      ansible.builtin.command:
        argv: [daemon, "--name=ptgraph@{{ ptgraph_graph }}", --pidfiles=/run/ptgraph,
               --respawn, --acceptable=10, --attempts=5, --delay=10,
               --user=ptgraph.ptgraph, "--chdir={{ ptgraph_root }}/current",
               "--output={{ ptgraph_root }}/ptgraph.log",
               --, /usr/bin/ptgraph, run, "{{ ptgraph_graph_file }}",
               --host, "{{ ptgraph_host }}", --inventory, inventory.yaml, --no-table]
)yml";

// `verb` the graph {{ ptgraph_graph }} on each host (of --limit).
std::string service_playbook(const AnsibleSettings& settings, const std::string& state,
                             const std::string& verb, const std::string& by_hand) {
  const std::string what = verb + " {{ ptgraph_graph }} on every host";
  return header(settings, verb + " on every host (or --limit HOST).") +
         "# By hand: ansible-playbook -i inventory.yml " + by_hand + "\n- name: " + quote(what) +
         "\n  hosts: ptgraph\n  gather_facts: true\n  gather_subset: [min]\n"
         "  vars: { ptgraph_state: " +
         state + " }\n  tasks:\n    - ansible.builtin.import_tasks: tasks/service.yml\n";
}

constexpr const char* kPushPlaybook =
    R"yml(# By hand: ansible-playbook -i inventory.yml push.yml [--limit HOST]
- name: "push release {{ ptgraph_release }} of graph {{ ptgraph_graph }}"
  hosts: ptgraph
  gather_facts: false
  any_errors_fatal: true
  tasks:
    - ansible.builtin.import_tasks: tasks/push.yml
)yml";

constexpr const char* kRolloutPlaybook =
    R"yml(# One host at a time, the master first: push, restart, and wait until the rig is healthy
# again (`ptgraph spy check` on this machine: every host up, every component running) before
# the next. A host that is not healthy within ptgraph_healthy_within_s gets its previous
# release back and is restarted on it, and the rollout stops there: the hosts after it were
# never touched, the ones before it run the new release.
# By hand: ansible-playbook -i inventory.yml rollout.yml
- name: "roll out release {{ ptgraph_release }} of graph {{ ptgraph_graph }}"
  hosts: ptgraph_master:ptgraph_clients
  serial: 1
  max_fail_percentage: 0
  gather_facts: true
  gather_subset: [min]
  tasks:
    - name: push, restart, check
      block:
        - ansible.builtin.import_tasks: tasks/push.yml
        - ansible.builtin.include_tasks: tasks/service.yml
          vars: { ptgraph_state: restarted }
        - name: the rig is healthy with this host on the new release
          delegate_to: localhost
          become: false
          ansible.builtin.command:
            argv: ["{{ ptgraph_cli }}", spy, check, "{{ ptgraph_base }}/{{ ptgraph_graph_file }}",
                   --inventory, "{{ ptgraph_inventory_file }}", --wait, "2"]
          register: ptgraph_check
          until: ptgraph_check.rc == 0
          retries: "{{ (ptgraph_healthy_within_s | int / 3) | round(0, 'ceil') | int }}"
          delay: 1
          changed_when: false
      rescue:
        - name: the previous release
          ansible.builtin.stat: { path: "{{ ptgraph_root }}/previous" }
          register: ptgraph_previous
        - name: link it as current
          when: ptgraph_previous.stat.islnk is defined and ptgraph_previous.stat.islnk
          ansible.builtin.file:
            src: "{{ ptgraph_previous.stat.lnk_target }}"
            dest: "{{ ptgraph_root }}/current"
            state: link
            force: true
        - ansible.builtin.include_tasks: tasks/service.yml
          vars: { ptgraph_state: restarted }
        - name: stop the rollout
          ansible.builtin.fail:
            msg: "{{ ptgraph_host }} was not healthy on release {{ ptgraph_release }}: back on
                  {{ ptgraph_previous.stat.lnk_target | default('nothing (no previous release)') }}"
)yml";

constexpr const char* kLogsPlaybook =
    R"yml(# By hand: ansible-playbook -i inventory.yml logs.yml --limit HOST [-e ptgraph_lines=N]
- name: "the log of graph {{ ptgraph_graph }}"
  hosts: ptgraph
  gather_facts: true
  gather_subset: [min]
  vars: { ptgraph_lines: 100 }
  tasks:
    - name: journald
      when: ansible_service_mgr == "systemd"
      ansible.builtin.command:
        argv: [journalctl, -u, "ptgraph@{{ ptgraph_graph }}.service", -n, "{{ ptgraph_lines }}",
               --no-pager]
      register: ptgraph_log_journal
      changed_when: false
    - name: daemon(1)'s log file
      when: ansible_service_mgr != "systemd"
      ansible.builtin.command:
        argv: [tail, -n, "{{ ptgraph_lines }}", "{{ ptgraph_root }}/ptgraph.log"]
      register: ptgraph_log_file
      changed_when: false
    - name: show it
      ansible.builtin.debug:
        msg: "{{ (ptgraph_log_journal.stdout_lines | default([])) +
                 (ptgraph_log_file.stdout_lines | default([])) }}"
)yml";

}  // namespace

std::vector<std::pair<std::string, std::string>> ansible_files(const DeployPlan& plan,
                                                               const AnsibleSettings& settings) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("inventory.yml", inventory_yml(plan, settings));
  files.emplace_back("push.yml",
                     header(settings, "Pushes the package and the graph's files.") + kPushPlaybook);
  files.emplace_back("up.yml",
                     service_playbook(settings, "started", "start graph", "up.yml [--limit HOST]"));
  files.emplace_back(
      "down.yml", service_playbook(settings, "stopped", "stop graph", "down.yml [--limit HOST]"));
  files.emplace_back("restart.yml", service_playbook(settings, "restarted", "restart graph",
                                                     "restart.yml [--limit HOST]"));
  files.emplace_back("rollout.yml", header(settings, "Rolls a release out, one host at a time.") +
                                        kRolloutPlaybook);
  files.emplace_back("logs.yml",
                     header(settings, "Prints a host's log of the graph.") + kLogsPlaybook);
  files.emplace_back("tasks/push.yml",
                     header(settings, "Tasks of push.yml and rollout.yml.") + kPushTasks);
  files.emplace_back("tasks/service.yml",
                     header(settings, "Tasks of up, down, restart and rollout.") + kServiceTasks);
  return files;
}

}  // namespace ptg::deploy
