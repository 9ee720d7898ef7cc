# Shared by scripts/test-containers and scripts/test-arm64 (source it; bash only).
# A throw-away rootful podman: its own storage, run directory, network configuration
# and containers.conf under one temporary directory, removed at exit; and the Debian 12
# base image made with mmdebstrap from this machine's apt sources (no image registry).
#   podman_sandbox NAME    sets tmp, CONTAINERS_CONF and the array P (podman ...), traps EXIT
#   podman_base CACHE      imports localhost/debian:12 (CACHE=1: keep its tarball in the cache)
#   podman_cross_arm64 OUT the arm64 packages (CACHE=1: the cross image and ccache kept too)
# The cache outlives a clone (CI clones anew each run on the same machine) and is never
# needed for correctness: $UAVRELAY_CACHE_DIR, else /var/cache/uavrelay as root, else
# ${XDG_CACHE_HOME:-~/.cache}/uavrelay. Each image is keyed by a hash of everything it
# is made from (apt sources, mmdebstrap's version; the Dockerfile), so a change of any
# makes a new one; a stale one is never used. Two tests filling it at once take a lock.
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

uavrelay_cache_dir() {
  if [ -n "${UAVRELAY_CACHE_DIR:-}" ]; then echo "$UAVRELAY_CACHE_DIR"
  elif [ "$(id -u)" = 0 ]; then echo /var/cache/uavrelay
  else echo "${XDG_CACHE_HOME:-$HOME/.cache}/uavrelay"; fi
}
apt_sources() {
  local sources=/etc/apt/sources.list.d/debian.sources
  [ -f "$sources" ] || sources=/etc/apt/sources.list
  echo "$sources"
}
# The base image's key: the apt sources it is made from and mmdebstrap's version.
base_key() {
  { cat "$(apt_sources)"; echo "mmdebstrap --variant=apt bookworm"; mmdebstrap --version; } | sha256sum | cut -c1-16
}

podman_base() {
  local tarball="$tmp/debian-12.tar"
  if [ "$1" = 1 ]; then
    images="$(uavrelay_cache_dir)/images"
    mkdir -p "$images"
    tarball="$images/debian-12-$(base_key).tar"
    exec 8> "$images/.lock"
    flock 8  # another test may be writing the same tarball
  fi
  if [ ! -s "$tarball" ]; then
    stamp "base image: mmdebstrap (not cached yet: $tarball)"
    # (the format follows the file name: a .tar, written beside and renamed when complete)
    mmdebstrap --quiet --variant=apt bookworm "${tarball%.tar}.part.tar" "$(apt_sources)" || fail "mmdebstrap"
    mv "${tarball%.tar}.part.tar" "$tarball"
  else
    echo "base image from the cache: $tarball"
  fi
  [ "$1" = 1 ] && flock -u 8
  "${P[@]}" import -q "$tarball" localhost/debian:12 > /dev/null
}

# The arm64 packages into OUT (log in OUT/build.log) with docker/cross-build-packages in a
# container of the image localhost/uavrelay-cross:arm64 (docker/Dockerfile.arm64, stage
# `cross`), which stays for running them. CACHE=1 (the second argument): the image comes
# from the cache when one of the same key (the Dockerfile, the base image's key) is there,
# and compiler outputs are kept in the cache's ccache-arm64 (mounted at /ccache).
podman_cross_arm64() {
  local out="$1" cache="${2:-0}"
  mkdir -p "$out" "$tmp/export"
  rm -f "$out"/*.deb
  local key image_tar="" ccache_dir="$tmp/ccache"
  key="$({ cat "$here/docker/Dockerfile.arm64"; base_key; } | sha256sum | cut -c1-16)"
  if [ "$cache" = 1 ]; then
    image_tar="$(uavrelay_cache_dir)/images/uavrelay-cross-arm64-$key.tar"
    ccache_dir="$(uavrelay_cache_dir)/ccache-arm64"
  fi
  mkdir -p "$ccache_dir"
  if [ -n "$image_tar" ] && [ -s "$image_tar" ]; then
    echo "cross image from the cache: $image_tar"
    "${P[@]}" load -q -i "$image_tar" > /dev/null || fail "podman load $image_tar"
  else
    "${P[@]}" build -q --build-arg BASE=localhost/debian:12 -f "$here/docker/Dockerfile.arm64" --target cross \
      -t localhost/uavrelay-cross:arm64 "$here" > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; fail "podman build --target cross"; }
    if [ -n "$image_tar" ]; then
      "${P[@]}" save -q -o "$image_tar.part" localhost/uavrelay-cross:arm64 && mv "$image_tar.part" "$image_tar" \
        || fail "podman save $image_tar"
    fi
  fi
  # Not --rm: podman 4.3 can lose a --rm container's exit code to its own cleanup
  # ("getting exit code of container ... from DB: no such exit code", seen here with the
  # packages already written); the exit code is read with `podman wait` instead.
  "${P[@]}" run -d --name uavrelay-cross-build --network none -v "$here:/src:ro" -v "$ccache_dir:/ccache" \
    -v "$tmp/export:/export" -e CCACHE_DIR=/ccache -e CCACHE_MAXSIZE=2G localhost/uavrelay-cross:arm64 \
    /src/docker/cross-build-packages /src /build /export/out > /dev/null || fail "podman run of the cross build"
  local rc
  rc="$("${P[@]}" wait uavrelay-cross-build)" || rc="podman wait failed"
  "${P[@]}" logs uavrelay-cross-build >> "$out/build.log" 2>&1 || true
  "${P[@]}" rm -f uavrelay-cross-build > /dev/null 2>&1 || true
  [ "$rc" = 0 ] || { tail -40 "$out/build.log"; fail "docker/cross-build-packages in the cross image: exit $rc"; }
  cp "$tmp"/export/out/*.deb "$out/"
}
