#!/usr/bin/env bash
# `ptgraph spy` on three network-namespace hosts running the demo graph (configs/demo.yaml), the
# spy on the master's machine (root only; skipped otherwise):
#  - spy hosts lists master, client1 and client2 up, each with its addresses, version and hash;
#  - spy topics has every LAN topic of `ptgraph plan --json` with its writers and readers on the
#    plan's hosts;
#  - spy bw per host pair against the bytes on that pair's veth (each pair has a link of its own);
#  - spy echo decodes tracks from the master, refuses a client's ToF frames and names the host;
#    spy snapshot on that client writes one frame as PNG (colour-mapped and raw 16-bit);
#  - spy record on the master writes the small topics that reach it as MCAP, which Foxglove's
#    readers decode, and leaves the clients' heavy topics out;
#  - spy check is healthy, goes broken within 2 s of client1's SIGKILL naming it, and healthy
#    again once client1 runs again;
#  - ddsperf (Cyclone) on client1 and client2 and plain Fast DDS programs are foreign
#    participants with their topics; a best-effort Fast DDS writer on client1 and a reliable
#    reader on client2 are reported with both hosts, both processes and the policy; a Fast DDS
#    program's Image on the LAN makes check broken; spy echo of ddsperf's topic (a type outside
#    the catalog) gives its rate and sizes.
# Each figure is printed; spy_check.mjs (node) checks the JSON lines.
#
#   spy_test.sh PTGRAPH SOURCE_DIR FAST_PEER
#
# Exits 77 (skipped) when not root, without `ip`, ddsperf or node; deletes its namespaces even
# when it fails.
set -euo pipefail

ptgraph=$1
source_dir=$2
fast_peer=$3
here=$(cd "$(dirname "$0")" && pwd)

# shellcheck source=../../tools/netns_pair.sh
source "$source_dir/tools/netns_pair.sh"
for tool in ddsperf node; do
  command -v $tool >/dev/null ||
    { echo "spy_test: SKIPPED: '$tool' not found (bash tools/setup installs it)" >&2; exit 77; }
done
netns_mesh_session "s$$"

mesh_demo "$source_dir"
names=(master client1 client2)

