#include "graph/deploy/ansible.hpp"

#include <algorithm>
#include <filesystem>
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

// What a host's disk must hold for a push: its files, and the package twice (the copy push
// keeps, and what it unpacks), with 16 MiB to spare.
std::uintmax_t need_kb(const HostDeploy& host, const AnsibleSettings& settings) {
  std::uintmax_t bytes = 2 * settings.package_bytes + (std::uintmax_t{16} << 20);
  for (const auto& f : host.files) bytes += f.bytes;
  return (bytes + 1023) / 1024;
}

// The folders a host writes into, absolute on the host: the graph's state folder, and where
// its components write (relative paths are in the release directory, where the unit runs).
std::vector<std::string> write_dirs(const DeployPlan& plan, const HostDeploy& host) {
  std::vector<std::string> dirs = {plan.graph_root()};  // the releases and the unit's log
  for (const auto& w : host.writes) {
    const std::filesystem::path p(w);
    const auto dir =
        (p.is_absolute() ? p : std::filesystem::path(plan.release_dir()) / p).parent_path();
    if (std::find(dirs.begin(), dirs.end(), dir.string()) == dirs.end()) {
      dirs.push_back(dir.string());
    }
  }
  return dirs;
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
  out << "    ptgraph_cli_network: " << yaml_list(settings.network) << "\n";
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
      hosts << "              ptgraph_need_kb: " << need_kb(h, settings) << "\n";
      hosts << "              ptgraph_write_dirs: " << yaml_list(write_dirs(plan, h)) << "\n";
      hosts << "              ptgraph_chrony_conf: " << quote(chrony_conf(plan, h)) << "\n";
    }
    out << "        " << (master ? "ptgraph_master" : "ptgraph_clients") << ":\n";
    const auto text = hosts.str();
    out << "          hosts:" << (text.empty() ? " {}\n" : "\n" + text);
  }
  return out.str();
}

// Imported first by every playbook that changes a host.
constexpr const char* kCheckTasks =
    R"yml(# Before anything changes on any host (the play is any_errors_fatal: one host failing a
# check stops the playbook on every host): each host answers over ssh (facts gathered), its
# inventory address is on one of its interfaces, it has the disk the release needs, and it
# runs the version the plan needs (the package's when none is pushed; up and restart: the
# pushed release too).
- name: "the inventory's address is on one of the host's interfaces"
  ansible.builtin.assert:
    that: ptgraph_address in ansible_all_ipv4_addresses
    fail_msg: >-
      {{ ptgraph_host }}: the inventory gives the address {{ ptgraph_address }}, which is on none
      of its interfaces ({{ ansible_all_ipv4_addresses | join(', ') or 'none found' }})
    quiet: true
- name: the free disk where the releases go
  ansible.builtin.shell: >-
    for d in {{ ptgraph_root | quote }} /var/lib/ptgraph /var/lib; do
    if [ -d "$d" ]; then exec df -Pk "$d"; fi; done
  register: ptgraph_df
  changed_when: false
- name: "enough of it: {{ ptgraph_need_kb }} KiB"
  ansible.builtin.assert:
    that: ptgraph_df.stdout_lines[-1].split()[3] | int >= ptgraph_need_kb | int
    fail_msg: >-
      {{ ptgraph_host }}: {{ ptgraph_df.stdout_lines[-1].split()[3] }} KiB free on
      {{ ptgraph_df.stdout_lines[-1].split()[5] }}, the release needs {{ ptgraph_need_kb }} KiB
    quiet: true
- name: the installed version of ptgraph
  ansible.builtin.command: dpkg-query -W -f=${Version} ptgraph
  register: ptgraph_installed
  changed_when: false
  failed_when: false
- name: "the version the plan runs: {{ ptgraph_version }}"
  when: ptgraph_package | length == 0 or ptgraph_check_release | default(false)
  ansible.builtin.assert:
    that: ptgraph_installed.stdout == ptgraph_version
    fail_msg: >-
      {{ ptgraph_host }} has ptgraph {{ ptgraph_installed.stdout or 'not installed' }}, the plan
      runs {{ ptgraph_version }}: push its package (ptgraph deploy ... --package DEB push)
    quiet: true
