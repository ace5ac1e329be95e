#!/usr/bin/env bash
# `ptgraph deploy` over ssh onto three machines: network namespaces on one bridge, each with a
# Debian 12 root of its own (an overlay over tools/test_roots.sh's host root) and its own sshd,
# reached by Ansible with a key made for the test. This machine is the operator's: it runs
# deploy, Ansible and `ptgraph spy check` on the bridge's address.
#  - refusals, each stopping before anything changes on any host (no package, no release, no
#    state directory anywhere afterwards): a wrong ssh key, no package on hosts that have none,
#    a full disk, an unreachable host, an inventory address that is not the host's;
#  - push installs the package with apt-get, puts each host's files into its release, and
#    configures chrony: the clients' chronyd follows the master's;
#  - preflight passes on the pushed rig, and fails a capped link's edge and a host powered off;
#  - up starts the graph (the machines' PID 1 is sshd, not systemd: the playbook takes the
#    daemon(1) path, and the unit itself is verified by package_test), the rig is healthy;
#    up again changes nothing; a SIGKILLed host process is restarted by daemon(1);
#  - logs prints a host's log; restart HOST restarts that host only; status as ptgraph status;
#  - up refuses a version the hosts do not have;
#  - a rollout whose release breaks client1 sends client1 and the master back to the package
#    and release they ran and never touches client2; a good rollout upgrades every host;
#  - down stops every host.
# Each step's seconds are printed.
#
#   deploy_ssh_test.sh PTGRAPH SOURCE_DIR BUILD_DIR
#
# Exits 77 (skipped, with the reason) when not root or without a tool it needs.
set -euo pipefail
TEST_NAME=deploy_ssh_test
# shellcheck source=rig_machines.sh
source "$(dirname "$0")/rig_machines.sh"

expect plan 0 "release" plan
release=$(deploy plan --json | sed -n 's/.*"release": "\([^"]*\)".*/\1/p' | head -1)
say "release $release"

# ---- Refusals: each stops before anything changes on any host.
ssh-keygen -q -t ed25519 -N '' -f "$work/other_key"
ANSIBLE_PRIVATE_KEY_FILE=$work/other_key expect wrong_key 3 "Permission denied" --package "$deb" push
say "its report: $(grep -o 'master.: UNREACHABLE.*Permission denied[^.]*' "$work/wrong_key.log" | head -1)"
check "a wrong ssh key: every host unreachable, nothing changed" all_untouched
expect no_package 3 "has ptgraph not installed, the plan runs $version" push
check "no --package where none is installed: refused, nothing changed" all_untouched
lan_in 2 mkdir -p /var/lib/ptgraph
lan_in 2 mount -t tmpfs -o size=64k full /var/lib/ptgraph
expect full_disk 3 "client2: .* KiB free on /var/lib/ptgraph, the release needs" --package "$deb" push
lan_in 2 umount /var/lib/ptgraph
lan_in 2 rmdir /var/lib/ptgraph
say "its report: $(grep -o 'client2: [0-9]* KiB free[^"]*' "$work/full_disk.log" | head -1)"
check "a full disk on client2: refused, nothing changed" all_untouched
lan_halt 1
expect unreachable 3 "client1.*UNREACHABLE" --package "$deb" push
check "client1 powered off: refused, nothing changed on master and client2" \
  eval 'untouched 0 && untouched 2'
lan_boot 1 || fail "machine 1 does not boot again"
write_inventory 10.234.0.99
expect wrong_address 3 "the inventory gives the address 10.234.0.99, which is on none of its interfaces" \
  --package "$deb" push
write_inventory
check "an inventory address that is not the host's: refused, nothing changed" all_untouched

