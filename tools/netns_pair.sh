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
# Sets NS_MASTER, NS_CLIENT, VETH_CLIENT, MASTER_IP, CLIENT_IP. Three hosts: netns_mesh_up, below.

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

# Three hosts in a full mesh (the spy test): namespaces ptg_0_TAG (master), ptg_1_TAG (client1),
# ptg_2_TAG (client2); each pair of hosts on a veth pair of its own, 10.233.K.0/24 (K = 1 for
# 0-1, 2 for 0-2, 3 for 1-2; the lower host .1), and /32 routes so that every address of a host
# is reached over the link to it: each veth's counters are exactly one host pair's traffic.
#
#   netns_mesh_up TAG      creates them; MESH_NS[i], MESH_ADDRS[i] (space-separated),
#                          MESH_PEERS[i] (the others' addresses on shared links), MESH_ADDRESS[i]
#                          (host i's first address: the one it uses, as a machine with one LAN
#                          interface does; a reader on two addresses would get each sample twice)
#   mesh_net I             `ptgraph run`'s --interface and --peer options for host I
#   mesh_demo SOURCE_DIR   configs/demo.yaml in $work as demo.yaml, its relative paths
#                          (scenario, calibration, report/) resolving there; cd's there
#   netns_mesh_session TAG netns_pair_check + netns_mesh_up, a scratch folder $work, and an EXIT
#                          trap that kills the processes in $pids, deletes the namespaces and
#                          the folder
#   mesh_tx_bytes I J      bytes host I sent to host J so far
#   netns_mesh_down        deletes them
MESH_NS=()
MESH_ADDRS=()
MESH_PEERS=()
MESH_ADDRESS=()
mesh_link() { # I J -> K
  case "$1$2" in 01 | 10) echo 1 ;; 02 | 20) echo 2 ;; *) echo 3 ;; esac
}
mesh_addr() { # I J -> I's address on the link to J
  local k
  k=$(mesh_link "$1" "$2")
  if [ "$1" -lt "$2" ]; then echo "10.233.$k.1"; else echo "10.233.$k.2"; fi
}
mesh_dev() { echo "pt$MESH_TAG$1$2"; }

netns_mesh_up() {
  MESH_TAG=$1
  local i j
  for i in 0 1 2; do
    MESH_NS[i]=ptg_${i}_$1
    if ! ip netns add "${MESH_NS[i]}" 2>/tmp/ptg_mesh_$1.err; then
      echo "$0: SKIPPED: cannot create a network namespace: $(cat /tmp/ptg_mesh_$1.err)" >&2
      rm -f /tmp/ptg_mesh_$1.err
      exit 77
    fi
    rm -f /tmp/ptg_mesh_$1.err
    ip -n "${MESH_NS[i]}" link set lo up
  done
  for i in 0 1 2; do
    for j in 0 1 2; do
      [ "$i" -lt "$j" ] || continue
      ip link add "$(mesh_dev "$i" "$j")" type veth peer name "$(mesh_dev "$j" "$i")"
      ip link set "$(mesh_dev "$i" "$j")" netns "${MESH_NS[i]}"
      ip link set "$(mesh_dev "$j" "$i")" netns "${MESH_NS[j]}"
      ip -n "${MESH_NS[i]}" addr add "$(mesh_addr "$i" "$j")/24" dev "$(mesh_dev "$i" "$j")"
      ip -n "${MESH_NS[j]}" addr add "$(mesh_addr "$j" "$i")/24" dev "$(mesh_dev "$j" "$i")"
      ip -n "${MESH_NS[i]}" link set "$(mesh_dev "$i" "$j")" multicast on up
      ip -n "${MESH_NS[j]}" link set "$(mesh_dev "$j" "$i")" multicast on up
    done
  done
  local o x
  for i in 0 1 2; do
    MESH_ADDRS[i]=""
    MESH_PEERS[i]=""
    for j in 0 1 2; do
      [ "$i" -ne "$j" ] || continue
      MESH_ADDRS[i]="${MESH_ADDRS[i]} $(mesh_addr "$i" "$j")"
      MESH_PEERS[i]="${MESH_PEERS[i]} $(mesh_addr "$j" "$i")"
    done
    MESH_ADDRESS[i]=$(mesh_addr "$i" $((i == 0 ? 1 : 0)))
  done
  # Host i reaches host o's address on o's link to x (x not i) over the i-o link.
  for i in 0 1 2; do
    for o in 0 1 2; do
      [ "$i" -ne "$o" ] || continue
      for x in 0 1 2; do
        [ "$x" -ne "$o" ] && [ "$x" -ne "$i" ] || continue
        ip -n "${MESH_NS[i]}" route add "$(mesh_addr "$o" "$x")/32" via "$(mesh_addr "$o" "$i")" \
          dev "$(mesh_dev "$i" "$o")"
      done
    done
  done
}

mesh_net() {
  local j
  printf -- '--interface %s ' "${MESH_ADDRESS[$1]}"
  for j in 0 1 2; do [ "$j" -eq "$1" ] || printf -- '--peer %s ' "${MESH_ADDRESS[$j]}"; done
}

mesh_demo() {
  cp "$1/configs/demo.yaml" "$work/demo.yaml"
  ln -s "$1/configs" "$work/configs"
  ln -s "$1/configs/calibration" "$work/calibration"
  mkdir -p "$work/report"
  cd "$work"
}

netns_mesh_session() {
  netns_pair_check
  work=$(mktemp -d)
  pids=()
  trap netns_mesh_session_end EXIT
  netns_mesh_up "$1"
}

netns_mesh_session_end() {
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  netns_mesh_down
  rm -rf "$work"
}

mesh_tx_bytes() {
  ip netns exec "${MESH_NS[$1]}" cat "/sys/class/net/$(mesh_dev "$1" "$2")/statistics/tx_bytes"
}

netns_mesh_down() {
  local ns
  for ns in "${MESH_NS[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  return 0
}