net() { mesh_net "$1"; }
host_pid=()
start_host() { # I LOG
  # shellcheck disable=SC2046
  ip netns exec "${MESH_NS[$1]}" "$ptgraph" run demo.yaml --host "${names[$1]}" --runnable-only \
    --no-table $(net "$1") >"$2" 2>&1 &
  pids+=($!)
  host_pid[$1]=$!
}
fail() {
  echo "spy_test: FAILED: $1" >&2
  for f in "$work"/*.log "$work"/*.txt "$work"/*.err; do [ -f "$f" ] && { echo "--- $f" >&2; tail -15 "$f" >&2; }; done
  exit 1
}
# spy VERB ARGS...: ptgraph spy on the master's machine.
spy() {
  local verb=$1
  shift
  # shellcheck disable=SC2046
  ip netns exec "${MESH_NS[0]}" "$ptgraph" spy "$verb" "$@" $(net 0)
}
# spy_bg VERB ARGS...: the same in the background, its pid in $! and $pids.
spy_bg() {
  local verb=$1
  shift
  # shellcheck disable=SC2046
  ip netns exec "${MESH_NS[0]}" "$ptgraph" spy "$verb" "$@" $(net 0) &
  pids+=($!)
}
check() { node "$here/spy_check.mjs" "$@" || fail "spy_check.mjs $*"; }

for i in 0 1 2; do start_host "$i" "$work/${names[$i]}.log"; done
for i in 0 1 2; do
  wait_for_line "$work/${names[$i]}.log" "started [0-9]* component" ||
    fail "host ${names[$i]} did not start"
done
wait_for_line "$work/master.log" "host client2 joined" || fail "the master never heard client2"
sleep 3

# ---- hosts
spy hosts demo.yaml --json --wait 3 >"$work/hosts.json" || fail "spy hosts exited $?"
spy hosts demo.yaml --wait 2 >"$work/hosts.txt" || fail "spy hosts (table) exited $?"
cat "$work/hosts.txt"
check hosts "$work/hosts.json" "master=${MESH_ADDRESS[0]}" "client1=${MESH_ADDRESS[1]}" \
  "client2=${MESH_ADDRESS[2]}"

# ---- topics against the plan
"$ptgraph" plan demo.yaml --json >"$work/plan.json" 2>/dev/null || fail "ptgraph plan --json"
spy topics demo.yaml --json --wait 2 >"$work/topics.json" || fail "spy topics exited $?"
check topics "$work/topics.json" "$work/plan.json"

# ---- bandwidth per host pair, against each pair's veth, over the same 10 s once the spy's own
# arrival has settled (the earlier spies' leases have run out, its discovery is done)
spy_bg bw demo.yaml --json --watch --wait 1 >"$work/bw.json" 2>"$work/bw.err"
bw_pid=$!
sleep 6
declare -A tx0
for i in 0 1 2; do for j in 0 1 2; do
  [ "$i" -ne "$j" ] && tx0[$i$j]=$(mesh_tx_bytes "$i" "$j")
done; done
t0=$(date +%s%N)
sleep 10
: >"$work/veth.txt"
for i in 0 1 2; do for j in 0 1 2; do
  [ "$i" -ne "$j" ] || continue
  echo "${names[$i]} ${names[$j]} $(($(mesh_tx_bytes "$i" "$j") - tx0[$i$j])) $(($(date +%s%N) - t0))" >>"$work/veth.txt"
done; done
t1=$(date +%s%N)
kill -INT $bw_pid
wait $bw_pid || true
echo "window $t0 $t1" >>"$work/veth.txt"
check bw "$work/bw.json" "$work/veth.txt"

# ---- echo: a small topic decoded; a client's heavy topic refused with its host named
spy echo tracks --graph demo.yaml -n 2 --json --wait 2 --timeout 10 >"$work/echo.json" ||
  fail "spy echo tracks exited $?"
check echo "$work/echo.json" 2
set +e
spy echo tof_top/frame --graph demo.yaml --wait 2 >"$work/echo_heavy.txt" 2>"$work/echo_heavy.err"
refused=$?
set -e
[ "$refused" -eq 2 ] || fail "spy echo tof_top/frame exited $refused, expected 2 (refused)"
grep -q "client2" "$work/echo_heavy.err" || fail "the refusal does not name client2"
echo "spy_test: echo of tof_top/frame refused: $(head -1 "$work/echo_heavy.err")"
# On client2, the host that writes it: one frame through shared memory, as PNG.
ip netns exec "${MESH_NS[2]}" "$ptgraph" spy snapshot tof_top/frame --graph demo.yaml \
  -o "$work/tof.png" >"$work/snapshot.txt" 2>&1 || fail "spy snapshot on client2 exited $?"
cat "$work/snapshot.txt"
check png "$work/tof.png" 160 120 3 1
check png "$work/tof.raw.png" 160 120 1 2

# ---- top, piped: plain screens with every component of the plan
spy top demo.yaml -n 2 --wait 2 >"$work/top.txt" || fail "spy top exited $?"
for component in kinect_a people_a tags kinect_b people_b propagator truth tracker robot record; do
  grep -q " $component " "$work/top.txt" || fail "spy top does not show $component"
done
[ "$(grep -c '^ptgraph spy top' "$work/top.txt")" -eq 2 ] || fail "spy top -n 2 printed no 2 screens"
echo "spy_test: spy top, piped: 2 screens with every component"

# ---- record: what reaches the master, as sink.record lays it out; read by Foxglove's libraries
spy record demo.yaml -o "$work/spy.mcap" --duration 3 --wait 2 >"$work/record.txt" \
  2>"$work/record.err" || fail "spy record exited $?"
cat "$work/record.txt"
grep -q "kinect_a/points: PointCloud is a heavy type" "$work/record.err" ||
  fail "spy record did not say it leaves client1's clouds out"
modules=$source_dir/build/npm/node_modules
if [ -d "$modules/@mcap/core" ] && [ -d "$modules/@foxglove/omgidl-serialization" ]; then
  MCAP_NODE_MODULES=$modules node "$source_dir/tests/tools/mcap_decode.mjs" "$work/spy.mcap" \
    >"$work/record.json" || fail "Foxglove's readers did not decode the spy's recording"
  check record "$work/record.json"
else
  echo "spy_test: the recording's decode by Foxglove's readers is skipped: build/npm has no" \
    "@mcap/core and @foxglove/omgidl-serialization (tools/test installs them)"
fi

# ---- check: healthy; client1 killed -> broken within 2 s; client1 back -> healthy
spy_bg check demo.yaml --json --watch --wait 2 >"$work/check.json" 2>"$work/check.err"
check_pid=$!
for _ in $(seq 1 100); do grep -q '"verdict": "healthy"' "$work/check.json" && break; sleep 0.2; done
grep -q '"verdict": "healthy"' "$work/check.json" || fail "spy check never said healthy"
killed_ns=$(date +%s%N)
kill -KILL "${host_pid[1]}"
for _ in $(seq 1 50); do grep -q '"verdict": "broken"' "$work/check.json" && break; sleep 0.2; done
start_host 1 "$work/client1_again.log"
wait_for_line "$work/client1_again.log" "started [0-9]* component" || fail "client1 did not start again"
for _ in $(seq 1 150); do
  tail -1 "$work/check.json" | grep -q '"verdict": "healthy"' && break
  sleep 0.2
done
kill -INT $check_pid
wait $check_pid || true
check kill "$work/check.json" "$killed_ns" client1

# ---- foreign participants: ddsperf on client1 (best effort) and client2 (reliable), a plain
# Fast DDS program publishing an Image on client1
cyclone_uri() { # I
  local j xml="<CycloneDDS><Domain id=\"44\"><General><Interfaces>"
  xml+="<NetworkInterface address=\"${MESH_ADDRESS[$1]}\"/>"
  xml+="</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
  xml+="<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers>"
  for j in 0 1 2; do [ "$j" -eq "$1" ] || xml+="<Peer address=\"${MESH_ADDRESS[$j]}\"/>"; done
  echo "$xml</Peers></Discovery></Domain></CycloneDDS>"
}
CYCLONEDDS_URI=$(cyclone_uri 1) ip netns exec "${MESH_NS[1]}" ddsperf -D 60 -u pub 20Hz \
  >"$work/ddsperf_pub.log" 2>&1 &
pids+=($!)
pub_pid=$!
CYCLONEDDS_URI=$(cyclone_uri 2) ip netns exec "${MESH_NS[2]}" ddsperf -D 60 sub \
  >"$work/ddsperf_sub.log" 2>&1 &
pids+=($!)
sub_pid=$!
# fast_peer I MODE TOPIC: spy_fast_peer on mesh host I for 60 s.
fast_peer() {
  local j peers=()
  for j in 0 1 2; do [ "$j" -eq "$1" ] || peers+=("${MESH_ADDRESS[$j]}"); done
  ip netns exec "${MESH_NS[$1]}" "$fast_peer" "$2" 44 "$3" 60 "${MESH_ADDRESS[$1]}" "${peers[@]}" \
    >"$work/fast_peer_$2.log" 2>&1 &
  pids+=($!)
}
fast_peer 1 image camera/raw
fast_peer 1 best-effort-writer qos/detections
fast_peer 2 reliable-reader qos/detections
sleep 6
spy hosts demo.yaml --json --wait 3 >"$work/hosts_foreign.json" || fail "spy hosts exited $?"
spy topics demo.yaml --json --wait 3 >"$work/topics_foreign.json" || fail "spy topics exited $?"
set +e
spy check demo.yaml --json --wait 3 >"$work/check_foreign.json"
foreign_status=$?
set -e
spy topics demo.yaml --wait 2 | grep -B2 -A6 "DDSPerf" | head -30 || true
# A type outside the catalog, announced by its Cyclone writer: rate and sizes, undecoded.
set +e
spy echo DDSPerfUDataKS --domain 44 --wait 3 --timeout 3 >"$work/echo_foreign.txt" 2>"$work/echo_foreign.err"
foreign_echo=$?
set -e
cat "$work/echo_foreign.txt"
[ "$foreign_echo" -eq 2 ] || fail "spy echo of ddsperf's topic exited $foreign_echo, expected 2"
grep -q "not in ptgraph's catalog" "$work/echo_foreign.err" || fail "echo did not say the type is foreign"
grep -Eq "^samples: [1-9][0-9]* in" "$work/echo_foreign.txt" || fail "echo counted no ddsperf sample"
grep -q "^size: min " "$work/echo_foreign.txt" || fail "echo printed no sizes of ddsperf's samples"
check foreign "$work/hosts_foreign.json" "$work/topics_foreign.json" "$work/check_foreign.json" \
  "$foreign_status" "$pub_pid" "$sub_pid"
exit 0
