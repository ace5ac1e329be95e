#!/usr/bin/env bash
# Faults on a deployed rig: the demo graph with the simulator's truth and a recorder on the
# master (tracks, truth, flow events; numbered, so that a restarted master keeps both pieces),
# pushed and started with `ptgraph deploy` onto the three machines of
# tests/deploy/rig_machines.sh. One run without faults, then one run per fault, each fault 8 s
# into its run:
#  - cut: client1's link cut for 10 s (its bridge port down) and healed;
#  - kill: client2's ptgraph killed with SIGKILL, restarted by its supervisor (daemon(1));
#  - loss: 1% of client1's packets lost and each delayed 20 ms, both ways, to the end
#    (tools/netns_lan.sh lan_degrade: tc netem; where the kernel has no sch_netem, the loss
#    alone, by a BPF filter, and the delay is not run: said so);
#  - cap: client1's link capped at 10 Mbit/s (tc tbf) to the end;
#  - master: the master restarted (`deploy restart master`) while the clients run.
# Asserts per run: the master logs a lost host within 2 s, and no host lost where none is cut or
# killed; the other hosts go on; each host comes back by itself; the run's MOTA (pteval, at 1 m)
# within 0.05 of the run without faults (the cut's seconds aside, and the master's restart);
# every flow event the counter logged is in the recording. Each figure is printed.
#
#   deploy_faults_test.sh PTGRAPH SOURCE_DIR BUILD_DIR
#
# Exits 77 (skipped, with the reason) when not root or without a tool it needs.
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
    params: { file: run.mcap, numbered: true }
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

run_s=40
master_log=${LAN_ROOT[0]}/var/lib/ptgraph/faults/ptgraph.log
recordings=${LAN_ROOT[0]}/var/lib/ptgraph/faults/current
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

expect push 0 "failed=0" --package "$deb" push

# ---- One run: begin_run NAME, its fault, end_run NAME [--exclude FROM-TO].
begin_run() { # NAME
  run_name=$1
  rm -f "$recordings"/run*.mcap
  run_log_from=$(($(wc -l <"$master_log" 2>/dev/null || echo 0) + 1))
  expect "up_$1" 0 "failed=0" up
  wait_check 0 30 "healthy"
  run_started=$SECONDS
  sleep 8
}
# This run's lines of the master's log.
run_log() { tail -n "+$run_log_from" "$master_log"; }
end_run() { # NAME [--exclude FROM-TO]: sets run_mota
  local name=$1 dir=$work/$1
  shift
  sleep $((run_s - (SECONDS - run_started)))
  [ "${keeps_hosts:-}" = "$name" ] && no_host_lost "$name"
  expect "down_$name" 0 "failed=0" down
  mkdir -p "$dir"
  local pieces=()
  for f in $(cd "$recordings" && ls run*.mcap | sort -t. -k2,2n); do
    cp "$recordings/$f" "$dir/$f"
    pieces+=("$dir/$f")
  done
  "$pteval" tracks "${pieces[@]}" "$@" --threshold 1.0 --json "$dir/mota.json" \
    >"$dir/mota.txt" 2>&1 || true
  run_mota=$(grep -o '"mota": *[-0-9.e]*' "$dir/mota.json" 2>/dev/null | head -1 | sed 's/.*: *//')
  say "$name: MOTA ${run_mota:-?} over ${#pieces[@]} recording(s)${1:+ ($* aside)}"
  if [ "$name" != clean ]; then
    check "$name: MOTA within 0.05 of the run without faults (${run_mota:-?} vs $clean_mota)" \
      awk -v a="$run_mota" -v b="$clean_mota" \
      'BEGIN { d = a - b; exit !(a != "" && b != "" && d > -0.05 && d < 0.05) }'
  fi
  # Every flow event counted in this run is recorded: the counter's totals at its last stop
  # less what it restored from its event log at its first start (the runs before).
  local counted restored logged recorded=0 n f
  counted=$(run_log | grep -o 'counter: [0-9]* trajectories, [0-9]* A->B, [0-9]* B->A' | tail -1)
  restored=$(run_log | grep -o '[0-9]* events restored ([0-9]* A->B, [0-9]* B->A)' | head -1)
  logged=$(($(awk '{ print $4 + $7 }' <<<"${counted//->/ }") - ${restored%% *}))
  for f in "${pieces[@]}"; do
    n=$("$pteval" flow "$f" --zones configs/zones/doorway.yaml 2>&1 |
      sed -n 's/.*: \([0-9]*\) counted events against.*/\1/p' | head -1)
    recorded=$((recorded + ${n:-0}))
  done
  say "$name: flow: the counter's totals '$counted', $restored at its start: $logged in this run; the recordings hold $recorded"
  check "$name: the recordings hold every flow event the counter counted in the run" \
    [ "$recorded" = "$logged" ]
}
# Packets over machine I's link both ways, counted on the bridge port.
link_packets() { # I
  local d=/sys/class/net/ptv_${LAN_TAG}_$1/statistics
  echo $(($(cat "$d/rx_packets") + $(cat "$d/tx_packets")))
}
# No host lost or restarted in this run's master log up to now: end_run checks it before its
# down for the run named by keeps_hosts (the faults that keep hosts up).
no_host_lost() { # NAME
  local lines
  lines=$(run_log | grep -c "master: host [a-z0-9]* \(lost\|restarted\)" || true)
  check "$1: the master lost no host through the run ($lines lines)" [ "$lines" -eq 0 ]
}

