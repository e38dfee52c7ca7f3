#!/usr/bin/env bash
# The README's main job on a fresh Debian 12: a clean clone of this checkout in a podman
# container made from the bare debootstrap base of scripts/ci/container-test.sh (minbase: no
# compiler, no libraries), where `scripts/examples/run-example.sh` installs the packages it needs from the
# Debian mirror, builds the server and the client, and runs the job. Prints how long that took,
# start to finish. Needs podman and the base tarball (scripts/ci/container-test.sh makes it).
# Usage: scripts/ci/fresh-machine-test.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cache="${TRANSMOMO_CONTAINER_CACHE:-$HOME/.cache/transmomo-container}"
tarball="$cache/debian-bookworm-minbase.tar"
[ -s "$tarball" ] || { echo "fresh-machine: no $tarball (run scripts/ci/container-test.sh)" >&2; exit 1; }
export CONTAINERS_CONF="$cache/conf/containers.conf" CONTAINERS_STORAGE_CONF="$cache/conf/storage.conf"
image=localhost/transmomo-fresh-debian:12
podman import "$tarball" "$image" >/dev/null
work="$(mktemp -d "${TMPDIR:-/tmp}/transmomo-fresh.XXXXXX")"
trap 'rm -rf "$work"; podman rmi -f "$image" >/dev/null 2>&1 || true' EXIT
git clone -q "$root" "$work/transmomo"
start=$(date +%s)
podman run --rm --network host -v "$work/transmomo:/src" "$image" \
  bash -c "cd /src && scripts/examples/run-example.sh" >"$work/run.log" 2>&1 ||
  { tail -30 "$work/run.log" >&2; echo "fresh-machine: FAILED" >&2; exit 1; }
seconds=$(( $(date +%s) - start ))
for f in out/retarget.json out/frames/000000.png; do
  [ -s "$work/transmomo/$f" ] || { echo "fresh-machine: FAILED: no $f" >&2; exit 1; }
done
echo "fresh-machine: scripts/examples/run-example.sh on a bare Debian 12 took $((seconds / 60)) min" \
  "$((seconds % 60)) s (install, build of the server and the client, the job)"