- name: the release that runs now
  ansible.builtin.stat: { path: "{{ ptgraph_root }}/current" }
  register: ptgraph_was
- name: "the pushed release: {{ ptgraph_release }}"
  when: ptgraph_check_release | default(false)
  ansible.builtin.assert:
    that: ptgraph_was.stat.lnk_target | default('') == "releases/" + ptgraph_release
    fail_msg: >-
      {{ ptgraph_host }} has {{ ptgraph_was.stat.lnk_target | default('no release') }} as its
      current release, the plan's is releases/{{ ptgraph_release }}: push first
    quiet: true
)yml";

// check.yml, imported by push, up, down, restart and rollout.
std::string check_playbook(const AnsibleSettings& settings) {
  return header(settings, "The checks every other playbook runs first.") +
         R"yml(# By hand: ansible-playbook check.yml [-e ptgraph_check_release=true]
- name: "check every host of graph {{ ptgraph_graph }} before anything changes"
  hosts: ptgraph
  any_errors_fatal: true
  gather_facts: true
  gather_subset: [min, network]
  tasks:
    - ansible.builtin.import_tasks: tasks/check.yml
)yml";
}

// Shared by push.yml and rollout.yml.
constexpr const char* kPushTasks =
    R"yml(# The package (when the host has another version), then the release directory with every file
# the graph uses on this host, then the `current` link; the release that ran is kept as
# `previous`, so that a rollback is one link.
- name: install the package
  when: ptgraph_package | length > 0 and ptgraph_installed.stdout != ptgraph_version
  block:
    - name: its folder
      ansible.builtin.file: { path: /var/cache/ptgraph, state: directory, mode: "0755" }
    - name: copy the package (kept there, so that a rollback can go back to it)
      ansible.builtin.copy:
        src: "{{ ptgraph_package }}"
        dest: "/var/cache/ptgraph/{{ ptgraph_package | basename }}"
        mode: "0644"
    - name: apt-get install ./PACKAGE (its dependencies from the host's apt sources)
      ansible.builtin.command:
        argv: [apt-get, install, -y, -q, --no-install-recommends, --allow-downgrades,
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
- name: keep the release that ran as previous
  when: ptgraph_was.stat.islnk | default(false) and
        ptgraph_was.stat.lnk_target != "releases/" + ptgraph_release
  ansible.builtin.file:
    src: "{{ ptgraph_was.stat.lnk_target }}"
    dest: "{{ ptgraph_root }}/previous"
    state: link
    force: true
- name: link this release as current
  ansible.builtin.file:
    src: "releases/{{ ptgraph_release }}"
    dest: "{{ ptgraph_root }}/current"
    state: link
    force: true
# The rig's time: chrony, the master serving the clients (or every host following the
# inventory's ntp server), as ptgraph_chrony_conf says for this host.
- name: is chrony installed
  ansible.builtin.stat: { path: /usr/sbin/chronyd }
  register: ptgraph_chronyd
- name: chrony is not installed
  when: not ptgraph_chronyd.stat.exists
  ansible.builtin.debug:
    msg: >-
      {{ ptgraph_host }}: chrony is not installed (apt-get install chrony): its clock is not
      kept with the rig's, and `ptgraph run` warns when it drifts
- name: chrony for the rig
  when: ptgraph_chronyd.stat.exists
  block:
    - name: /etc/chrony/conf.d/ptgraph.conf
      ansible.builtin.copy:
        dest: /etc/chrony/conf.d/ptgraph.conf
        content: "{{ ptgraph_chrony_conf }}"
        mode: "0644"
      register: ptgraph_chrony_written
    - name: chrony.service restarted on it
      when: ansible_service_mgr == "systemd" and ptgraph_chrony_written.changed
      ansible.builtin.systemd: { name: chrony.service, state: restarted, enabled: true }
    # Where systemd is not PID 1 (a container, the tests' machines) the clock belongs to the
    # machine's host: chronyd runs under daemon(1) with -x, serving and measuring time without
    # setting the clock.
    - name: where systemd is not PID 1
      when: ansible_service_mgr != "systemd"
      ansible.builtin.include_tasks: supervise.yml
      vars:
        supervised_name: chronyd
        supervised_state: "{{ 'restarted' if ptgraph_chrony_written.changed else 'started' }}"
        supervised_start: [--respawn, --, /usr/sbin/chronyd, -d, -x]
)yml";

// Shared by up.yml, down.yml, restart.yml and rollout.yml: ptgraph_state is started, stopped
// or restarted; ptgraph_target the host (this one when not set: a rollback acts on others).
constexpr const char* kServiceTasks =
    R"yml(# The service of graph {{ ptgraph_graph }} on a host: ptgraph@GRAPH.service where systemd is
# PID 1, else the same command under daemon(1), which restarts it when it dies.
- name: "ptgraph@{{ ptgraph_graph }} {{ ptgraph_state }} on {{ ptgraph_on }}"
  vars:
    ptgraph_on: "{{ ptgraph_target | default(inventory_hostname) }}"
  delegate_to: "{{ ptgraph_on }}"
  block:
    - name: systemd
      when: hostvars[ptgraph_on].ansible_service_mgr == "systemd"
      ansible.builtin.systemd:
        name: "ptgraph@{{ ptgraph_graph }}.service"
        state: "{{ ptgraph_state }}"
        enabled: "{{ ptgraph_state != 'stopped' }}"
        daemon_reload: true
    - name: where systemd is not PID 1
      when: hostvars[ptgraph_on].ansible_service_mgr != "systemd"
      ansible.builtin.include_tasks:
        file: supervise.yml
        apply: { delegate_to: "{{ ptgraph_on }}" }
      vars:
        supervised_name: "ptgraph.{{ ptgraph_graph }}"
        supervised_state: "{{ ptgraph_state }}"
        supervised_start: "{{ ['--respawn', '--acceptable=10', '--attempts=5', '--delay=10',
                               '--user=ptgraph:ptgraph', '--chdir=' + ptgraph_root + '/current',
                               '--output=' + ptgraph_root + '/ptgraph.log', '--',
                               '/usr/bin/ptgraph', 'run', ptgraph_graph_file, '--host',
                               hostvars[ptgraph_on].ptgraph_host, '--inventory', 'inventory.yaml',
                               '--no-table'] }}"
)yml";