# ---- The run without faults.
begin_run clean
end_run clean
clean_mota=$run_mota
[ -n "$clean_mota" ] || fail "no MOTA for the run without faults: $(tail -5 "$work/clean/mota.txt")"

# ---- client1's link cut for 10 s, then healed.
begin_run cut
cut=$(now)
ip link set "ptv_${LAN_TAG}_1" down
lost1=$(seconds_to "$cut" "master: host client1 lost" 5)
say "client1's link cut at $cut: the master logged it lost after $lost1 s"
check "the master reports client1's loss within 2 s (${lost1} s)" \
  awk -v s="$lost1" 'BEGIN { exit !(s != "never" && s <= 2.0) }'
"$ptgraph" status "$graph" --inventory inventory.yaml --interface "$LAN_SELF" --wait 4 \
  >"$work/status_cut.txt" 2>&1 || true
check "during the cut, the master and client2 run on and are heard" \
  eval 'grep -q "^master *up" "$work/status_cut.txt" && grep -q "^client2 *up" "$work/status_cut.txt"'
sleep $((18 - (SECONDS - run_started)))
healed=$(now)
ip link set "ptv_${LAN_TAG}_1" up
back1=$(seconds_to "$healed" "master: host client1 returned" 30)
say "client1's link healed at $healed: back after $back1 s"
check "client1 returns by itself" [ "$back1" != never ]
# The cut's seconds aside: from the cut to 3 s after the heal (client1 back, its tracks again).
end_run cut --exclude "$cut-$(date -d "$healed 3 seconds" +%H:%M:%S.%3N)"

# ---- client2 killed with SIGKILL; its supervisor restarts it.
begin_run kill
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
end_run kill

# ---- 1% of client1's packets lost and 20 ms delay, both ways, to the end of the run.
begin_run loss
lan_degrade 1 1 20
packets_before=$(link_packets 1)
if [ "$LAN_DEGRADED_WITH" = netem ]; then
  say "client1's link: 1% loss and 20 ms delay both ways (tc netem) from $(now)"
else
  say "client1's link: 1% loss both ways (BPF filter) from $(now); not run: the 20 ms delay" \
    "(this kernel has neither sch_netem nor sch_fq)"
fi
keeps_hosts=loss
end_run loss
dropped=$(lan_dropped 1)
carried=$(($(link_packets 1) - packets_before))
say "loss: $dropped packets of client1's link dropped, $carried carried"
check "loss: about 1% of the packets were dropped ($dropped of $((dropped + carried)))" \
  awk -v d="$dropped" -v c="$carried" 'BEGIN { r = d / (d + c); exit !(c > 0 && r > 0.004 && r < 0.02) }'
lan_degrade 1 0 0

# ---- client1's link capped at 10 Mbit/s to the end of the run.
begin_run cap
ip netns exec "${LAN_NS[1]}" tc qdisc add dev eth0 root tbf rate 10mbit burst 64kbit latency 50ms
say "client1's link capped at 10 Mbit/s from $(now)"
keeps_hosts=cap
end_run cap
ip netns exec "${LAN_NS[1]}" tc -s qdisc show dev eth0 | sed -n 's/^ *Sent /  client1 under the cap: sent /p'
ip netns exec "${LAN_NS[1]}" tc qdisc del dev eth0 root

# ---- The master restarted while the clients run on.
begin_run master
c1=$(host_pid 1)
c2=$(host_pid 2)
expect restart_master 0 "failed=0" restart master
wait_check 0 30 "healthy after the master's restart"
check "the clients ran on through the master's restart" \
  eval '[ "$(host_pid 1) $(host_pid 2)" = "$c1 $c2" ]'
# The master's downtime aside, from its old process's stop to 3 s after its new one started
# (its tracker's confirmation frames), as the master's log has them.
went=$(run_log | grep "master: stopping" | tail -1 | cut -d' ' -f1)
came=$(run_log | grep "master: started [0-9]* component" | tail -1 | cut -d' ' -f1)
say "the master stopped at $went and started again at $came"
[ -n "$went" ] && [ -n "$came" ] || fail "the master's log has no stop and start of the restart"
end_run master --exclude "$went-$(date -d "$came 3 seconds" +%H:%M:%S.%3N)"

[ "$LAN_DEGRADED_WITH" = netem ] ||
  say "not run: the 20 ms delay (this kernel has neither sch_netem nor sch_fq)"
[ "$status" -eq 0 ] && say "passed"
exit "$status"
