#!/usr/bin/env bash
# What `ptgraph spy` costs a running rig: the demo graph (configs/demo.yaml) on three
# network-namespace hosts (tools/netns_pair.sh's mesh), the LAN bytes on the six veths over
# three windows of the same length (without the spy, with `spy check --watch` on the master's
# machine, without it again) and the spy's CPU time. Needs root (skips otherwise). Figures, not
# assertions.
#
#   tools/bench/spy_bench.sh [PTGRAPH] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
source_dir=$PWD
ptgraph=$(realpath "${1:-build/release/tools/ptgraph/ptgraph}")
seconds=${2:-30}
source tools/netns_pair.sh
netns_mesh_session "b$$"
mesh_demo "$source_dir"
names=(master client1 client2)
net() { mesh_net "$1"; }
lan_bytes() {
  local i j sum=0
  for i in 0 1 2; do for j in 0 1 2; do
    [ "$i" -ne "$j" ] && sum=$((sum + $(mesh_tx_bytes "$i" "$j")))
  done; done
  echo $sum
}
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

for i in 0 1 2; do
  # shellcheck disable=SC2046
  ip netns exec "${MESH_NS[i]}" "$ptgraph" run demo.yaml --host "${names[i]}" --runnable-only \
    --no-table $(net "$i") >"$work/${names[i]}.log" 2>&1 &
  pids+=($!)
done
for i in 0 1 2; do
  wait_for_line "$work/${names[i]}.log" "started [0-9]* component" ||
    { echo "spy_bench: host ${names[i]} did not start" >&2; tail "$work/${names[i]}.log" >&2; exit 1; }
done
sleep 10
echo "spy_bench: the demo on three network-namespace hosts, LAN bytes on the six veths over $seconds s windows"
window() { # LABEL
  local before after
  before=$(lan_bytes)
  sleep "$seconds"
  after=$(lan_bytes)
  echo $(((after - before) / seconds))
}
without_1=$(window)
# shellcheck disable=SC2046
ip netns exec "${MESH_NS[0]}" "$ptgraph" spy check demo.yaml --watch --json $(net 0) \
  >"$work/check.json" 2>&1 &
spy=$!
pids+=($spy)
sleep 3
ticks_before=$(cpu_ticks $spy)
with_spy=$(window)
ticks_after=$(cpu_ticks $spy)
kill -INT $spy
wait $spy || true
sleep 3
without_2=$(window)
hz=$(getconf CLK_TCK)
reference=$(((without_1 + without_2) / 2))
awk -v a="$without_1" -v b="$with_spy" -v c="$without_2" -v r="$reference" \
  -v t=$((ticks_after - ticks_before)) -v hz="$hz" -v s="$seconds" 'BEGIN {
  printf "  %-34s %12s %10s\n", "window", "LAN bytes/s", "Mbit/s"
  printf "  %-34s %12d %10.3f\n", "without the spy", a, a * 8 / 1e6
  printf "  %-34s %12d %10.3f\n", "spy check --watch on the master", b, b * 8 / 1e6
  printf "  %-34s %12d %10.3f\n", "without the spy again", c, c * 8 / 1e6
  printf "  the spy adds %.2f%% to the LAN bytes (against the mean of the windows without it; goal < 1%%)\n", 100 * (b - r) / r
  printf "  the spy'"'"'s CPU: %.2f%% of one core over %d s (goal < 5%%)\n", 100 * t / hz / s, s
}'
echo "  the windows without the spy differ by $(awk -v a="$without_1" -v c="$without_2" 'BEGIN { printf "%.2f", 100 * (c - a) / a }')% between themselves (the scenario's motion)"