// A program kept running by daemon(1), where systemd is not PID 1: the ptgraph service and
// chronyd.
constexpr const char* kSuperviseTasks =
    R"yml(# {{ supervised_name }} under daemon(1), which restarts it when it dies: supervised_state is
# started, stopped or restarted; supervised_start daemon's options and the command (after its
# --name and --pidfiles). daemon runs as its client's user: ptgraph owns the pid files' folder.
- name: daemon(1)'s pid files' folder
  ansible.builtin.file:
    { path: /run/ptgraph, state: directory, owner: ptgraph, group: ptgraph, mode: "0755" }
- name: "is {{ supervised_name }} running under daemon(1)"
  ansible.builtin.command:
    argv: [daemon, "--name={{ supervised_name }}", --pidfiles=/run/ptgraph, --running]
  register: supervised_running
  changed_when: false
  failed_when: false
- name: "stop {{ supervised_name }}"
  when: supervised_running.rc == 0 and supervised_state in ["stopped", "restarted"]
  ansible.builtin.command:
    argv: [daemon, "--name={{ supervised_name }}", --pidfiles=/run/ptgraph, --stop]
- name: "wait until {{ supervised_name }} has stopped"
  when: supervised_running.rc == 0 and supervised_state in ["stopped", "restarted"]
  ansible.builtin.command:
    argv: [daemon, "--name={{ supervised_name }}", --pidfiles=/run/ptgraph, --running]
  register: supervised_still
  until: supervised_still.rc != 0
  retries: 30
  delay: 0.5
  changed_when: false
  failed_when: false
- name: "start {{ supervised_name }}"
  when: supervised_state == "restarted" or
        (supervised_state == "started" and supervised_running.rc != 0)
  ansible.builtin.command:
    argv: "{{ ['daemon', '--name=' + supervised_name, '--pidfiles=/run/ptgraph']
              + supervised_start }}"
)yml";

// A rollout's rescue, for each host it already changed (ptgraph_target): the package and the
// release that host had before, and its service restarted on them (stopped when it had none).
constexpr const char* kRollbackTasks =
    R"yml(# {{ ptgraph_target }} back on what it ran before the rollout (recorded by the checks).