# ---- push, up.
expect push 0 "failed=0" --package "$deb" push
for i in 0 1 2; do
  check "${names[i]}: package $version installed" [ "$(installed_of "$i")" = "$version" ]
  check "${names[i]}: current is releases/$release" [ "$(current_of "$i")" = "releases/$release" ]
  check "${names[i]}: its graph, calibration, inventory and host.env, owned by ptgraph" \
    lan_in "$i" sh -c "cd /var/lib/ptgraph/demo/current &&
      [ \"\$(stat -c %U:%a configs/graphs/demo.yaml)\" = ptgraph:640 ] &&
      test -f configs/calibration/doorway.yaml && test -f inventory.yaml &&
      grep -qx PTGRAPH_HOST=${names[i]} host.env"
done
check "the scenario on the clients only, the zones on the master only" \
  bash -c "! [ -e '${LAN_ROOT[0]}/var/lib/ptgraph/demo/current/configs/scenarios/doorway.yaml' ] &&
           [ -f '${LAN_ROOT[1]}/var/lib/ptgraph/demo/current/configs/scenarios/doorway.yaml' ] &&
           [ -f '${LAN_ROOT[0]}/var/lib/ptgraph/demo/current/configs/zones/doorway.yaml' ] &&
           ! [ -e '${LAN_ROOT[2]}/var/lib/ptgraph/demo/current/configs/zones/doorway.yaml' ]"
# The rig's time: the master's chronyd serves the clients, theirs follow it (with -x: the
# machines share this machine's clock, so chronyd measures and never sets it).
check "the master's chrony configuration serves the clients" \
  lan_in 0 grep -qx "allow ${LAN_ADDR[1]}" /etc/chrony/conf.d/ptgraph.conf
for i in 1 2; do
  start=$SECONDS
  until lan_in "$i" chronyc -n tracking 2>/dev/null | grep -q "^Reference ID *: [0-9A-F]* (${LAN_ADDR[0]})"; do
    if [ $((SECONDS - start)) -ge 60 ]; then
      lan_in "$i" chronyc -n sources >&2 || true
      fail "${names[i]}'s chronyd does not follow the master"
    fi
    sleep 1
  done
  say "${names[i]}'s chronyd follows the master after $((SECONDS - start)) s ($(lan_in "$i" chronyc -n tracking | sed -n 's/^System time *: //p'))"
done
# ---- preflight: every check passes on the pushed rig; with client1's link capped at 300
# kbit/s and client2 powered off, client1's edge fails and client2 does not answer.
preflight() { "$ptgraph" preflight "$graph" --inventory inventory.yaml --interface "$LAN_SELF" "$@"; }
rc=0
start=$SECONDS
preflight >"$work/preflight.log" 2>"$work/preflight.err" || rc=$?
check "preflight passes (exit $rc in $((SECONDS - start)) s): $(tail -1 "$work/preflight.log")" [ "$rc" -eq 0 ]
sed -n 's/^\(link\|clock\|disk\) /deploy_ssh_test:   &/p' "$work/preflight.log"
ip netns exec "${LAN_NS[1]}" tc qdisc add dev eth0 root tbf rate 300kbit burst 16kbit latency 50ms
lan_halt 2
rc=0
preflight >"$work/preflight_faults.log" 2>"$work/preflight_faults.err" || rc=$?
ip netns exec "${LAN_NS[1]}" tc qdisc del dev eth0 root
lan_boot 2 || fail "machine 2 does not boot again"
check "preflight fails (exit $rc) client1's capped edge and names client2 as not answering" \
  eval '[ "$rc" -eq 3 ] && grep -q "^link .*client1 -> master *FAIL" "$work/preflight_faults.log" &&
        grep -q "^ssh  *client2 *FAIL .*no answer" "$work/preflight_faults.log"'
sed -n 's/^.* FAIL .*/deploy_ssh_test:   &/p' "$work/preflight_faults.log"
# Booted again, client2 runs no chronyd: push starts it again (and changes nothing else).
expect push_again 0 "failed=0" --package "$deb" push

say "the machines' PID 1 is $(lan_in 0 cat /proc/1/comm), not systemd: up takes the daemon(1) path"

expect up 0 "failed=0" up
wait_check 0 30 "healthy after up"
declare -a pid
for i in 0 1 2; do
  pid[i]=$(host_pid "$i")
  check "${names[i]}: ptgraph run --host ${names[i]} runs as user ptgraph (pid ${pid[i]})" \
    eval "[ -n '${pid[i]}' ] && lan_in $i ps -o args= -p '${pid[i]}' | grep -q -- '--host ${names[i]}'"
done
expect up_again 0 "failed=0" up
check "up again restarts nothing" \
  eval '[ "$(host_pid 0) $(host_pid 1) $(host_pid 2)" = "${pid[0]} ${pid[1]} ${pid[2]}" ]'
expect status 0 "client2" status

# ---- daemon(1) restarts a killed host process.
sleep 11 # past daemon's --acceptable=10: a death after that is restarted at once
lan_in 1 kill -KILL "${pid[1]}"
start=$SECONDS
while [ -z "$(host_pid 1)" ] || [ "$(host_pid 1)" = "${pid[1]}" ]; do
  [ $((SECONDS - start)) -lt 20 ] || fail "client1 was not restarted after SIGKILL"
  sleep 0.2
done
say "client1 restarted by daemon(1) $((SECONDS - start)) s after SIGKILL (pid $(host_pid 1))"
wait_check 0 30 "healthy after client1's restart"

expect logs 0 "client1: started" logs client1
before0=$(host_pid 0)
before2=$(host_pid 2)
expect restart 0 "failed=0" restart client2
check "restart client2 restarts client2 only" \
  eval '[ "$(host_pid 0)" = "$before0" ] && [ -n "$(host_pid 2)" ] && [ "$(host_pid 2)" != "$before2" ]'
wait_check 0 30 "healthy after restart client2"

expect up_unpushed 3 "has ptgraph $version, the plan runs $version2" --package "$deb2" up

# ---- A rollout that breaks client1: the master and client1 go back, client2 is not touched.
cp configs/scenarios/doorway.yaml "$work/doorway.yaml"
printf 'people: [ { id: 1, path: nonsense } ]\n' >configs/scenarios/doorway.yaml
broken=$(deploy --package "$deb2" plan --json | sed -n 's/.*"release": "\([^"]*\)".*/\1/p' | head -1)
expect rollout_broken 3 "client1 was not healthy on release $broken" \
  --package "$deb2" --healthy-within 15 rollout
say "its report: $(grep -o 'client1 was not healthy[^"]*' "$work/rollout_broken.log" | head -1)"
for i in 0 1 2; do
  check "${names[i]}: back on package $version and releases/$release" \
    eval '[ "$(installed_of $i)" = "$version" ] && [ "$(current_of $i)" = "releases/$release" ]'
