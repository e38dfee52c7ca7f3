#!/usr/bin/env bash
# Makes the README gallery (docs/gallery/*.png) from the real detector output in
# $TRANSMOMO_DATA/keypoints2d (default ../shared/data) with the project's own commands: starts a
# server with the shipped model, writes stills of the videos (and the videos themselves under
# OUT_DIR, default out/gallery), stops the server. Needs a build (scripts/ci/build.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
data="${TRANSMOMO_DATA:-$root/../shared/data}"
k="$data/keypoints2d"
chriswu="$k/chriswu_2d_motion_retargeting/examples"
treadmill="$k/deep_motion_editing_treadmill/style_transfer/data/treadmill/json_inputs"
pose2sim="$k/pose2sim_demo/Pose2Sim/S00_Demo_BatchSession/S00_P00_SingleParticipant/S00_P00_T01_BalancingTrial/pose"
for d in "$chriswu/tall_man" "$chriswu/small_man" "$treadmill/27" "$pose2sim/cam01_json"; do
  [ -d "$d" ] || { echo "make-gallery: missing $d (set TRANSMOMO_DATA)" >&2; exit 1; }
done
# One frame of a side-on body: the still that per-limb aligners fail on.
side_on_still="$chriswu/model/Model1-2_000000000059_keypoints.json"
gallery="$root/docs/gallery"
out="${1:-$root/out/gallery}"
mkdir -p "$gallery" "$out"
port="${TRANSMOMO_PORT:-50553}"
model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
start_server
square=(--clip_width 720 --clip_height 720)
# A duet: tall_man and small_man side by side in one 1280 x 720 frame (each frame file holds
# both people; the data has no real clip of two whole people).
duet="$out/duet"
rm -rf "$duet" && mkdir -p "$duet"
python3 - "$chriswu/tall_man" "$chriswu/small_man" "$duet" <<'PY'
import glob, json, os, sys
a, b = (sorted(glob.glob(os.path.join(d, "*.json"))) for d in sys.argv[1:3])
for i, (fa, fb) in enumerate(zip(a, b)):
    people = json.load(open(fa))["people"]
    for p in json.load(open(fb))["people"]:
        k = p["pose_keypoints_2d"]
        p["pose_keypoints_2d"] = [v + 300 if j % 3 == 0 and k[j + 2] > 0 else v
                                  for j, v in enumerate(k)]
        people.append(p)
    json.dump({"version": 1.3, "people": people},
              open(os.path.join(sys.argv[3], "duet_%012d_keypoints.json" % i), "w"))
PY
small=(--panel_width 240 --panel_height 320 --quiet)
for ext in png mp4; do
  dir="$gallery"; [ "$ext" = mp4 ] && dir="$out"
  "${client[@]}" video side-by-side "$chriswu/tall_man" --target "$chriswu/small_man" \
    "${square[@]}" "${small[@]}" --sheet_frames 3 --out "$dir/side-by-side.$ext"
  "${client[@]}" video side-by-side "$treadmill/27" --target "$chriswu/model" \
    "${square[@]}" --clip_fps 23.976 "${small[@]}" --sheet_frames 3 --out "$dir/treadmill-on-model.$ext"
  "${client[@]}" video turntable "$chriswu/tall_man" --views 8 "${square[@]}" \
    --panel_width 160 --panel_height 240 --quiet --sheet_frames 2 --out "$dir/turntable.$ext"
  "${client[@]}" video interpolate "$chriswu/tall_man" "$chriswu/small_man" --steps 3 \
    "${square[@]}" --panel_width 160 --panel_height 240 --quiet --sheet_frames 1 \
    --out "$dir/interpolate.$ext"
  "${client[@]}" video skeleton "$pose2sim/cam01_json" --clip_fps 60 "${small[@]}" \
    --sheet_frames 1 --out "$dir/pose2sim-cam01.$ext"
  "${client[@]}" video side-by-side "$duet" --scene \
    --targets "$chriswu/small_man,$chriswu/tall_man" --clip_width 1280 --clip_height 720 \
    --panel_width 480 --panel_height 320 --quiet --sheet_frames 3 --out "$dir/scene-duet.$ext"
  "${client[@]}" video versus-rule "$chriswu/tall_man" --target "$side_on_still" \
    "${square[@]}" "${small[@]}" --sheet_frames 3 --out "$dir/versus-rule-side-on.$ext"
done
stop_server
ls -la "$gallery"
echo "make-gallery: videos in $out"