- name: "{{ ptgraph_target }} back on what it ran"
  vars:
    ptgraph_had: "{{ hostvars[ptgraph_target].ptgraph_installed.stdout }}"
    ptgraph_had_release: "{{ hostvars[ptgraph_target].ptgraph_was.stat.lnk_target | default('') }}"
  delegate_to: "{{ ptgraph_target }}"
  block:
    - name: the package it had (the copy push kept in /var/cache/ptgraph)
      when: ptgraph_had | length > 0 and ptgraph_had != ptgraph_version
      ansible.builtin.shell: >-
        apt-get install -y -q --no-install-recommends --allow-downgrades
        /var/cache/ptgraph/ptgraph_{{ ptgraph_had | quote }}_*.deb
      environment: { DEBIAN_FRONTEND: noninteractive }
    - name: the release it had as current
      when: ptgraph_had_release | length > 0
      ansible.builtin.file:
        src: "{{ ptgraph_had_release }}"
        dest: "{{ ptgraph_root }}/current"
        state: link
        force: true
    - name: no release, as before
      when: ptgraph_had_release | length == 0
      ansible.builtin.file: { path: "{{ ptgraph_root }}/current", state: absent }
- ansible.builtin.include_tasks: service.yml
  vars:
    ptgraph_state: "{{ 'restarted' if ptgraph_had_release | length > 0 else 'stopped' }}"
    ptgraph_had_release: "{{ hostvars[ptgraph_target].ptgraph_was.stat.lnk_target | default('') }}"
)yml";

// `verb` the graph {{ ptgraph_graph }} on each host (of --limit), after the checks.
std::string service_playbook(const AnsibleSettings& settings, const std::string& state,
                             const std::string& verb, const std::string& file, bool needs_release) {
  const std::string what = verb + " {{ ptgraph_graph }} on every host";
  return header(settings, verb + " on every host (or --limit HOST).") +
         "# By hand: ansible-playbook " + file + " [--limit HOST]\n" +
         "- ansible.builtin.import_playbook: check.yml\n" +
         (needs_release ? "  vars: { ptgraph_check_release: true }\n" : "") +
         "- name: " + quote(what) +
         "\n  hosts: ptgraph\n  gather_facts: false\n  vars: { ptgraph_state: " + state +
         " }\n  tasks:\n    - ansible.builtin.import_tasks: tasks/service.yml\n";
}

constexpr const char* kPushPlaybook =
    R"yml(# By hand: ansible-playbook push.yml [--limit HOST]
- ansible.builtin.import_playbook: check.yml
- name: "push release {{ ptgraph_release }} of graph {{ ptgraph_graph }}"
  hosts: ptgraph
  gather_facts: false
  any_errors_fatal: true
  tasks:
    - ansible.builtin.import_tasks: tasks/push.yml
)yml";

constexpr const char* kRolloutPlaybook =
    R"yml(# One host at a time, the master first: push, restart, and wait until the rig is healthy
# again with this host on the new release (`ptgraph spy check --allow-mixed` on this machine:
# every host up, every component running; hosts not rolled yet may run the old release)
# before the next. When a host is not healthy within ptgraph_healthy_within_s, it and every
# host before it go back to the package and release they ran, are restarted on them, and the
# rollout stops: the hosts after it were never touched.
# By hand: ansible-playbook rollout.yml
- ansible.builtin.import_playbook: check.yml
- name: "roll out release {{ ptgraph_release }} of graph {{ ptgraph_graph }}"
  hosts: ptgraph_master:ptgraph_clients
  serial: 1
  max_fail_percentage: 0
  gather_facts: false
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
            argv: "{{ [ptgraph_cli, 'spy', 'check', ptgraph_base + '/' + ptgraph_graph_file,
                   '--inventory', ptgraph_inventory_file, '--wait', '2', '--allow-mixed']
                   + ptgraph_cli_network }}"
          register: ptgraph_check
          until: ptgraph_check.rc == 0
          retries: "{{ (ptgraph_healthy_within_s | int / 3) | round(0, 'ceil') | int }}"
          delay: 1
          changed_when: false
      rescue:
        - name: every host this rollout changed, back on what it ran, this one first
          ansible.builtin.include_tasks: tasks/rollback.yml
          loop: "{{ (ansible_play_hosts_all[:ansible_play_hosts_all.index(inventory_hostname)]
                    + [inventory_hostname]) | reverse | list }}"
          loop_control: { loop_var: ptgraph_target }
        - name: stop the rollout
          ansible.builtin.fail:
            msg: >-
              {{ ptgraph_host }} was not healthy on release {{ ptgraph_release }}
              ({{ ptgraph_check.stdout_lines | default(['its push or restart failed']) | last }});
              it and the hosts before it run what they ran before
)yml";

