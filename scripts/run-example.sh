#!/usr/bin/env bash
# The README's main job, in one command: installs the Debian packages, builds, starts
# transmomo-server with the shipped model and its default embedded SQLite store in a temporary
# working folder, waits until it reports SERVING, creates the actor "walker" from
# examples/walker.json, retargets examples/dancer.json onto it (out/retarget.json), renders the
# retarget as EDN label-map frames (out/frames/000000.png, ...), stops the server with SIGTERM
# and prints where the outputs are.
#
# Usage: scripts/run-example.sh [OUT_DIR]     (default: ./out)
# Environment: TRANSMOMO_MODEL (default model/weights/transmomo.safetensors),
#   TRANSMOMO_PORT (default 50551), TRANSMOMO_SKIP_BUILD=1 (skip install + build).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out="$(mkdir -p "${1:-$root/out}" && cd "${1:-$root/out}" && pwd)"
port="${TRANSMOMO_PORT:-50551}"
model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"

if [ "${TRANSMOMO_SKIP_BUILD:-0}" != 1 ]; then
  scripts/install-deps.sh
  scripts/build.sh
fi
if [ ! -f "$model" ]; then
  echo "run-example: no model file at $model (set TRANSMOMO_MODEL to one)" >&2
  exit 1
fi
server_bin="$root/build/bin/transmomo-server"
client=("$root/build/bin/transmomo" --server "127.0.0.1:$port")

work="$(mktemp -d "${TMPDIR:-/tmp}/transmomo-example.XXXXXX")"
echo "run-example: server working folder $work (log: $work/server.log)"
# The server runs in $work, so its default store sqlite:transmomo-profiles.db lands there.
(cd "$work" && exec env TRANSMOMO_MODEL="$model" "$server_bin" --listen "127.0.0.1:$port" \
   --insecure-no-auth) >"$work/server.log" 2>&1 &
server_pid=$!
stop_server() {
  if kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid"
    wait "$server_pid" || true
  fi
}
trap stop_server EXIT

echo -n "run-example: waiting for SERVING"
for _ in $(seq 1 120); do
  if ! kill -0 "$server_pid" 2>/dev/null; then
    echo; echo "run-example: the server exited:" >&2; cat "$work/server.log" >&2; exit 1
  fi
  if "${client[@]}" --deadline_ms 1000 health >/dev/null 2>&1; then break; fi
  echo -n "."
  sleep 1
done
echo
"${client[@]}" --deadline_ms 2000 health

"${client[@]}" --quiet actor create walker examples/walker.json --overwrite >"$out/actor.json"
echo "run-example: actor walker created ($out/actor.json)"
"${client[@]}" retarget examples/dancer.json --actor walker --out "$out/retarget.json"
rm -rf "$out/frames"
"${client[@]}" render examples/dancer.json --actor walker --out "$out/frames"

trap - EXIT
kill -TERM "$server_pid"
if wait "$server_pid"; then
  echo "run-example: server stopped cleanly"
else
  echo "run-example: server exited with status $?" >&2
  exit 1
fi
frames=$(find "$out/frames" -name '*.png' | wc -l)
echo "run-example: outputs"
echo "  retargeted keypoints: $out/retarget.json"
echo "  label-map frames:     $out/frames/ ($frames PNGs, 000000.png ...)"
echo "  actor profile:        $out/actor.json (stored in $work/transmomo-profiles.db)"
