#!/usr/bin/env bash
# Two hosts in network namespaces joined by a veth pair (../shared/DEPENDENCIES.md, last
# section). The client runs a synthetic 1920x1080 rgb8 camera at 30 fps and its checker next to
# it; the master gets only the checker's small Probe per frame. Asserts that frames arrive on
# the master and that the bytes crossing the veth during the measurement stay below 2% of the
# image bytes the camera produced; prints the figure. Then asserts that the same graph with the
# checker moved to the master is rejected before anything starts.
#
#   multihost_test.sh PTGRAPH SOURCE_DIR [SECONDS]
#
# Exits 77 (skipped) when not root or without `ip`; deletes its namespaces even when it fails.
set -euo pipefail

ptgraph=$1
source_dir=$2
seconds=${3:-10}

# shellcheck source=../../tools/netns_pair.sh
source "$source_dir/tools/netns_pair.sh"
netns_session $$

report=$work/frames.yaml
sed "s|@REPORT@|$report|" "$source_dir/tests/tools/multihost.yaml" >"$work/graph.yaml"

ip netns exec "$NS_MASTER" "$ptgraph" run "$work/graph.yaml" --host master --no-table \
  --interface $MASTER_IP --peer $CLIENT_IP >"$work/master.log" 2>&1 &
pids+=($!)
master_pid=$!
ip netns exec "$NS_CLIENT" "$ptgraph" run "$work/graph.yaml" --host client1 --no-table \
  --interface $CLIENT_IP --peer $MASTER_IP >"$work/client.log" 2>&1 &
pids+=($!)

# Discovery: the master logs the client's first heartbeat.
if ! wait_for_line "$work/master.log" "host client1 joined"; then
  echo "multihost_test: FAILED: the master never heard from the client" >&2
  cat "$work/master.log" "$work/client.log" >&2
  exit 1
fi

bytes0=$(netns_client_bytes)
sleep "$seconds"
bytes1=$(netns_client_bytes)

kill -TERM "$master_pid"
wait "$master_pid" || true
for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
wait || true

wire=$((bytes1 - bytes0))
image_bytes=$((30 * 1920 * 1080 * 3 * seconds))
echo "multihost_test: veth bytes during ${seconds} s (both directions): $wire"
awk -v w="$wire" -v i="$image_bytes" \
  'BEGIN { printf "multihost_test: %.4f%% of the %d image bytes produced (limit 2%%)\n", 100 * w / i, i }'

status=0
if [ "$wire" -ge $((image_bytes / 50)) ]; then
  echo "multihost_test: FAILED: the LAN carried 2% or more of the image bytes" >&2
  status=1
fi
if [ ! -f "$report" ]; then
  echo "multihost_test: FAILED: the master wrote no frame report" >&2
  cat "$work/master.log" >&2
  exit 1
fi
received=$(sed -n 's/^    received: //p' "$report")
missing=$(sed -n 's/^    missing: //p' "$report")
echo "multihost_test: frames checked on the client and reported to the master: ${received:-0}, missing ${missing:-?}"
if [ "${received:-0}" -lt $((20 * seconds)) ] || [ "${missing:-1}" -ne 0 ]; then
  echo "multihost_test: FAILED: expected at least $((20 * seconds)) frame reports without gaps" >&2
  cat "$report" "$work/master.log" "$work/client.log" >&2
  status=1
fi

# The same graph with the checker on the master: refused before start, naming the topic.
sed 's|host: client1   # the checker|host: master   # the checker|' "$work/graph.yaml" >"$work/moved.yaml"
set +e
"$ptgraph" run "$work/moved.yaml" --host client1 >"$work/moved.log" 2>&1
moved=$?
set -e
if [ "$moved" -ne 2 ] || ! grep -q "camera/image" "$work/moved.log" ||
  grep -q "started [0-9]* component" "$work/moved.log"; then
  echo "multihost_test: FAILED: the graph with the image crossing hosts was not rejected (exit $moved)" >&2
  cat "$work/moved.log" >&2
  status=1
else
  echo "multihost_test: moving the checker to the master is rejected before start (exit 2)"
fi
exit $status