done
check "client2 was never touched: no release $broken there" \
  bash -c "! [ -e '${LAN_ROOT[2]}/var/lib/ptgraph/demo/releases/$broken' ] &&
           [ -e '${LAN_ROOT[0]}/var/lib/ptgraph/demo/releases/$broken' ]"
wait_check 0 30 "healthy after the failed rollout"

# ---- A good rollout.
cp "$work/doorway.yaml" configs/scenarios/doorway.yaml
good=$(deploy --package "$deb2" plan --json | sed -n 's/.*"release": "\([^"]*\)".*/\1/p' | head -1)
expect rollout 0 "failed=0" --package "$deb2" rollout
for i in 0 1 2; do
  check "${names[i]}: on package $version2, releases/$good, previous releases/$release" \
    eval '[ "$(installed_of $i)" = "$version2" ] && [ "$(current_of $i)" = "releases/$good" ] &&
          [ "$(lan_in $i readlink /var/lib/ptgraph/demo/previous)" = "releases/$release" ]'
done
wait_check 0 30 "healthy after the rollout"

expect down 0 "failed=0" --package "$deb2" down
check "down: no ptgraph runs on any host" eval '[ -z "$(host_pid 0)$(host_pid 1)$(host_pid 2)" ]'
wait_check 4 20 "broken: every host down"

[ "$status" -eq 0 ] && say "passed"
exit "$status"
