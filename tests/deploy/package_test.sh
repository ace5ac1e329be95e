#!/usr/bin/env bash
# The Debian package in a clean Debian 12 root: builds it from BUILD_DIR with cpack, makes a
# minimal root with debootstrap (the host's apt sources and package cache, so what the host
# already downloaded is not fetched again), installs the package there with
# `apt-get install ./ptgraph_*.deb`, and asserts that the binaries run from their run-time
# dependencies alone: --version names the package's revision, validate accepts the shipped demo
# graph and refuses a broken one with FILE:LINE, selfcheck passes messages between two
# processes over Fast DDS, and the shipped demo graph runs. Checks the man pages and the
# systemd unit (`systemd-analyze verify --root`: systemd is not PID 1 on these machines, so the
# unit is verified, not started). Then purges the package and asserts that none of its files,
# its user or its state directory is left.
#
#   package_test.sh BUILD_DIR SOURCE_DIR
#
# Exits 77 (skipped, with the reason) when not root or without debootstrap. The clean root is
# kept as a tarball in BUILD_DIR/package_test, so that a rerun on the same machine skips
# debootstrap; the root the package goes into is new each run.
set -euo pipefail

build_dir=$(realpath "$1")
source_dir=$(realpath "$2")
cache=$build_dir/package_test

skip() {
  echo "package_test: SKIPPED: $*"
  exit 77
}
fail() {
  echo "package_test: FAILED: $*" >&2
  exit 1
}
[ "$(id -u)" -eq 0 ] || skip "needs root (debootstrap, chroot)"
command -v debootstrap >/dev/null || skip "debootstrap not installed (tools/setup installs it)"
command -v cpack >/dev/null || skip "cpack not found"

# shellcheck source=../../tools/test_roots.sh
source "$source_dir/tools/test_roots.sh"
TEST_NAME=package_test
work=$(mktemp -d /tmp/ptg_package.XXXXXX)
root=$work/root
cleanup() {
  root_unmount
  rm -rf --one-file-system "$work"
}
trap cleanup EXIT

echo "package_test: building the package"
cpack --config "$build_dir/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log" >&2; fail "cpack failed"; }
deb=$(ls "$work"/deb/ptgraph_*.deb)
version=$(dpkg-deb --field "$deb" Version)
echo "package_test: $(basename "$deb"), $(du -h "$deb" | cut -f1), version $version"

clean_root_tar "$cache" "$work/debootstrap.log" || fail "debootstrap failed"
mkdir -p "$root"
echo "package_test: clean root from $cache/clean_root.tar"
tar -C "$root" -xf "$cache/clean_root.tar"
root_mounts "$root"
in_root() { chroot_run "$root" "$@"; }

cp "$deb" "$root/tmp/"
echo "package_test: apt-get install ./$(basename "$deb")"
start=$SECONDS
in_root apt-get update -q >"$work/update.log" 2>&1 || { cat "$work/update.log" >&2; fail "apt-get update in the root failed"; }
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  "/tmp/$(basename "$deb")" >"$work/install.log" 2>&1 ||
  { tail -40 "$work/install.log" >&2; fail "apt-get install ./$(basename "$deb") failed"; }
added=$(grep -c '^Setting up ' "$work/install.log" || true)
echo "package_test: installed with $added packages in $((SECONDS - start)) s"
in_root dpkg -L ptgraph | sort >"$work/paths"
while read -r path; do
  if [ -f "$root$path" ] && [ ! -L "$root$path" ]; then echo "$path"; fi
done <"$work/paths" >"$work/files"

status=0
check() {
  local what=$1
  shift
  if "$@"; then echo "package_test: ok: $what"; else echo "package_test: FAILED: $what" >&2; status=1; fi
}

