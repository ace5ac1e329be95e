# Sourced by the deploy tests: three machines (master, client1, client2) on one LAN with roots
# and sshds of their own (tools/netns_lan.sh over tools/test_roots.sh's host root), the package
# built from BUILD_DIR (and the same package as a later version, for upgrades and rollbacks),
# and a rig folder on this machine (the shipped configs, an inventory) as the working
# directory. The caller sets TEST_NAME and, for another graph than the demo, RIG_GRAPH (a path
# in the rig folder, written by RIG_PREPARE, a function run there before anything else), and
# passes its arguments: PTGRAPH SOURCE_DIR BUILD_DIR.
#
# Sets: ptgraph, work, rig, deb, deb2, version, version2, names, graph, graph_name, status.
# Functions: say, check WHAT CMD..., fail WHY, deploy ARGS..., spy_check ARGS...,
# expect LOG EXPECTED TEXT ARGS... (deploy ARGS, its exit and a text of its output), untouched I,
# all_untouched, wait_check STATUS LIMIT WHAT, host_pid I, current_of I, installed_of I,
# write_inventory [CLIENT2_ADDRESS]; and lan_* of tools/netns_lan.sh.
# Exits 77 (skipped, with the reason) when not root or without a tool it needs.

ptgraph=$(realpath "$1")
source_dir=$(realpath "$2")
build_dir=$(realpath "$3")

skip() {
  echo "$TEST_NAME: SKIPPED: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "needs root (network namespaces, chroot, mounts)"
for tool in ip ssh ssh-keygen ansible-playbook debootstrap cpack unshare nsenter; do
  command -v "$tool" >/dev/null || skip "'$tool' not found (bash tools/setup installs it)"
done

# shellcheck source=../../tools/test_roots.sh
source "$source_dir/tools/test_roots.sh"
# shellcheck source=../../tools/netns_lan.sh
source "$source_dir/tools/netns_lan.sh"

work=$(mktemp -d /tmp/ptg_deploy.XXXXXX)
cleanup() {
  cd /
  lan_down
  rm -rf --one-file-system "$work"
}
trap cleanup EXIT
trap 'exit 143' TERM INT

say() { echo "$TEST_NAME: $*"; }
status=0
check() {
  local what=$1
  shift
  if "$@"; then say "ok: $what"; else say "FAILED: $what" >&2; status=1; fi
}
fail() {
  say "FAILED: $*" >&2
  for f in "$work"/*.log "$work"/host_*/root/var/lib/ptgraph/*/ptgraph.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -25 "$f" >&2; }
  done
  exit 1
}

# The package, and the same package as a later version (its control file's Version changed):
# an upgrade and a rollback to go back from.
say "building the package"
cpack --config "$build_dir/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1 ||
  fail "cpack failed"
deb=$(ls "$work"/deb/ptgraph_*.deb)
version=$(dpkg-deb --field "$deb" Version)
version2=$version.r2
dpkg-deb -R "$deb" "$work/deb2_tree"
sed -i "s/^Version: .*/Version: $version2/" "$work/deb2_tree/DEBIAN/control"
deb2=$work/deb/ptgraph_${version2}_amd64.deb
dpkg-deb --root-owner-group -b "$work/deb2_tree" "$deb2" >/dev/null
rm -rf "$work/deb2_tree"
say "packages $version and $version2"

host_base_root "$build_dir/package_test" "$deb" "$work/base.log" || fail "the hosts' root"
lan_up "$$" 3 "$build_dir/package_test/host_base"
for i in 0 1 2; do lan_boot "$i" || fail "machine $i does not boot"; done
lan_ansible_env
names=(master client1 client2)
say "machines ${LAN_ADDR[*]} answer over ssh; this machine is $LAN_SELF"

# The rig's folder on the operator's machine: the shipped configs and an inventory.
rig=$work/rig
mkdir -p "$rig"
cp -r "$source_dir/configs" "$rig/configs"
rm -rf "$rig/configs/invalid"
cd "$rig"
if declare -F RIG_PREPARE >/dev/null; then RIG_PREPARE; fi
write_inventory() { # [ADDRESS_OF_CLIENT2]
  {
    echo "hosts:"
    for i in 0 1 2; do
      local address=${LAN_ADDR[i]}
      [ "$i" -eq 2 ] && [ -n "${1:-}" ] && address=$1
      echo "  ${names[i]}: { address: $address, ssh: root@${LAN_ADDR[i]} }"
    done
  } >inventory.yaml
}
write_inventory
graph=${RIG_GRAPH:-configs/graphs/demo.yaml}
graph_name=$(sed -n 's/^graph: *//p' "$graph" | head -1)
deploy() { "$ptgraph" deploy "$graph" --inventory inventory.yaml --interface "$LAN_SELF" "$@"; }
spy_check() { "$ptgraph" spy check "$graph" --inventory inventory.yaml --interface "$LAN_SELF" "$@"; }

# deploy VERB... expecting exit EXPECTED and TEXT in its output; its output in $work/LOG.log.
expect() { # LOG EXPECTED TEXT ARGS...
  local log=$work/$1.log expected=$2 text=$3 rc=0 start=$SECONDS
  shift 3
  deploy "$@" >"$log" 2>&1 || rc=$?
  if [ "$rc" -ne "$expected" ]; then
    tail -40 "$log" >&2
    fail "deploy $* exited $rc, expected $expected"
  fi
  grep -q -- "$text" "$log" || { tail -40 "$log" >&2; fail "deploy $*: no '$text' in its output"; }
  say "deploy $* -> exit $rc in $((SECONDS - start)) s"
}
# Nothing of ptgraph on machine I: no package, no state directory.
untouched() {
  ! lan_in "$1" dpkg-query -W ptgraph >/dev/null 2>&1 && ! lan_in "$1" test -e /var/lib/ptgraph
}
all_untouched() { untouched 0 && untouched 1 && untouched 2; }
# Seconds until spy check exits with STATUS, at most LIMIT; fails the test after that.
wait_check() { # STATUS LIMIT WHAT
  local start=$SECONDS rc
  while :; do
    rc=0
    spy_check --wait 2 >"$work/check.log" 2>&1 || rc=$?
    if [ "$rc" -eq "$1" ]; then say "spy check: exit $rc ($3) after $((SECONDS - start)) s"; return 0; fi
    [ $((SECONDS - start)) -lt "$2" ] || { cat "$work/check.log" >&2; fail "spy check: not exit $1 ($3) within $2 s"; }
  done
}
# daemon(1) names its client "ptgraph.GRAPH: /usr/bin/ptgraph run ...".
host_pid() { lan_in "$1" pgrep -u ptgraph -f "^ptgraph.$graph_name: /usr/bin/ptgraph run" || true; }
current_of() { lan_in "$1" readlink "/var/lib/ptgraph/$graph_name/current" || true; }
installed_of() { lan_in "$1" dpkg-query -W -f='${Version}' ptgraph 2>/dev/null || true; }

