#!/usr/bin/env bash
# One command from pose-detector output to a video: starts transmomo-server with the shipped
# model, retargets the motion of SOURCE onto the body (and view) of TARGET, and writes a
# side-by-side skeleton video (source | target | result, the paper's Fig. 6) to OUT, then
# stops the server. SOURCE and TARGET are anything the CLI reads (an OpenPose JSON folder, a
# COCO results JSON, a MediaPipe JSON, a .npy, our JSON; docs/formats.md).
#
# Usage: scripts/examples/openpose-to-video.sh SOURCE TARGET OUT.mp4 [CLI FLAGS...]
#   e.g. --clip_width 720 --clip_height 720 --clip_fps 23.976 for OpenPose folders (which do
#   not carry their frame), --person 1 to follow another detected person.
# Environment: TRANSMOMO_MODEL, TRANSMOMO_PORT (default 50552); needs a build (scripts/ci/build.sh).
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
root="$(cd "$(dirname "$0")/../.." && pwd)"
source_clip="$1" target_clip="$2" out="$3"
shift 3
port="${TRANSMOMO_PORT:-50552}"
model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"
if [ ! -x "$root/build/bin/transmomo-server" ]; then
  echo "openpose-to-video: no build; run scripts/ci/build.sh first" >&2
  exit 1
fi
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
start_server
"${client[@]}" video side-by-side "$source_clip" --target "$target_clip" --out "$out" "$@"
stop_server
