# Shared by scripts/test-containers and scripts/test-arm64 (source it; bash only).
# A throw-away rootful podman: its own storage, run directory, network configuration
# and containers.conf under one temporary directory, removed at exit; and the Debian 12
# base image made with mmdebstrap from this machine's apt sources (no image registry).
#   podman_sandbox NAME    sets tmp, CONTAINERS_CONF and the array P (podman ...), traps EXIT
#   podman_base CACHE      imports localhost/debian:12 (CACHE=1: keep the tarball in build/containers)
# Callers define skip() and fail(), set keep=0|1 and here= (the repository root).

podman_sandbox() {
  [ "$(id -u)" = 0 ] || skip "needs root (rootful podman: rootless cannot create the networks here)"
  for c in podman mmdebstrap; do
    command -v "$c" > /dev/null || skip "$c is not installed (scripts/bootstrap installs it)"
  done
  tmp="$(mktemp -d "/var/tmp/uavrelay-$1.XXXXXX")"
  export CONTAINERS_CONF="$tmp/containers.conf"
  # This sandbox's needs (docs/deploy.md, "Containers"): runc, cgroupfs, explicit ulimits;
  # networks configured under $tmp, not in /etc/containers.
  cat > "$CONTAINERS_CONF" <<CONF
[containers]
log_driver = "k8s-file"
default_ulimits = ["nofile=16384:16384", "nproc=16384:16384"]
[engine]
events_logger = "file"
runtime = "runc"
cgroup_manager = "cgroupfs"
[network]
network_config_dir = "$tmp/networks"
CONF
  mkdir -p "$tmp/networks"
  P=(podman --root "$tmp/storage" --runroot "$tmp/run")
  trap podman_cleanup EXIT
}

podman_cleanup() {
  "${P[@]}" rm -af -t 1 > /dev/null 2>&1 || true
  if [ "${keep:-0}" = 1 ]; then echo "kept $tmp (images: podman --root $tmp/storage --runroot $tmp/run images)"; return; fi
  "${P[@]}" pod rm -af > /dev/null 2>&1 || true
  "${P[@]}" network prune -f > /dev/null 2>&1 || true
  "${P[@]}" volume prune -f > /dev/null 2>&1 || true
  "${P[@]}" system reset -f > /dev/null 2>&1 || true
  rm -rf "$tmp"
}

stamp() { echo "== $(date +%T) $*"; }

podman_base() {
  local tarball="$tmp/debian-12.tar"
  if [ "$1" = 1 ]; then tarball="$here/build/containers/debian-12.tar"; mkdir -p "$here/build/containers"; fi
  if [ ! -s "$tarball" ]; then
    local sources=/etc/apt/sources.list.d/debian.sources
    [ -f "$sources" ] || sources=/etc/apt/sources.list
    # (the format follows the file name: a .tar, written beside and renamed when complete)
    mmdebstrap --quiet --variant=apt bookworm "${tarball%.tar}.part.tar" "$sources" || fail "mmdebstrap"
    mv "${tarball%.tar}.part.tar" "$tarball"
  fi
  "${P[@]}" import -q "$tarball" localhost/debian:12 > /dev/null
}

# The arm64 packages from docker/Dockerfile.arm64 into DIR (log in DIR/build.log); the
# image localhost/uavrelay-cross:arm64 (its `cross` stage) stays for running them.
podman_cross_arm64() {
  local out="$1"
  mkdir -p "$out"
  rm -f "$out"/*.deb
  "${P[@]}" build --build-arg BASE=localhost/debian:12 -f "$here/docker/Dockerfile.arm64" --target packages \
    -o "type=local,dest=$tmp/export" "$here" > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; fail "podman build"; }
  "${P[@]}" build -q --build-arg BASE=localhost/debian:12 -f "$here/docker/Dockerfile.arm64" --target cross \
    -t localhost/uavrelay-cross:arm64 "$here" >> "$out/build.log" 2>&1 || fail "podman build --target cross"
  cp "$tmp"/export/out/*.deb "$out/"
}
