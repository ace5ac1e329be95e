#!/usr/bin/env bash
# A rig at scale: one master and N client hosts, network namespaces on one bridge
# (tools/netns_lan.sh), each client with the simulator's truth and two cameras at 30 Hz, the
# master tracking them all. Most cameras are simulated detections (sim.detections on the
# doorway scenario's kinect1 and kinect2, seeds of their own); on clients 1 and 2 the first
# camera is a real detector instead: the doorway's ceiling Kinect rendered (sim.rgbd, depth
# only) into detector.topview_heads on that client, so that only its heads cross the LAN.
# Runs it for 4 and for 16 clients (8 and 32 cameras) and prints, side by side: the time
# until the master heard every client, the master's CPU, the LAN's Mbit/s (every host's bytes
# sent on its veth), the tracker's input latency p99 (ptgraph status), the status table's size
# (its summary view), and the master's CPU per camera with its ratio between the two sizes
# (1.00: linear); then the real detectors' rate, latency and CPU. Needs root (exit 77
# otherwise). Figures, not assertions.
#
#   tools/bench/scale_bench.sh [PTGRAPH] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
source_dir=$PWD
ptgraph=$(realpath "${1:-build/release/tools/ptgraph/ptgraph}")
seconds=${2:-20}
real_detectors=2  # clients whose first camera is a real detector
[ "$(id -u)" -eq 0 ] || { echo "scale_bench: SKIPPED: needs root (network namespaces)"; exit 77; }
# shellcheck source=../netns_lan.sh
source tools/netns_lan.sh
work=$(mktemp -d /tmp/ptg_scale.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  lan_down
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 143' TERM INT
cd "$work"
ln -s "$source_dir/configs" configs

write_graph() { # CLIENTS
  local n=$1 i
  {
    echo "graph: scale"
    echo "dds: { domain: 61 }"
    printf 'hosts: [master'
    for ((i = 1; i <= n; i++)); do printf ', client%d' "$i"; done
    echo "]"
    echo "frames: { calibration: $source_dir/configs/calibration/doorway.yaml }"
    echo "components:"
    echo "  tracker: { type: tracker.people, host: master, params: { rate_hz: 30 },"
    echo "             inputs: { detections: detections }, outputs: { tracks: tracks } }"
    for ((i = 1; i <= n; i++)); do
      echo "  truth$i: { type: sim.truth, host: client$i, params: { scenario: configs/scenarios/doorway.yaml, rate_hz: 30 },"
      echo "            outputs: { truth: truth$i } }"
      for cam in 1 2; do
        if [ "$cam" -eq 1 ] && [ "$i" -le "$real_detectors" ]; then
          echo "  ceiling$i: { type: sim.rgbd, host: client$i,"
          echo "            params: { scenario: configs/scenarios/doorway.yaml, camera: ceiling, publish_cloud: false },"
          echo "            outputs: { depth: client$i/depth, camera_info: client$i/camera_info } }"
          echo "  heads$i: { type: detector.topview_heads, host: client$i,"
          echo "            params: { h_m: 0.15, min_height_m: 1.0, camera: ceiling,"
          echo "                      exclude: \"-0.05 2.875 0 2.45 3.125 2.9; 3.55 2.875 0 6.05 3.125 2.9; 2.35 2.875 2.05 3.65 3.125 2.9\" },"
          echo "            inputs: { depth: client$i/depth, camera_info: client$i/camera_info },"
          echo "            outputs: { detections: detections } }"
          continue
        fi
        echo "  cam${i}_$cam: { type: sim.detections, host: client$i,"
        echo "            params: { scenario: configs/scenarios/doorway.yaml, camera: kinect$cam, seed: $((i * 10 + cam)) },"
        echo "            inputs: { truth: truth$i }, outputs: { detections: detections } }"
      done
    done
  } >scale.yaml
  {
    echo "hosts:"
    echo "  master: { address: ${LAN_ADDR[0]} }"
    for ((i = 1; i <= n; i++)); do echo "  client$i: { address: ${LAN_ADDR[i]} }"; done
  } >inventory.yaml
}
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
lan_bytes() { # HOSTS
  local i sum=0
  for ((i = 0; i < $1; i++)); do
    sum=$((sum + $(cat "/sys/class/net/ptv_${LAN_TAG}_$i/statistics/rx_bytes")))
  done
  echo "$sum"  # the bridge side's rx: what each host sent
}
hz=$(getconf CLK_TCK)

run_size() { # CLIENTS -> one result line
  local n=$1 hosts=$(($1 + 1)) i start joined t_last master_pid
  lan_net_up "q$n" "$hosts"
  write_graph "$n"
  "$ptgraph" validate scale.yaml >/dev/null || { echo "scale_bench: the graph is invalid" >&2; exit 1; }
  start=$(date +%H:%M:%S.%N)
  ip netns exec "${LAN_NS[0]}" "$ptgraph" run scale.yaml --host master --inventory inventory.yaml \
    --no-table >"master_$n.log" 2>&1 &
  master_pid=$!
  pids+=("$master_pid")
  for ((i = 1; i <= n; i++)); do
    ip netns exec "${LAN_NS[i]}" "$ptgraph" run scale.yaml --host "client$i" --inventory inventory.yaml \
      --no-table >"client${i}_$n.log" 2>&1 &
    pids+=($!)
  done
  # Discovery: until the master logged every client joined (at most 60 s).
  for _ in $(seq 1 600); do
    joined=$(grep -c "master: host client[0-9]* joined" "master_$n.log" || true)
    [ "$joined" -ge "$n" ] && break
    sleep 0.1
  done
  t_last=$(grep "master: host client[0-9]* joined" "master_$n.log" | tail -1 | cut -c1-12)
  local discovery
  discovery=$(awk -v s="$start" -v t="$t_last" 'BEGIN {
    split(t, a, ":"); split(s, b, ":");
    printf "%.1f", (a[1] - b[1]) * 3600 + (a[2] - b[2]) * 60 + (a[3] - b[3]) }')
  sleep 5
  "$ptgraph" status scale.yaml --inventory inventory.yaml --interface "$LAN_SELF" --wait 3 --json \
    >"status_${n}_begin.json" 2>/dev/null || true
  local ticks0 bytes0 ticks1 bytes1
  ticks0=$(cpu_ticks "$master_pid")
  bytes0=$(lan_bytes "$hosts")
  sleep "$seconds"
  ticks1=$(cpu_ticks "$master_pid")
  bytes1=$(lan_bytes "$hosts")
  "$ptgraph" status scale.yaml --inventory inventory.yaml --interface "$LAN_SELF" --wait 5 --json \
    >"status_$n.json" 2>/dev/null || true
  "$ptgraph" status scale.yaml --inventory inventory.yaml --interface "$LAN_SELF" --wait 5 \
    --view summary >"status_$n.txt" 2>/dev/null || true
  local p99 up
  p99=$(grep -o '"port": "detections", "topic": "detections", "direction": "in"[^}]*"latency_p99_ms": [0-9.]*' \
    "status_$n.json" | sed 's/.*"latency_p99_ms": //' | head -1)
  up=$(grep -c '"up": true' "status_$n.json" || true)
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  pids=()
  lan_down
  LAN_NS=()
  LAN_ADDR=()
  local cpu mbit
  cpu=$(awk -v a="$ticks0" -v b="$ticks1" -v hz="$hz" -v s="$seconds" 'BEGIN { printf "%.1f", 100 * (b - a) / hz / s }')
  mbit=$(awk -v a="$bytes0" -v b="$bytes1" -v s="$seconds" 'BEGIN { printf "%.2f", (b - a) * 8 / s / 1e6 }')
  echo "$n $((2 * n)) $discovery $cpu $mbit ${p99:-?} $up $(wc -l <"status_$n.txt")"
}

echo "scale_bench: 1 master + N clients, 2 simulated cameras (detections, 30 Hz) each; $seconds s a size"
run_size 4 >small.txt
run_size 16 >large.txt
small=$(cat small.txt)
large=$(cat large.txt)
printf '%-8s %-8s %-12s %-12s %-14s %-10s %-16s %-10s %s\n' clients cameras discovery_s \
  master_cpu_% cpu_%/camera lan_mbit tracker_p99_ms hosts_up status_lines
for r in "$small" "$large"; do
  read -r n cams disc cpu mbit p99 up lines <<<"$r"
  printf '%-8s %-8s %-12s %-12s %-14s %-10s %-16s %-10s %s\n' "$n" "$cams" "$disc" "$cpu" \
    "$(awk -v c="$cpu" -v k="$cams" 'BEGIN { printf "%.2f", c / k }')" "$mbit" "$p99" "$up" "$lines"
done
read -r _ cs _ cpus _ <<<"$small"
read -r _ cl _ cpul _ <<<"$large"
echo "master CPU per camera, 32 cameras against 8: $(awk -v a="$cpus" -v b="$cpul" -v x="$cs" -v y="$cl" \
  'BEGIN { printf "%.2f", (b / y) / (a / x) }') (1.00: linear)"
# The real detectors from two statuses of the large run, the window's start and end: each
# one's output rate, its depth input's latency, and its CPU over the window.
echo "the real detectors at 16 clients, over the ${seconds} s window:"
python3 - "$seconds" status_16_begin.json status_16.json <<'PY'
import json, sys
seconds = float(sys.argv[1])
begin, end = (json.load(open(f)) for f in sys.argv[2:4])
def components(status):
    return {(h["host"], c["name"]): (h, c) for h in status["hosts"] for c in h["components"]}
before = components(begin)
for (host, name), (h, c) in sorted(components(end).items()):
    if c["type"] not in ("detector.topview_heads", "sim.rgbd"):
        continue
    cpu = c["cpu_time_s"] - before.get((host, name), (None, {"cpu_time_s": 0}))[1]["cpu_time_s"]
    ports = {(p["direction"], p["port"]): p for p in c["ports"]}
    line = f"  {host} {name} ({c['type']}): CPU {100 * cpu / seconds:.1f}% of a core"
    if c["type"] == "sim.rgbd":
        line += f", depth out {ports[('out', 'depth')]['messages_per_s']:.1f} msg/s of 30"
    else:
        depth = ports[("in", "depth")]
        out = ports[("out", "detections")]
        line += (f", depth in {depth['messages_per_s']:.1f} msg/s (p50 {depth['latency_p50_ms']:.1f}"
                 f" p99 {depth['latency_p99_ms']:.1f} ms, drops {depth['drops']:.0f}),"
                 f" detections out {out['messages_per_s']:.1f} msg/s")
    print(line)
PY
echo "the status table at 16 clients ($(wc -l <"status_16.txt") lines, ptgraph status --view summary):"
cat "status_16.txt"
