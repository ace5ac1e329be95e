# Sourced by the deploy tests: N machines on one LAN, each a network namespace with a Linux
# root of its own and its own sshd, so that Ansible reaches them over ssh as it reaches a rig's
# machines. The LAN is a bridge in this (the control machine's) namespace; each machine has
# eth0 on it. Needs root.
#
#   lan_up TAG N BASE      bridge ptb_TAG (10.234.0.254/24, this machine's address on the LAN)
#                          and machines 0..N-1: namespace ptl_TAG_I, eth0 at 10.234.0.(I+1),
#                          their root an overlay over BASE (a root from host_base_root in
#                          tools/test_roots.sh) at $work/host_I/root, the test's key in root's
#                          authorized_keys. Sets LAN_NS[I], LAN_ADDR[I], LAN_ROOT[I], LAN_KEY
#                          (the private key), LAN_SELF (this machine's address)
#   lan_net_up TAG N       the bridge and the namespaces only, for processes run in them with
#                          `ip netns exec ${LAN_NS[I]}` (machines without roots of their own)
#   lan_boot I             starts machine I: in new mount, PID and UTS namespaces (its hostname
#                          hostI), /proc, /dev, a
#                          /dev/shm and /run of its own, then sshd as its PID 1 (killing that
#                          process powers the machine off)
#   lan_halt I             powers machine I off (its sshd and all its processes)
#   lan_in I CMD...        CMD inside machine I (its namespaces and root), as root
#   lan_ansible_env        exports what Ansible needs to reach the machines with LAN_KEY
#   lan_down               halts every machine, deletes namespaces and bridge, unmounts roots
#   lan_degrade I PERCENT MS
#                          machine I's link loses PERCENT % of its packets at random and
#                          delays each by MS ms, both ways (0 0: a clean link again), with
#                          tc netem where the kernel has it. Without sch_netem only the loss
#                          is made: a classic BPF filter on tc's clsact hook (cls_bpf, direct
#                          action) that draws the kernel's per-packet random number and drops
#                          the packet when it is below PERCENT % of 2^32; no delay (sch_fq,
#                          the other way to hold packets back, is missing too). Sets
#                          LAN_DEGRADED_WITH to "netem" or "bpf"; `lan_dropped I` prints how
#                          many packets it dropped both ways
# Other link faults: `ip netns exec ${LAN_NS[I]} tc qdisc ... dev eth0` (tbf caps a rate) or
# `ip link set dev ptv_TAG_I down` on this side.

LAN_NS=()
LAN_ADDR=()
LAN_ROOT=()
LAN_PID=()
LAN_SELF=10.234.0.254

lan_net_up() {
  LAN_TAG=$1
  local n=$2 i
  LAN_BRIDGE=ptb_$1
  ip link add "$LAN_BRIDGE" type bridge
  ip addr add "$LAN_SELF/24" dev "$LAN_BRIDGE"
  ip link set "$LAN_BRIDGE" up
  for ((i = 0; i < n; i++)); do
    LAN_NS[i]=ptl_${1}_$i
    LAN_ADDR[i]=10.234.0.$((i + 1))
    ip netns add "${LAN_NS[i]}"
    ip link add "ptv_${1}_$i" type veth peer name eth0 netns "${LAN_NS[i]}"
    ip link set "ptv_${1}_$i" master "$LAN_BRIDGE" up
    ip -n "${LAN_NS[i]}" addr add "${LAN_ADDR[i]}/24" dev eth0
    ip -n "${LAN_NS[i]}" link set eth0 multicast on up
    ip -n "${LAN_NS[i]}" link set lo up
  done
}

lan_up() {
  local n=$2 base=$3 i
  lan_net_up "$1" "$n"
  LAN_KEY=$work/lan_key
  ssh-keygen -q -t ed25519 -N '' -C "ptgraph deploy test" -f "$LAN_KEY"
  for ((i = 0; i < n; i++)); do
    local h=$work/host_$i
    mkdir -p "$h/upper" "$h/overlay_work" "$h/root"
    mount -t overlay overlay -o "lowerdir=$base,upperdir=$h/upper,workdir=$h/overlay_work" "$h/root"
    LAN_ROOT[i]=$h/root
    printf 'host%d\n' "$i" >"$h/root/etc/hostname"
    mkdir -p -m 0700 "$h/root/root/.ssh"
    install -m 0600 "$LAN_KEY.pub" "$h/root/root/.ssh/authorized_keys"
  done
}