constexpr const char* kLogsPlaybook =
    R"yml(# Writes logs/HOST.log beside the playbooks: the last ptgraph_lines lines of the host's
# journal for the unit, or of daemon(1)'s log file.
# By hand: ansible-playbook logs.yml --limit HOST [-e ptgraph_lines=N]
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
    - name: the folder logs/
      delegate_to: localhost
      become: false
      run_once: true
      ansible.builtin.file: { path: "{{ playbook_dir }}/logs", state: directory, mode: "0755" }
    - name: logs/HOST.log
      delegate_to: localhost
      become: false
      ansible.builtin.copy:
        dest: "{{ playbook_dir }}/logs/{{ inventory_hostname }}.log"
        content: "{{ ((ptgraph_log_journal.stdout_lines | default([])) +
                      (ptgraph_log_file.stdout_lines | default([]))) | join('\n') }}\n"
        mode: "0644"
)yml";

// ptgraph preflight writes preflight/probe.yaml first and gives ptgraph_probe_duration_s.
constexpr const char* kPreflightPlaybook =
    R"yml(# The facts `ptgraph preflight` checks, from every host that answers, into preflight/HOST.json
# beside this file; then the probe graph preflight/probe.yaml, run on every host at once, its
# readers' reports into preflight/HOST.probe.json. Changes nothing on a host but the folder
# /tmp/ptgraph-preflight.
# By hand: ptgraph preflight GRAPH --inventory FILE (it writes the probe graph, runs this and
# reads the results)
- name: "the facts of every host of graph {{ ptgraph_graph }}"
  hosts: ptgraph
  gather_facts: true
  gather_subset: [min, network]
  tasks:
    - name: the installed version
      ansible.builtin.command: dpkg-query -W -f=${Version} ptgraph
      register: pf_version
      changed_when: false
      failed_when: false
    - name: the current release
      ansible.builtin.stat: { path: "{{ ptgraph_root }}/current" }
      register: pf_current
    - name: chrony's state
      ansible.builtin.command: chronyc -n tracking
      register: pf_chrony
      changed_when: false
      failed_when: false
    - name: the free disk where its components write
      ansible.builtin.shell: >-
        d={{ item | quote }}; while [ ! -d "$d" ]; do d=$(dirname "$d"); done;
        df -Pk "$d" | tail -1
      loop: "{{ ptgraph_write_dirs }}"
      register: pf_df
      changed_when: false
    - name: the folder and its free KiB, each
      ansible.builtin.set_fact:
        pf_disks: "{{ pf_disks | default([]) +
                      [{'dir': item.item, 'free_kb': item.stdout.split()[3] | int}] }}"
      loop: "{{ pf_df.results | default([]) }}"
    - name: preflight/HOST.json
      delegate_to: localhost
      become: false
      ansible.builtin.copy:
        dest: "{{ playbook_dir }}/preflight/{{ inventory_hostname }}.json"
        mode: "0644"
        content: "{{ {'machine': ansible_hostname,
                      'addresses': ansible_all_ipv4_addresses,
                      'version': pf_version.stdout | default(''),
                      'current': pf_current.stat.lnk_target | default(''),
                      'chrony_rc': pf_chrony.rc | default(-1),
                      'chrony': pf_chrony.stdout_lines | default([]),
                      'disks': pf_disks | default([])} | to_json }}"
