# Sourced by the multihost test and the veth benchmark: two network namespaces joined by a veth
# pair (../shared/DEPENDENCIES.md, last section), master 10.231.0.1, client 10.231.0.2.
#
#   netns_pair_check          exits 77 (skipped) unless root with `ip` and namespaces allowed
#   netns_pair_up TAG         creates ptg_m_TAG / ptg_c_TAG and the veth ptgmTAG / ptgcTAG
#   netns_pair_down           deletes them (also on failure: call it from an EXIT trap)
#   netns_session TAG         netns_pair_check + netns_pair_up, a scratch folder $work, and an
#                             EXIT trap that kills the processes in $pids, deletes the
#                             namespaces and the folder
#   netns_client_bytes        tx + rx bytes of the client's veth end so far
# Sets NS_MASTER, NS_CLIENT, VETH_CLIENT, MASTER_IP, CLIENT_IP.

MASTER_IP=10.231.0.1
CLIENT_IP=10.231.0.2

netns_pair_check() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "$0: SKIPPED: needs root to create network namespaces" >&2
    exit 77
  fi
  if ! command -v ip >/dev/null; then
    echo "$0: SKIPPED: 'ip' not found (apt-get install iproute2)" >&2
    exit 77
  fi
}

netns_pair_up() {
  NS_MASTER=ptg_m_$1
  NS_CLIENT=ptg_c_$1
  local veth_master=ptgm$1
  VETH_CLIENT=ptgc$1
  if ! ip netns add "$NS_MASTER" 2>/tmp/ptg_netns_$1.err; then
    echo "$0: SKIPPED: cannot create a network namespace: $(cat /tmp/ptg_netns_$1.err)" >&2
    rm -f /tmp/ptg_netns_$1.err
    exit 77
  fi
  rm -f /tmp/ptg_netns_$1.err
  ip netns add "$NS_CLIENT"
  ip link add "$veth_master" type veth peer name "$VETH_CLIENT"
  ip link set "$veth_master" netns "$NS_MASTER"
  ip link set "$VETH_CLIENT" netns "$NS_CLIENT"
  ip -n "$NS_MASTER" addr add $MASTER_IP/24 dev "$veth_master"
  ip -n "$NS_CLIENT" addr add $CLIENT_IP/24 dev "$VETH_CLIENT"
  ip -n "$NS_MASTER" link set "$veth_master" multicast on up
  ip -n "$NS_CLIENT" link set "$VETH_CLIENT" multicast on up
  ip -n "$NS_MASTER" link set lo up
  ip -n "$NS_CLIENT" link set lo up
}

netns_pair_down() {
  [ -n "${NS_MASTER:-}" ] && ip netns del "$NS_MASTER" 2>/dev/null
  [ -n "${NS_CLIENT:-}" ] && ip netns del "$NS_CLIENT" 2>/dev/null
  return 0
}

netns_session() {
  netns_pair_check
  work=$(mktemp -d)
  pids=()
  trap netns_session_end EXIT
  netns_pair_up "$1"
}

netns_session_end() {
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  netns_pair_down
  rm -rf "$work"
}

netns_client_bytes() {
  local d=/sys/class/net/$VETH_CLIENT/statistics
  echo $(($(ip netns exec "$NS_CLIENT" cat $d/tx_bytes) + $(ip netns exec "$NS_CLIENT" cat $d/rx_bytes)))
}

# Waits up to 10 s for TEXT in FILE.
wait_for_line() {
  for _ in $(seq 1 100); do
    grep -q "$2" "$1" && return 0
    sleep 0.1
  done
  return 1
}
