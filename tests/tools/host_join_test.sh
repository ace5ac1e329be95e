#!/usr/bin/env bash
# Hosts joining a run, in network namespaces (root only; skipped otherwise). The master starts;
# client1 starts 2 s later and takes the run's origin from the master's heartbeats; a second
# `ptgraph run --host client1` is refused, naming the process that runs client1; client1 is
# killed (SIGKILL) and started again, and joins the run at the same origin, where the scenario
# is, instead of replaying it from its start. Two client1 started together: one gives way (at
# its join, or after its start when both passed theirs), the other runs.
#
#   host_join_test.sh PTGRAPH SOURCE_DIR
#
# Exits 77 (skipped) when not root or without `ip`; deletes its namespaces even when it fails.
set -euo pipefail

ptgraph=$1
source_dir=$2

# shellcheck source=../../tools/netns_pair.sh
source "$source_dir/tools/netns_pair.sh"
netns_session "j$$"

cat >"$work/graph.yaml" <<'GRAPH'
graph: join_test
dds: { domain: 45 }
hosts: [master, client1]
components:
  source: { type: util.probe_source, host: client1, params: { rate_hz: 20 }, outputs: { probes: probes } }
  sink: { type: util.probe_sink, host: master, inputs: { probes: probes } }
GRAPH

# run NAMESPACE HOST ADDRESS PEER LOG: ptgraph run in the background; its pid in $!.
run() {
  ip netns exec "$1" "$ptgraph" run "$work/graph.yaml" --host "$2" --no-table \
    --interface "$3" --peer "$4" >"$5" 2>&1 &
  pids+=($!)
}
fail() {
  echo "host_join_test: FAILED: $1" >&2
  for f in "$work"/*.log; do echo "--- $f" >&2; tail -8 "$f" >&2; done
  exit 1
}
origin_of() { sed -n 's/.*started [0-9]* component.*, origin \([0-9]*\) .*/\1/p' "$1" | head -1; }

run "$NS_MASTER" master $MASTER_IP $CLIENT_IP "$work/master.log"
wait_for_line "$work/master.log" "started 1 component" || fail "the master did not start"
origin=$(origin_of "$work/master.log")
grep -q "origin $origin (this process's start)" "$work/master.log" ||
  fail "the first host up did not take its own start as the run's origin"
echo "host_join_test: the master started; the run's origin is $origin"

sleep 2
run "$NS_CLIENT" client1 $CLIENT_IP $MASTER_IP "$work/client_a.log"
client_a=$!
wait_for_line "$work/client_a.log" "started 1 component" || fail "client1 did not start"
grep -q "origin $origin (the run's, from master)" "$work/client_a.log" ||
  fail "client1, started 2 s late, did not take the master's origin"
echo "host_join_test: client1 started 2 s later and took the master's origin"
wait_for_line "$work/master.log" "host client1 joined" || fail "the master never heard client1"

set +e
timeout 30 ip netns exec "$NS_CLIENT" "$ptgraph" run "$work/graph.yaml" --host client1 \
  --no-table --interface $CLIENT_IP --peer $MASTER_IP >"$work/second.log" 2>&1
second=$?
set -e
[ "$second" -eq 3 ] || fail "a second client1 exited $second, expected 3 (refused)"
grep -q "host client1 is already running: pid $client_a on [^ ]* ($CLIENT_IP) since " \
  "$work/second.log" || fail "the second client1 did not name the first (pid $client_a, $CLIENT_IP)"
grep -q "started [0-9]* component" "$work/second.log" && fail "the second client1 started"
echo "host_join_test: a second client1 is refused: $(grep -o 'already running: pid [0-9]* on .* since [0-9:]*' "$work/second.log")"

kill -KILL "$client_a"
wait_for_line "$work/master.log" "host client1 lost" || fail "the master did not notice client1's end"
run "$NS_CLIENT" client1 $CLIENT_IP $MASTER_IP "$work/client_b.log"
wait_for_line "$work/client_b.log" "started 1 component" || fail "client1 did not start again"
grep -q "origin $origin (the run's, from master)" "$work/client_b.log" ||
  fail "client1, restarted, did not join the run's origin"
wait_for_line "$work/master.log" "host client1 restarted" || fail "the master did not see the restart"
grep -q "claimed by two processes" "$work/master.log" &&
  fail "the master saw two claimants, but the refused process never ran"
echo "host_join_test: client1 killed and started again joins at the run's origin; the master logs one restart"

# Two client1 started together, while none runs: both pass their join; the younger gives way.
client_b=$!
kill -KILL "$client_b"
wait_for_line "$work/master.log" "host client1 lost" || true
sleep 2.5
run "$NS_CLIENT" client1 $CLIENT_IP $MASTER_IP "$work/race_1.log"
race_1=$!
run "$NS_CLIENT" client1 $CLIENT_IP $MASTER_IP "$work/race_2.log"
race_2=$!
for _ in $(seq 1 150); do
  kill -0 "$race_1" 2>/dev/null && kill -0 "$race_2" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$race_1" 2>/dev/null; then left=$race_1 gone=$race_2 log=race_2; else left=$race_2 gone=$race_1 log=race_1; fi
kill -0 "$gone" 2>/dev/null && fail "two client1 started together both still run after 15 s"
kill -0 "$left" 2>/dev/null || fail "both client1 started together stopped"
set +e
wait "$gone"
gone_status=$?
set -e
[ "$gone_status" -eq 3 ] || fail "the client1 that gave way exited $gone_status, expected 3"
grep -q "is also run by an older process\|is already running" "$work/$log.log" ||
  fail "the client1 that gave way did not say why"
echo "host_join_test: two client1 started together: one gives way (exit 3: $(grep -o 'is also run by an older process\|is already running' "$work/$log.log" | head -1)), the other runs"
exit 0
