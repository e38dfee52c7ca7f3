#!/usr/bin/env bash
# The README's main job, in one command: installs the Debian packages it needs, builds the
# server and the client (nothing else), starts
# transmomo-server with the shipped model and its default embedded SQLite store in a temporary
# working folder, waits until it reports SERVING, creates the actor "walker" from
# examples/walker.json, retargets examples/dancer.json onto it (out/retarget.json), renders the
# retarget as EDN label-map frames (out/frames/000000.png, ...), writes a side-by-side skeleton
# video (out/side-by-side.mp4), stops the server with SIGTERM and prints where the outputs are.
#
# Usage: scripts/examples/run-example.sh [OUT_DIR]     (default: ./out)
# Environment: TRANSMOMO_MODEL (default model/weights/transmomo.safetensors),
#   TRANSMOMO_PORT (default 50551), TRANSMOMO_SKIP_BUILD=1 (skip install + build).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
out="$(mkdir -p "${1:-$root/out}" && cd "${1:-$root/out}" && pwd)"
port="${TRANSMOMO_PORT:-50551}"
model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"

if [ "${TRANSMOMO_SKIP_BUILD:-0}" != 1 ]; then
  scripts/ci/install-deps.sh --build  # what compiling needs; the tests' extra tools are not used here
  scripts/ci/build.sh transmomo-server transmomo  # only what the main job runs
fi
if [ ! -f "$model" ]; then
  echo "run-example: no model file at $model (set TRANSMOMO_MODEL to one)" >&2
  exit 1
fi
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
start_server

"${client[@]}" --quiet actor create walker examples/walker.json --overwrite >"$out/actor.json"
echo "run-example: actor walker created ($out/actor.json)"
"${client[@]}" retarget examples/dancer.json --actor walker --out "$out/retarget.json"
rm -rf "$out/frames"
"${client[@]}" render examples/dancer.json --actor walker --out "$out/frames"
"${client[@]}" video side-by-side examples/dancer.json --target examples/walker.json \
  --out "$out/side-by-side.mp4"

stop_server
frames=$(find "$out/frames" -name '*.png' | wc -l)
echo "run-example: outputs"
echo "  retargeted keypoints: $out/retarget.json"
echo "  label-map frames:     $out/frames/ ($frames PNGs, 000000.png ...)"
echo "  side-by-side video:   $out/side-by-side.mp4 (source | target | result)"
echo "  actor profile:        $out/actor.json (stored in $work/transmomo-profiles.db)"