lan_boot() {
  local i=$1 root=${LAN_ROOT[$1]}
  # The machine's mounts live in its own mount namespace and vanish with it.
  ip netns exec "${LAN_NS[i]}" unshare --mount --pid --uts --fork --propagation private \
    bash -c '
      root=$1
      hostname "$(cat "$root/etc/hostname")"
      mount -t proc proc "$root/proc"
      mount -t sysfs sysfs "$root/sys"
      mount --bind /dev "$root/dev"
      mount -t tmpfs -o mode=1777,size=256m shm "$root/dev/shm"
      mount -t devpts -o newinstance,ptmxmode=0666 devpts "$root/dev/pts" 2>/dev/null || true
      mount -t tmpfs -o mode=0755 run "$root/run"
      mkdir -p "$root/run/sshd"
      exec chroot "$root" /usr/sbin/sshd -D -e -o UseDNS=no
    ' lan_machine "$root" >"$work/host_$i/sshd.log" 2>&1 &
  LAN_PID[i]=$!
  local _
  for _ in $(seq 1 100); do
    if ssh -n -i "$LAN_KEY" -o BatchMode=yes -o StrictHostKeyChecking=no \
      -o UserKnownHostsFile=/dev/null -o ConnectTimeout=1 -o LogLevel=ERROR \
      "root@${LAN_ADDR[i]}" true 2>/dev/null; then
      return 0
    fi
    sleep 0.1
  done
  echo "lan: machine $i (${LAN_ADDR[i]}) does not answer over ssh:" >&2
  cat "$work/host_$i/sshd.log" >&2
  return 1
}

lan_halt() {
  local pid=${LAN_PID[$1]:-}
  [ -n "$pid" ] || return 0
  # `unshare --fork` waits for the machine's PID 1; killing that one ends every process of it.
  pkill -KILL -P "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  LAN_PID[$1]=
}

lan_in() {
  local i=$1
  shift
  local init
  init=$(pgrep -P "${LAN_PID[i]}" | head -1)
  nsenter -t "$init" -n -m -p -u -r -w env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root \
    LC_ALL=C.UTF-8 "$@"
}

lan_ansible_env() {
  export ANSIBLE_PRIVATE_KEY_FILE=$LAN_KEY
  export ANSIBLE_HOST_KEY_CHECKING=False
  export ANSIBLE_SSH_ARGS="-o ControlMaster=auto -o ControlPersist=60s -o ControlPath=$work/ssh-%C -o UserKnownHostsFile=/dev/null -o LogLevel=ERROR -o ConnectTimeout=3"
  export ANSIBLE_LOCAL_TEMP=$work/ansible_tmp
  export ANSIBLE_NOCOLOR=1
}

# tc on one end of machine I's link: its eth0 (what it sends) or the bridge port on this side
# (what it gets).
lan_end_tc() { # I eth0|port TC-ARGS...
  local i=$1 end=$2
  shift 2
  if [ "$end" = eth0 ]; then
    ip netns exec "${LAN_NS[$i]}" tc "${@/@DEV@/eth0}"
  else
    tc "${@/@DEV@/ptv_${LAN_TAG}_$i}"
  fi
}

lan_degrade() { # I PERCENT MS
  local threshold end
  threshold=$(awk -v p="$2" -v d="$3" 'BEGIN { if (!(p >= 0 && p <= 100 && d >= 0)) exit 1
    printf "%.0f", p / 100 * 4294967296 }') ||
    { echo "lan_degrade: '$2' '$3': a loss in % (0..100) and a delay in ms expected" >&2; return 1; }
  for end in eth0 port; do
    lan_end_tc "$1" $end qdisc del dev @DEV@ root 2>/dev/null || true
    lan_end_tc "$1" $end qdisc del dev @DEV@ clsact 2>/dev/null || true
  done
  [ "$threshold" = 0 ] && [ "$3" = 0 ] && return 0
  LAN_DEGRADED_WITH=netem
  for end in eth0 port; do
    lan_end_tc "$1" $end qdisc add dev @DEV@ root netem delay "$3ms" loss "$2%" 2>/dev/null ||
      { LAN_DEGRADED_WITH=bpf; break; }
  done
  [ "$LAN_DEGRADED_WITH" = netem ] && return 0
  lan_end_tc "$1" eth0 qdisc del dev @DEV@ root 2>/dev/null || true
  for end in eth0 port; do
    lan_end_tc "$1" $end qdisc add dev @DEV@ clsact
    # ld rand; jge THRESHOLD ? pass : drop. The returns are TC_ACT_OK (0) and TC_ACT_SHOT (2).
    lan_end_tc "$1" $end filter add dev @DEV@ egress bpf da \
      bytecode "4,32 0 0 4294963256,53 0 1 $threshold,6 0 0 0,6 0 0 2"
  done
}

lan_dropped() { # I: the packets lan_degrade dropped, both ways
  local total=0 n end
  for end in eth0 port; do
    n=$(lan_end_tc "$1" $end -s qdisc show dev @DEV@ |
      awk '/qdisc (clsact|netem)/ { f = 1 } f && /dropped/ { sub(/.*dropped /, ""); sub(/,.*/, ""); print; exit }')
    total=$((total + ${n:-0}))
  done
  echo "$total"
}

lan_down() {
  local i
  for i in "${!LAN_NS[@]}"; do
    lan_halt "$i"
    ip netns del "${LAN_NS[i]}" 2>/dev/null || true
    [ -n "${LAN_ROOT[i]:-}" ] && umount -l "${LAN_ROOT[i]}" 2>/dev/null
    true
  done
  [ -n "${LAN_BRIDGE:-}" ] && ip link del "$LAN_BRIDGE" 2>/dev/null
  return 0
}