revision=${version#*+g}
revision=${revision//./-}
in_root ptgraph --version >"$work/version" 2>&1 || true
check "ptgraph --version names $revision: $(cat "$work/version")" grep -q "($revision, Release)" "$work/version"
for tool in ptsim pteval ptfloor; do
  check "$tool --help runs" bash -c "chroot '$root' $tool --help | grep -q '^NAME'"
done
check "validate accepts the shipped demo graph" \
  in_root sh -c 'cd /usr/share/ptgraph && ptgraph validate configs/graphs/demo.yaml'
printf 'graph: broken\nhosts: [master]\ncomponents:\n  t: { type: tracker.nosuch, host: master }\n' \
  >"$root/tmp/broken.yaml"
set +e
in_root ptgraph validate /tmp/broken.yaml >"$work/broken.log" 2>&1
broken_status=$?
set -e
check "validate refuses an unknown type with exit 2 and FILE:LINE (got $broken_status)" \
  bash -c "[ $broken_status -eq 2 ] && grep -q '/tmp/broken.yaml:4:' '$work/broken.log'"
check "selfcheck: Fast DDS between two processes" \
  bash -c "chroot '$root' ptgraph selfcheck --messages 50 >'$work/selfcheck.log' 2>&1"
check "the shipped demo graph runs for 6 s and the tracker gets detections" \
  bash -c "chroot '$root' sh -c 'cd /tmp && cp -r /usr/share/ptgraph/configs . &&
             ptgraph run configs/graphs/demo.yaml --local --duration 6 --no-table' >'$work/run.log' 2>&1 &&
           grep -Eq 'tracker: [0-9]+ messages, [1-9][0-9]* detections' '$work/run.log'"
check "the ptgraph user and its state directory" \
  bash -c "chroot '$root' getent passwd ptgraph >/dev/null &&
           [ \"\$(chroot '$root' stat -c %U:%a /var/lib/ptgraph)\" = ptgraph:750 ]"
for tool in ptgraph ptsim pteval ptfloor; do
  page=$root/usr/share/man/man1/$tool.1.gz
  check "man page $tool.1 renders without warnings" \
    bash -c "[ -f '$page' ] && zcat '$page' | groff -man -Tutf8 -ww -z 2>&1 | (! grep -q .) &&
             MANWIDTH=100 man -l '$page' 2>/dev/null | grep -q '^SYNOPSIS'"
done
check "ptgraph.1 has the manual's commands" bash -c "zcat '$root/usr/share/man/man1/ptgraph.1.gz' | grep -q '^\\\\fBspy hosts'"
if command -v systemd-analyze >/dev/null; then
  check "systemd-analyze verify --root ptgraph@demo.service" \
    bash -c "systemd-analyze verify --man=no --root='$root' ptgraph@demo.service \
               >'$work/verify.log' 2>&1 ||
             { cat '$work/verify.log'; false; }"
else
  echo "package_test: systemd-analyze not installed: the unit is not verified"
fi
[ "$status" -eq 0 ] || { for f in selfcheck run verify; do [ -f "$work/$f.log" ] && tail -20 "$work/$f.log"; done; }

echo "package_test: apt-get purge ptgraph"
in_root env DEBIAN_FRONTEND=noninteractive apt-get purge -y -q ptgraph >"$work/purge.log" 2>&1 ||
  { tail -20 "$work/purge.log" >&2; fail "apt-get purge ptgraph failed"; }
left=0
while read -r path; do
  [ -e "$root$path" ] || continue
  echo "package_test: left after purge: $path" >&2
  left=$((left + 1))
done <"$work/files"
check "purge leaves none of its $(wc -l <"$work/files") files" [ "$left" -eq 0 ]
for dir in /usr/share/ptgraph /usr/share/doc/ptgraph /var/lib/ptgraph; do
  check "purge removes $dir" bash -c "[ ! -e '$root$dir' ] || { ls -la '$root$dir'; false; }"
done
check "purge removes the ptgraph user" bash -c "! chroot '$root' getent passwd ptgraph >/dev/null"
check "dpkg no longer knows ptgraph" bash -c "! chroot '$root' dpkg -s ptgraph >/dev/null 2>&1"

[ "$status" -eq 0 ] && echo "package_test: passed"
exit "$status"
