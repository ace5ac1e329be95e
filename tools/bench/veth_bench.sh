#!/usr/bin/env bash
# FullHD rgb8 frames at 30 fps across a veth link between two network namespaces, through
# `ptgraph run` on each side: frames/s delivered, latency from the frame's stamp to the
# master's checker, and bytes on the wire per payload byte, best effort and reliable.
# Needs root (skips otherwise). Figures, not assertions.
#
#   tools/bench/veth_bench.sh [PTGRAPH] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
ptgraph=${1:-build/release/tools/ptgraph/ptgraph}
seconds=${2:-10}
source tools/netns_pair.sh
netns_session b$$

frame=6220800
printf "veth_bench: 1920x1080 rgb8 at 30 fps from client1 to master over a veth, %s s per case\n" "$seconds"
printf "  %-12s %10s %10s %10s %10s %14s %14s\n" case frames/s lost% "p50 ms" "p99 ms" "wire/produced" "wire/delivered"
for reliable in false true; do
  sed -e "s|@REPORT@|$work/report_$reliable.yaml|" -e "s|@RELIABLE@|$reliable|g" \
    tools/bench/veth_frames.yaml >"$work/graph.yaml"
  ip netns exec "$NS_MASTER" "$ptgraph" run "$work/graph.yaml" --host master --no-table \
    --interface $MASTER_IP --peer $CLIENT_IP >"$work/master.log" 2>&1 &
  master=$!
  pids+=($master)
  ip netns exec "$NS_CLIENT" "$ptgraph" run "$work/graph.yaml" --host client1 --no-table \
    --interface $CLIENT_IP --peer $MASTER_IP >"$work/client.log" 2>&1 &
  client=$!
  pids+=($client)
  if ! wait_for_line "$work/master.log" "host client1 joined"; then
    echo "veth_bench: the hosts did not discover each other" >&2
    cat "$work/master.log" "$work/client.log" >&2
    exit 1
  fi
  sleep 1
  b0=$(netns_client_bytes)
  t0=$(date +%s.%N)
  sleep "$seconds"
  b1=$(netns_client_bytes)
  t1=$(date +%s.%N)
  kill -TERM $master $client
  wait $master $client || true
  report=$work/report_$reliable.yaml
  received=$(sed -n 's/^    received: //p' "$report")
  first=$(sed -n 's/^    first_index: //p' "$report")
  last=$(sed -n 's/^    last_index: //p' "$report")
  p50=$(sed -n 's/^    latency_p50_ms: //p' "$report")
  p99=$(sed -n 's/^    latency_p99_ms: //p' "$report")
  awk -v r="$received" -v f="$first" -v l="$last" -v w=$((b1 - b0)) -v t0="$t0" -v t1="$t1" \
    -v fr=$frame -v p50="$p50" -v p99="$p99" -v name="$([ $reliable = true ] && echo reliable || echo best-effort)" '
    BEGIN {
      span = l - f + 1; lost = span > 0 ? 100 * (span - r) / span : 0; dt = t1 - t0
      produced = 30 * dt * fr; delivered = r / span * 30 * dt * fr
      printf "  %-12s %10.1f %10.1f %10.2f %10.2f %14.3f %14.3f\n", name, r / span * 30, lost, p50, p99,
             w / produced, (delivered > 0 ? w / delivered : 0)
    }'
done
echo "frames/s: delivered share of the 30 fps produced; latency from the frame's stamp to the"
echo "master's checker (checker time included); wire: bytes both ways on the veth per image byte."
