#!/usr/bin/env bash
# Faults on a deployed rig: the demo graph with the simulator's truth and a recorder on the
# master (tracks, truth, flow events), pushed and started with `ptgraph deploy` onto the three
# machines of tests/deploy/rig_machines.sh. One run without faults, then the same run with:
#  - client1's link cut for 10 s (its bridge port down) and healed;
#  - client2's ptgraph killed with SIGKILL, restarted by its supervisor (daemon(1));
#  - client1's link capped at 10 Mbit/s (tc tbf) to the end;
# and then the master restarted (`deploy restart master`) on a rig that runs.
# Asserts: the master logs each loss within 2 s, the other hosts go on, each host comes back by
# itself, the run's MOTA (pteval) stays within 0.05 of the run without faults, and the flow
# events the counter logged are all in the recording. Each figure is printed.
#
#   deploy_faults_test.sh PTGRAPH SOURCE_DIR BUILD_DIR
#
# Exits 77 (skipped, with the reason) when not root or without a tool it needs. The kernel of
# these machines has no sch_netem: the issue's 1% loss with 20 ms delay is not run (said so).
set -euo pipefail
TEST_NAME=deploy_faults_test
RIG_GRAPH=configs/graphs/faults.yaml
RIG_PREPARE() {
  cat >configs/graphs/faults.yaml <<'EOF'
# The demo graph with the truth and a recorder on the master: the fault test's graph.
graph: faults
include: demo.yaml
components:
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/doorway.yaml, rate_hz: 30 }
    outputs: { truth: truth }
  record:
    type: sink.record
    host: master
    params: { file: run.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      tracks: { topic: tracks, depth: 2000 }
      flow_event: { topic: flow/events, depth: 2000 }
EOF
}
# shellcheck source=rig_machines.sh
source "$(dirname "$0")/rig_machines.sh"
pteval=$(dirname "$ptgraph")/../pteval/pteval
[ -x "$pteval" ] || skip "pteval not built next to ptgraph ($pteval)"

run_s=45
master_log=${LAN_ROOT[0]}/var/lib/ptgraph/faults/ptgraph.log
# Seconds of the day of a log line's "HH:MM:SS.mmm" (the machines share this machine's clock).
log_time() { awk -F'[:. ]' '{ printf "%.3f\n", $1 * 3600 + $2 * 60 + $3 + $4 / 1000 }' <<<"$1"; }
now() { date +%H:%M:%S.%3N; }
# Seconds from AT (HH:MM:SS.mmm) to the first line of the master's log after AT with TEXT.
seconds_to() { # AT TEXT LIMIT
  local at start=$SECONDS line
  at=$(log_time "$1")
  while :; do
    line=$(grep "$2" "$master_log" 2>/dev/null | while read -r l; do
      t=$(log_time "$l")
      awk -v t="$t" -v a="$at" 'BEGIN { exit !(t >= a) }' && { echo "$l"; break; }
    done || true)
    if [ -n "$line" ]; then
      awk -v t="$(log_time "$line")" -v a="$at" 'BEGIN { printf "%.2f\n", t - a }'
      return 0
    fi
    [ $((SECONDS - start)) -lt "$3" ] || { echo never; return 0; }
    sleep 0.2
  done
}
mota_of() { # RECORDING [--exclude FROM-TO]: MOTA at 1 m
  "$pteval" tracks "$@" --threshold 1.0 --json "$1.json" >"$1.txt" 2>&1 || true
  grep -o '"mota": *[-0-9.e]*' "$1.json" 2>/dev/null | head -1 | sed 's/.*: *//'
}

expect push 0 "failed=0" --package "$deb" push

# ---- The run without faults.
expect up 0 "failed=0" up
wait_check 0 30 "healthy"
sleep "$run_s"
expect down 0 "failed=0" down
cp "${LAN_ROOT[0]}/var/lib/ptgraph/faults/current/run.mcap" "$work/clean.mcap"
clean_mota=$(mota_of "$work/clean.mcap")
say "the run without faults: MOTA $clean_mota ($run_s s)"

# ---- The same run with faults.
expect up_faults 0 "failed=0" up
wait_check 0 30 "healthy"
started=$SECONDS
sleep 8
cut=$(now)
ip link set "ptv_${LAN_TAG}_1" down
lost1=$(seconds_to "$cut" "master: host client1 lost" 5)
say "client1's link cut at $cut: the master logged it lost after $lost1 s"
check "the master reports client1's loss within 2 s (${lost1} s)" \
  awk -v s="$lost1" 'BEGIN { exit !(s != "never" && s <= 2.0) }'
