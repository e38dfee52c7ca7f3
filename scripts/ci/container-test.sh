#!/usr/bin/env bash
# CI check of the shipped image: builds the real Dockerfile with podman, starts the
# container with its published port, waits until the server inside reports SERVING, and calls it
# with the host's client: CreateActor, Retarget and RenderView (label-map frames written and
# counted), the /metrics endpoint, the image's HEALTHCHECK, and that it runs as a non-root user.
#
# There is no Docker engine here: podman with chroot isolation and runc (crun cannot run on this
# host's hybrid cgroups), low ulimits, overlay storage (vfs as a fallback), and a Debian 12 base
# made locally with debootstrap (no registry is reachable) and tagged docker.io/library/debian:12
# so the Dockerfile's `FROM debian:12` resolves to it. The debootstrap tarball is cached in
# $TRANSMOMO_CONTAINER_CACHE (default ~/.cache/transmomo-container) and rebuilt when missing;
# apt downloads inside the build reuse the host's /var/cache/apt/archives when it exists.
#
# Usage: scripts/ci/container-test.sh          (needs root, podman, buildah, debootstrap, runc and
#                                            build/bin/transmomo: run after scripts/ci/build.sh)
# Env: TRANSMOMO_IMAGE (default localhost/transmomo:ci), KEEP_CONTAINER=1 (leave it running).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
cache="${TRANSMOMO_CONTAINER_CACHE:-$HOME/.cache/transmomo-container}"
image="${TRANSMOMO_IMAGE:-localhost/transmomo:ci}"
client="$root/build/bin/transmomo"
mkdir -p "$cache"
[ -x "$client" ] || { echo "container-test: no $client (run scripts/ci/build.sh first)" >&2; exit 1; }

# podman configuration for this host (see ../shared/notes/toolchain.md).
conf="$cache/conf"
mkdir -p "$conf"
cat >"$conf/containers.conf" <<'EOF'
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=4096:4096"]
[engine]
runtime = "runc"
EOF
driver="${TRANSMOMO_STORAGE_DRIVER:-overlay}"
write_storage_conf() {
  cat >"$conf/storage.conf" <<EOF
[storage]
driver = "$1"
runroot = "/run/containers/storage"
graphroot = "/var/lib/containers/storage-$1"
EOF
}
write_storage_conf "$driver"
export CONTAINERS_CONF="$conf/containers.conf" CONTAINERS_STORAGE_CONF="$conf/storage.conf"
export BUILDAH_ISOLATION=chroot
if ! podman info >/dev/null 2>&1; then
  echo "container-test: podman cannot use $driver storage here; falling back to vfs"
  driver=vfs
  write_storage_conf vfs
  podman info >/dev/null
fi
echo "container-test: podman $(podman version --format '{{.Client.Version}}'), storage $driver"

# The Debian 12 base image.
base=docker.io/library/debian:12
if ! podman image exists "$base"; then
  tarball="$cache/debian-bookworm-minbase.tar"
  if [ ! -s "$tarball" ]; then
    mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
    mirror="${mirror:-http://deb.debian.org/debian}"
    rootfs="$cache/rootfs.partial"
    rm -rf "$rootfs"
    echo "container-test: debootstrap bookworm from $mirror"
    debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$cache/debootstrap.log" 2>&1 ||
      { tail -20 "$cache/debootstrap.log" >&2; exit 1; }
    tar -C "$rootfs" -cf "$tarball.partial" . && mv "$tarball.partial" "$tarball"
    rm -rf "$rootfs"
  fi
  podman import "$tarball" "$base" >/dev/null
  echo "container-test: imported $base from $tarball"
fi