- name: "the link probes of graph {{ ptgraph_graph }}, on every host at once"
  hosts: ptgraph
  gather_facts: false
  vars: { pf_dir: /tmp/ptgraph-preflight }
  tasks:
    - name: a clean folder
      ansible.builtin.file: { path: "{{ pf_dir }}", state: absent }
    - name: its reports folder
      ansible.builtin.file: { path: "{{ pf_dir }}/reports", state: directory, mode: "0755" }
    - name: the probe graph
      ansible.builtin.copy: { src: "{{ playbook_dir }}/preflight/probe.yaml", dest: "{{ pf_dir }}/" }
    - name: the rig's inventory
      ansible.builtin.copy: { src: "{{ ptgraph_inventory_file }}", dest: "{{ pf_dir }}/inventory.yaml" }
    - name: ptgraph run probe.yaml --host HOST
      ansible.builtin.command:
        argv: [ptgraph, run, probe.yaml, --host, "{{ ptgraph_host }}", --inventory,
               inventory.yaml, --duration, "{{ ptgraph_probe_duration_s }}", --no-table]
        chdir: "{{ pf_dir }}"
      register: pf_probe
      failed_when: false
    - name: the readers' reports
      ansible.builtin.find: { paths: "{{ pf_dir }}/reports", patterns: "*.yaml" }
      register: pf_found
    - name: read them
      ansible.builtin.slurp: { src: "{{ item.path }}" }
      loop: "{{ pf_found.files }}"
      register: pf_reports
    - name: preflight/HOST.probe.json
      delegate_to: localhost
      become: false
      ansible.builtin.copy:
        dest: "{{ playbook_dir }}/preflight/{{ inventory_hostname }}.probe.json"
        mode: "0644"
        content: "{{ {'rc': pf_probe.rc | default(-1),
                      'log': (pf_probe.stderr_lines | default([]))[-30:],
                      'reports': dict(pf_reports.results | map(attribute='item.path')
                                      | map('basename') | map('splitext') | map('first')
                                      | zip(pf_reports.results | map(attribute='content')
                                            | map('b64decode')))} | to_json }}"
)yml";

// Read when ansible-playbook runs in the directory, or with ANSIBLE_CONFIG (ptgraph deploy).
constexpr const char* kAnsibleConfig =
    R"(# Read by ansible-playbook when it runs in this directory (or with ANSIBLE_CONFIG naming it).
[defaults]
inventory = inventory.yml
interpreter_python = auto_silent
forks = 16
retry_files_enabled = false

[ssh_connection]
pipelining = true
)";

}  // namespace

std::vector<std::pair<std::string, std::string>> ansible_files(const DeployPlan& plan,
                                                               const AnsibleSettings& settings) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("ansible.cfg",
                     header(settings, "Ansible's settings for these playbooks.") + kAnsibleConfig);
  files.emplace_back("inventory.yml", inventory_yml(plan, settings));
  files.emplace_back("check.yml", check_playbook(settings));
  files.emplace_back("push.yml",
                     header(settings, "Pushes the package and the graph's files.") + kPushPlaybook);
  files.emplace_back("up.yml",
                     service_playbook(settings, "started", "start graph", "up.yml", true));
  files.emplace_back("down.yml",
                     service_playbook(settings, "stopped", "stop graph", "down.yml", false));
  files.emplace_back("restart.yml",
                     service_playbook(settings, "restarted", "restart graph", "restart.yml", true));
  files.emplace_back("rollout.yml", header(settings, "Rolls a release out, one host at a time.") +
                                        kRolloutPlaybook);
  files.emplace_back("logs.yml",
                     header(settings, "Fetches a host's log of the graph.") + kLogsPlaybook);
  files.emplace_back(
      "preflight.yml",
      header(settings, "What ptgraph preflight runs on every host.") + kPreflightPlaybook);
  files.emplace_back("tasks/check.yml", header(settings, "Tasks of check.yml.") + kCheckTasks);
  files.emplace_back("tasks/push.yml",
                     header(settings, "Tasks of push.yml and rollout.yml.") + kPushTasks);
  files.emplace_back("tasks/service.yml",
                     header(settings, "Tasks of up, down, restart and rollout.") + kServiceTasks);
  files.emplace_back("tasks/supervise.yml",
                     header(settings, "Tasks of service.yml and push.yml.") + kSuperviseTasks);
  files.emplace_back("tasks/rollback.yml",
                     header(settings, "Tasks of a failed rollout.") + kRollbackTasks);
  return files;
}

}  // namespace ptg::deploy