"$ptgraph" status "$graph" --inventory inventory.yaml --interface "$LAN_SELF" --wait 4 \
  >"$work/status_cut.txt" 2>&1 || true
check "during the cut, the master and client2 run on and are heard: $(grep -c ' up ' "$work/status_cut.txt") hosts up" \
  eval 'grep -q "^master *up" "$work/status_cut.txt" && grep -q "^client2 *up" "$work/status_cut.txt"'
sleep $((18 - (SECONDS - started)))
healed=$(now)
ip link set "ptv_${LAN_TAG}_1" up
back1=$(seconds_to "$healed" "master: host client1 returned" 30)
say "client1's link healed at $healed: back after $back1 s"
check "client1 returns by itself" [ "$back1" != never ]

sleep $((28 - (SECONDS - started)))
killed=$(now)
lan_in 2 pkill -KILL -u ptgraph -f "^ptgraph.faults: /usr/bin/ptgraph run"
# daemon(1) restarts it at once: the master may see the new process before it would call the
# old one lost; either line reports the death.
lost2=$(seconds_to "$killed" "master: host client2 \(lost\|restarted\)" 5)
back2=$(seconds_to "$killed" "master: host client2 restarted" 30)
say "client2 killed at $killed: reported after $lost2 s, restarted by daemon(1) and back after $back2 s"
check "the master reports client2's death within 2 s (${lost2} s)" \
  awk -v s="$lost2" 'BEGIN { exit !(s != "never" && s <= 2.0) }'
check "client2 comes back by itself" [ "$back2" != never ]

sleep $((35 - (SECONDS - started)))
ip netns exec "${LAN_NS[1]}" tc qdisc add dev eth0 root tbf rate 10mbit burst 64kbit latency 50ms
say "client1's link capped at 10 Mbit/s from $(now)"
sleep $((run_s - (SECONDS - started)))
ip netns exec "${LAN_NS[1]}" tc -s qdisc show dev eth0 | sed -n 's/^ *Sent /  client1 under the cap: sent /p'
expect down_faults 0 "failed=0" down
ip netns exec "${LAN_NS[1]}" tc qdisc del dev eth0 root
cp "${LAN_ROOT[0]}/var/lib/ptgraph/faults/current/run.mcap" "$work/faults.mcap"
all_mota=$(mota_of "$work/faults.mcap")
# The cut's seconds aside: from the cut to 3 s after the heal (client1 back, its tracks again).
cut_end=$(date -d "$healed 3 seconds" +%H:%M:%S.%3N)
faults_mota=$(mota_of "$work/faults.mcap" --exclude "$cut-$cut_end")
say "the run with faults: MOTA $faults_mota without the cut's seconds ($cut-$cut_end), $all_mota with them; without faults: $clean_mota"
check "MOTA within 0.05 of the run without faults ($faults_mota vs $clean_mota)" \
  awk -v a="$faults_mota" -v b="$clean_mota" 'BEGIN { d = a - b; exit !(a != "" && b != "" && d > -0.05 && d < 0.05) }'

# Every flow event the counter counted in this run is in the recording: its totals at the stop
# less what it restored from its event log at the start (the runs before).
counted=$(grep -o 'counter: [0-9]* trajectories, [0-9]* A->B, [0-9]* B->A' "$master_log" | tail -1)
restored=$(grep -o '[0-9]* events restored ([0-9]* A->B, [0-9]* B->A)' "$master_log" | tail -1)
logged=$(($(awk '{ print $4 + $7 }' <<<"${counted//->/ }") - ${restored%% *}))
recorded=$("$pteval" flow "$work/faults.mcap" --zones configs/zones/doorway.yaml 2>&1 |
  sed -n 's/.*: \([0-9]*\) counted events against.*/\1/p' | head -1)
say "flow: the counter's totals '$counted', $restored at its start: $logged in this run; the recording holds ${recorded:-?}"
check "the recording holds every flow event the counter counted in the run" [ "${recorded:-x}" = "$logged" ]

# ---- The master restarted on a running rig: the clients go on, the master comes back.
expect up_again 0 "failed=0" up
wait_check 0 30 "healthy"
c1=$(host_pid 1)
c2=$(host_pid 2)
expect restart_master 0 "failed=0" restart master
wait_check 0 30 "healthy after the master's restart"
check "the clients ran on through the master's restart" \
  eval '[ "$(host_pid 1) $(host_pid 2)" = "$c1 $c2" ]'
expect down_end 0 "failed=0" down

say "not run: 1% loss with 20 ms delay (this kernel has no sch_netem)"
[ "$status" -eq 0 ] && say "passed"
exit "$status"