# Build the real Dockerfile (runtime stage: server, client, shipped model).
apt_cache=()
[ -d /var/cache/apt/archives ] && apt_cache=(-v /var/cache/apt/archives:/var/cache/apt/archives)
start=$(date +%s)
podman build --isolation chroot --pull=never --format docker --target runtime \
  --build-arg TARGETS="transmomo-server transmomo" "${apt_cache[@]}" \
  -t "$image" -f Dockerfile . >"$cache/build.log" 2>&1 ||
  { tail -40 "$cache/build.log" >&2; echo "container-test: image build failed ($cache/build.log)" >&2; exit 1; }
echo "container-test: built $image in $(( $(date +%s) - start )) s, $(podman image inspect "$image" --format '{{.Size}}' | awk '{printf "%.0f MB", $1 / 1e6}')"

# Run it with the gRPC and metrics ports published on loopback.
port=$(free_port)
metrics_port=$(free_port)
name="transmomo-ci-$$"
out="$(mktemp -d "${TMPDIR:-/tmp}/transmomo-container.XXXXXX")"
cleanup() {
  if [ "${KEEP_CONTAINER:-0}" != 1 ]; then podman rm -f "$name" >/dev/null 2>&1 || true; fi
  rm -rf "$out"
}
trap cleanup EXIT
started_ns=$(date +%s%N)
podman run -d --name "$name" -p "127.0.0.1:$port:50051" -p "127.0.0.1:$metrics_port:9464" \
  "$image" >/dev/null
addr="127.0.0.1:$port"
if ! wait_serving "$addr"; then
  podman logs "$name" >&2 || true
  echo "container-test: the container never reported SERVING on $addr" >&2
  exit 1
fi
tenths=$(( ($(date +%s%N) - started_ns) / 100000000 ))
echo "container-test: container $name SERVING on $addr, $((tenths / 10)).$((tenths % 10)) s after" \
  "podman run"

fail() { echo "container-test: FAIL: $*" >&2; podman logs --tail 30 "$name" >&2 || true; exit 1; }
uid=$(podman exec "$name" id -u)
[ "$uid" != 0 ] || fail "the server runs as root"
echo "container-test: runs as uid $uid"
"$client" --server "$addr" --quiet actor create walker examples/walker.json >/dev/null ||
  fail "CreateActor"
"$client" --server "$addr" retarget examples/dancer.json --actor walker --out "$out/retarget.json" ||
  fail "Retarget"
python3 - "$out/retarget.json" examples/dancer.json <<'EOF' || fail "the retarget output"
import json, sys
out, src = (json.load(open(p)) for p in sys.argv[1:])
def frames(d):
    for key in ("frames", "keypoints"):
        if key in d:
            return len(d[key])
    raise SystemExit("no frames in " + ",".join(d))
n, m = frames(out), frames(src)
assert n == m, f"retarget has {n} frames, the source {m}"
print(f"container-test: Retarget returned {n} frames (the source has {m})")
EOF
"$client" --server "$addr" render examples/dancer.json --actor walker --out "$out/frames" \
  --width 256 --height 256 || fail "RenderView"
frames=$(find "$out/frames" -name '*.png' | wc -l)
[ "$frames" -gt 0 ] || fail "RenderView wrote no frames"
echo "container-test: RenderView streamed $frames label-map frames"
metrics=$(python3 -c 'import sys, urllib.request; print(urllib.request.urlopen(sys.argv[1], timeout=5).read().decode())' \
  "http://127.0.0.1:$metrics_port/metrics") || fail "GET /metrics"
grep -q 'transmomo_rpc_total{.*method="Retarget"' <<<"$metrics" || fail "/metrics has no Retarget count"
echo "container-test: /metrics counts the calls"
podman healthcheck run "$name" >/dev/null || fail "the image's HEALTHCHECK"
echo "container-test: HEALTHCHECK passes"
podman stop -t 30 "$name" >/dev/null
status=$(podman inspect "$name" --format '{{.State.ExitCode}}')
[ "$status" = 0 ] || fail "the server exited with status $status on SIGTERM"
echo "container-test: OK (stopped cleanly)"
