# Sourced by the package and deploy tests: clean Debian 12 roots made with debootstrap, kept as
# caches in a folder of the build tree so that a rerun on the same machine does not make them
# again. Needs root.
#
#   clean_root_tar CACHE LOG       CACHE/clean_root.tar: debootstrap --variant=minbase
#                                  --include=systemd bookworm with the host's apt sources and
#                                  settings (about 1.5 min the first time)
#   host_base_root CACHE DEB LOG   CACHE/host_base: that root with what a rig's machine has
#                                  (openssh-server, python3 for Ansible, daemon, chrony,
#                                  iproute2, procps) and DEB's run-time dependencies, but not
#                                  DEB: a test host installs it from there without a network.
#                                  Made again when DEB's Depends change
#   root_mounts ROOT               /proc, /dev, the host's apt cache and resolv.conf in ROOT
#                                  for a chroot, recorded in ROOT_MOUNTS
#   root_unmount                   unmounts what root_mounts mounted
#   chroot_run ROOT CMD...         CMD in ROOT with a clean environment
# Writes its progress to stdout as "NAME: ..." with NAME=${TEST_NAME:-test}.

ROOT_MOUNTS=()

clean_root_tar() {
  local cache=$1 log=$2 root start
  mkdir -p "$cache"
  [ -f "$cache/clean_root.tar" ] && return 0
  root=$cache/clean_root.new
  rm -rf --one-file-system "$root"
  mkdir -p "$root"
  # systemd too, as on the rig's machines: units are verified against the root's own units.
  echo "${TEST_NAME:-test}: debootstrap --variant=minbase --include=systemd bookworm (a few minutes)"
  start=$SECONDS
  if ! debootstrap --variant=minbase --include=systemd --cache-dir=/var/cache/apt/archives \
    bookworm "$root" http://deb.debian.org/debian >"$log" 2>&1; then
    tail -30 "$log" >&2
    return 1
  fi
  echo "${TEST_NAME:-test}: debootstrap took $((SECONDS - start)) s"
  # The host's apt sources (bookworm, its updates and security) and settings: the root resolves
  # the same versions the package was built against.
  rm -f "$root/etc/apt/sources.list"
  cp /etc/apt/sources.list.d/*.sources "$root/etc/apt/sources.list.d/" 2>/dev/null || true
  if [ -f /etc/apt/sources.list ]; then cp /etc/apt/sources.list "$root/etc/apt/"; fi
  cp /etc/apt/apt.conf.d/99* "$root/etc/apt/apt.conf.d/" 2>/dev/null || true
  tar -C "$root" -cf "$cache/clean_root.tar.new" .
  mv "$cache/clean_root.tar.new" "$cache/clean_root.tar"
  rm -rf --one-file-system "$root"
}

root_mounts() {
  local root=$1
  mount -t proc proc "$root/proc"
  ROOT_MOUNTS+=("$root/proc")
  local pair src dst
  for pair in /dev:/dev /dev/shm:/dev/shm /var/cache/apt/archives:/var/cache/apt/archives; do
    src=${pair%%:*}
    dst=$root${pair#*:}
    mkdir -p "$dst"
    mount --bind "$src" "$dst"
    ROOT_MOUNTS+=("$dst")
  done
  cp /etc/resolv.conf "$root/etc/resolv.conf"
}

root_unmount() {
  local i
  for ((i = ${#ROOT_MOUNTS[@]} - 1; i >= 0; i--)); do umount -l "${ROOT_MOUNTS[i]}" 2>/dev/null || true; done
  ROOT_MOUNTS=()
}

chroot_run() {
  local root=$1
  shift
  chroot "$root" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LC_ALL=C.UTF-8 \
    DEBIAN_FRONTEND=noninteractive "$@"
}

HOST_BASE_PACKAGES=(openssh-server python3 daemon chrony iproute2 procps)

host_base_root() {
  local cache=$1 deb=$2 log=$3 stamp root start
  stamp="$(printf '%s\n' "${HOST_BASE_PACKAGES[@]}")
$(dpkg-deb --field "$deb" Depends)"
  if [ -f "$cache/host_base.stamp" ] && [ "$(cat "$cache/host_base.stamp")" = "$stamp" ]; then
    return 0
  fi
  clean_root_tar "$cache" "$log" || return 1
  echo "${TEST_NAME:-test}: making the test hosts' root (${HOST_BASE_PACKAGES[*]} and the package's dependencies)"
  start=$SECONDS
  rm -f "$cache/host_base.stamp"
  rm -rf --one-file-system "$cache/host_base"
  root=$cache/host_base
  mkdir -p "$root"
  tar -C "$root" -xf "$cache/clean_root.tar"
  root_mounts "$root"
  cp "$deb" "$root/tmp/ptgraph.deb"
  local ok=0
  {
    chroot_run "$root" apt-get update -q &&
      chroot_run "$root" apt-get install -y -q --no-install-recommends "${HOST_BASE_PACKAGES[@]}" &&
      chroot_run "$root" apt-get install -y -q --no-install-recommends /tmp/ptgraph.deb &&
      chroot_run "$root" apt-get purge -y -q ptgraph
  } >"$log" 2>&1 || ok=1
  rm -f "$root/tmp/ptgraph.deb" "$root/etc/resolv.conf"
  root_unmount
  if [ "$ok" -ne 0 ]; then
    tail -30 "$log" >&2
    return 1
  fi
  printf '%s' "$stamp" >"$cache/host_base.stamp"
  echo "${TEST_NAME:-test}: the test hosts' root took $((SECONDS - start)) s"
}
