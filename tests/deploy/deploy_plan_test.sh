#!/usr/bin/env bash
# `ptgraph deploy GRAPH --inventory FILE plan` on the shipped demo graph: what goes where, and
# the Ansible files it writes, checked by Ansible's own tools (ansible-inventory --list reads
# the inventory back, ansible-playbook --syntax-check every playbook). Then bad input: each
# case exits non-zero with the host or file and the reason, and leaves the output directory
# as it was.
#
#   deploy_plan_test.sh PTGRAPH SOURCE_DIR
#
# Exits 77 (skipped) after the plan checks when ansible-core is not installed (tools/setup
# installs it), so that the playbooks' check is never counted as passed without Ansible.
set -euo pipefail

ptgraph=$(realpath "$1")
source_dir=$2
work=$(mktemp -d /tmp/ptg_deploy_plan.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$source_dir"

status=0
check() {
  local what=$1
  shift
  if "$@"; then echo "deploy_plan_test: ok: $what"; else echo "deploy_plan_test: FAILED: $what" >&2; status=1; fi
}

cat >"$work/inventory.yaml" <<'EOF'
hosts:
  master:  { address: 10.77.0.1, ssh: root@10.77.0.1 }
  client1: { address: 10.77.0.2, ssh: ptg@10.77.0.2 }
  client2: { address: 10.77.0.3, ssh: ptg@10.77.0.3 }
EOF
out=$work/out
"$ptgraph" deploy configs/graphs/demo.yaml --inventory "$work/inventory.yaml" -o "$out" plan \
  >"$work/plan.txt" 2>"$work/plan.err" || { cat "$work/plan.err" >&2; echo "deploy_plan_test: FAILED: plan exited $?" >&2; exit 1; }
cat "$work/plan.txt"
section() { awk -v h="$1" '$1 == h { on = 1; next } /^[a-z0-9]+ / && on && $1 != h { on = 0 } on' "$work/plan.txt"; }
check "client1 gets the scenario its camera reads" bash -c "$(declare -f section); work='$work'; section client1 | grep -q 'configs/scenarios/doorway.yaml  (kinect1.params.scenario'"
check "the master gets the zones file, not the scenario" \
  bash -c "$(declare -f section); work='$work'; section master | grep -q 'configs/zones/doorway.yaml  (counter.params.zones' && ! section master | grep -q scenarios/"
check "every host gets the graph and its calibration" \
  bash -c "[ \$(grep -c 'configs/calibration/doorway.yaml  (calibration' '$work/plan.txt') -eq 3 ] && [ \$(grep -c 'configs/graphs/demo.yaml  (graph file' '$work/plan.txt') -eq 3 ]"
for f in ansible.cfg inventory.yml check.yml push.yml up.yml down.yml restart.yml rollout.yml logs.yml preflight.yml \
  tasks/check.yml tasks/push.yml tasks/service.yml tasks/supervise.yml tasks/rollback.yml; do
  check "wrote $f" test -s "$out/$f"
done
"$ptgraph" deploy configs/graphs/demo.yaml --inventory "$work/inventory.yaml" -o "$out" --json plan \
  >"$work/plan.json" 2>/dev/null
check "--json: one object a host, in the graph's order" \
  bash -c "[ \"\$(node -e 'for (const l of require(\"fs\").readFileSync(process.argv[1], \"utf8\").trim().split(\"\\n\")) { const o = JSON.parse(l); console.log(o.host + \" \" + o.master + \" \" + o.files.length) }' '$work/plan.json' | tr '\n' ' ')\" = 'master true 3 client1 false 3 client2 false 3 ' ]"

# Bad input: exit status, the reason, and the output directory untouched.
touch "$out/marker"
expect_refusal() {
  local what=$1 want_status=$2 want_text=$3
  shift 3
  set +e
  "$ptgraph" deploy "$@" -o "$out" >"$work/bad.out" 2>"$work/bad.err"
  local got=$?
  set -e
  check "$what: exit $want_status (got $got), says '$want_text', writes nothing" \
    bash -c "[ $got -eq $want_status ] && grep -qF -- \"$want_text\" '$work/bad.err' && [ -f '$out/marker' ]"
}
grep -v client2 "$work/inventory.yaml" >"$work/no_client2.yaml"
expect_refusal "an inventory without a graph host" 2 "host 'client2' of graph 'demo' is not in the inventory" \
  configs/graphs/demo.yaml --inventory "$work/no_client2.yaml" plan
sed 's/, ssh: ptg@10.77.0.3//' "$work/inventory.yaml" >"$work/no_ssh.yaml"
expect_refusal "a host without an ssh target" 2 "host 'client2' has no ssh target" \
  configs/graphs/demo.yaml --inventory "$work/no_ssh.yaml" plan
mkdir -p "$work/rig/configs"
cp -r configs/graphs configs/calibration configs/scenarios "$work/rig/configs/"
(cd "$work/rig" && set +e && "$ptgraph" deploy configs/graphs/demo.yaml --inventory "$work/inventory.yaml" \
  -o "$out" plan >"$work/bad.out" 2>"$work/bad.err"; echo $? >"$work/bad.status")
check "a file a component reads is missing: exit 2 at the graph's line, writes nothing" \
  bash -c "[ \$(cat '$work/bad.status') -eq 2 ] && grep -q 'demo.yaml:[0-9]*:[0-9]*: error: components.counter.params.zones' '$work/bad.err' && [ -f '$out/marker' ]"
expect_refusal "a graph that does not validate" 2 "is invalid" configs/invalid/duplicate_key.yaml \
  --inventory "$work/inventory.yaml" plan
expect_refusal "no --inventory" 1 "--inventory FILE is required" configs/graphs/demo.yaml plan
expect_refusal "an unknown verb" 1 "unknown verb 'deploy'" configs/graphs/demo.yaml \
  --inventory "$work/inventory.yaml" deploy
expect_refusal "logs without a HOST" 1 "deploy logs: missing HOST" configs/graphs/demo.yaml \
  --inventory "$work/inventory.yaml" logs
expect_refusal "a HOST that is not the graph's" 1 "'client9' is not a host of graph demo (its hosts: master, client1, client2)" \
  configs/graphs/demo.yaml --inventory "$work/inventory.yaml" restart client9
expect_refusal "a HOST for a verb that acts on every host" 1 "deploy rollout: unexpected argument 'client1'" \
  configs/graphs/demo.yaml --inventory "$work/inventory.yaml" rollout client1
expect_refusal "a package of another name" 1 "expected a file named ptgraph_VERSION_ARCH.deb" \
  configs/graphs/demo.yaml --inventory "$work/inventory.yaml" --package "$work/inventory.yaml" plan

if ! command -v ansible-playbook >/dev/null || ! command -v ansible-inventory >/dev/null; then
  [ "$status" -eq 0 ] || exit "$status"
  echo "deploy_plan_test: SKIPPED: ansible-core not installed (tools/setup installs it): the playbooks are not checked"
  exit 77
fi
rm -f "$out/marker"
export ANSIBLE_NOCOLOR=1 ANSIBLE_LOCALHOST_WARNING=false ANSIBLE_INVENTORY_UNPARSED_WARNING=false
ansible-inventory -i "$out/inventory.yml" --list >"$work/inventory.json" 2>"$work/inventory.err" ||
  { cat "$work/inventory.err" >&2; status=1; }
check "ansible-inventory reads the hosts, groups and files back" \
  node -e '
    const inv = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const hv = inv._meta.hostvars;
    const ok = inv.ptgraph_master.hosts.join() === "master" &&
      inv.ptgraph_clients.hosts.join() === "client1,client2" &&
      hv.client1.ansible_host === "10.77.0.2" && hv.client1.ansible_user === "ptg" &&
      hv.client1.ansible_become === true && hv.master.ansible_become === undefined &&
      hv.client1.ptgraph_files.includes("configs/scenarios/doorway.yaml") &&
      !hv.master.ptgraph_files.includes("configs/scenarios/doorway.yaml") &&
      hv.master.ptgraph_release.startsWith(hv.master.ptgraph_version + "-");
    if (!ok) { console.error(JSON.stringify(inv, null, 1)); process.exit(1); }' "$work/inventory.json"
for playbook in check push up down restart rollout logs preflight; do
  check "ansible-playbook --syntax-check $playbook.yml" \
    bash -c "ansible-playbook --syntax-check -i '$out/inventory.yml' '$out/$playbook.yml' >'$work/syntax.log' 2>&1 || { cat '$work/syntax.log'; false; }"
done
[ "$status" -eq 0 ] && echo "deploy_plan_test: passed"
exit "$status"
