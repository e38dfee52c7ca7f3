#!/usr/bin/env bash
# Behaviour A/B between two transmomo-server binaries: starts both on the same model (each with
# its own SQLite store), sends both the same calls with this tree's CLI and compares the answers
# byte for byte. The calls: Encode; Retarget of the dancer onto the walker inline and onto a
# stored actor with every method and view (a yaw included), at the clips' 30 fps and with the
# source at 15 fps (the network-rate path), with the robust and the Gaussian cleaning; RenderView
# onto the actor as OpenPose-style frames and as a turntable; a real OpenPose detection with hands
# and face ($TRANSMOMO_DATA, default ../shared/data, when present). Prints one JSON object
#   {"calls": N, "identical": N, "different": ["name", ...]}
# and exits 1 when any answer differs. For changes that must not change what the server says.
#
# Usage: scripts/ci/same-answers.sh OTHER_SERVER [THIS_SERVER]
#   OTHER_SERVER  the transmomo-server to compare with (e.g. a build of main)
#   THIS_SERVER   default build/bin/transmomo-server
# Needs build/bin/transmomo. Model: $TRANSMOMO_MODEL, default the shipped weights. KEEP_WORK=1
# keeps the answers (the folder is printed on stderr).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=../lib/server.sh
. "$root/scripts/lib/server.sh"
[ $# -ge 1 ] || { sed -n '2,15p' "$0"; exit 2; }
servers=("$(realpath "$1")" "$(realpath "${2:-$root/build/bin/transmomo-server}")")
check_setup same-answers
[ -z "${KEEP_WORK:-}" ] || echo "same-answers: answers in $work" >&2
cli="$bin/transmomo"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  [ -n "${KEEP_WORK:-}" ] || rm -rf "$work"
}
trap cleanup EXIT

python3 - "$root/examples/dancer.json" "$work/dancer15.json" <<'PY'
import json, sys
clip = json.load(open(sys.argv[1]))
clip["fps"] = 15
json.dump(clip, open(sys.argv[2], "w"))
PY

addr=()
for i in 0 1; do
  port="$(free_port)"
  mkdir -p "$work/s$i"
  (cd "$work/s$i" && exec env TRANSMOMO_MODEL="$model" "${servers[$i]}" \
     --listen "127.0.0.1:$port" --metrics_port 0 --insecure-no-auth) >"$work/s$i/server.log" 2>&1 &
  pids+=("$!")
  addr+=("127.0.0.1:$port")
done
for i in 0 1; do
  wait_serving "${addr[$i]}" || { cat "$work/s$i/server.log" >&2; exit 1; }
done

dancer="$root/examples/dancer.json"
walker="$root/examples/walker.json"
calls=()  # name|arguments
calls+=("encode|encode $dancer")
for src in "$dancer" "$work/dancer15.json"; do
  rate="$(basename "$src" .json)"
  for onto in "--target $walker" "--actor walker"; do
    kind="${onto%% *}"; kind="${kind#--}"
    for mv in "auto:" "lifted3d:target" "lifted3d:source" "decoder:target" "decoder:source" \
              "decoder:yaw --yaw 0.6" "auto:yaw --yaw -1.1" "lifted:source"; do
      method="${mv%%:*}"; view="${mv#*:}"
      args="retarget $src $onto --method $method"
      [ -n "$view" ] && args="$args --view $view"
      calls+=("retarget-$rate-$kind-$method-${view%% *}|$args")
    done
  done
  calls+=("retarget-$rate-gaussian|retarget $src --target $walker --smoothing gaussian --smoothing_sigma 2")
done
calls+=("render-openpose|render $dancer --actor walker --format openpose --width 256 --height 256")
# A real detection with hands and face (OpenPose BODY_25 frame files), when the data is here.
data="${TRANSMOMO_DATA:-$root/../shared/data}"
treadmill="$data/keypoints2d/deep_motion_editing_treadmill/style_transfer/data/treadmill/json_inputs/27"
if [ -d "$treadmill" ]; then
  calls+=("retarget-treadmill-whole-body|retarget $treadmill --actor walker")
  calls+=("retarget-treadmill-robust-decoder|retarget $treadmill --target $dancer --method decoder")
  calls+=("render-treadmill-openpose|render $treadmill --actor walker --format openpose --width 320 --height 240")
fi
calls+=("render-turntable|render $dancer --actor walker --yaws 0,1.5,3 --width 128 --height 128")

for i in 0 1; do
  "$cli" --server "${addr[$i]}" --quiet actor create walker "$walker" >/dev/null
done
identical=0
different=()
for c in "${calls[@]}"; do
  name="${c%%|*}"; read -r -a args <<<"${c#*|}"
  for i in 0 1; do
    out="$work/s$i/$name.json"
    if [ "${args[0]}" = render ]; then out="$work/s$i/$name"; mkdir -p "$out"; fi
    if ! "$cli" --server "${addr[$i]}" --quiet "${args[@]}" --out "$out" 2>"$work/s$i/$name.err"
    then
      mv "$work/s$i/$name.err" "$work/s$i/$name.failed"  # the same refusal from both is the same
    fi
    rm -f "$work/s$i/$name.err"
  done
  same=1
  for f in "$name" "$name.json" "$name.failed"; do
    if [ -e "$work/s0/$f" ] || [ -e "$work/s1/$f" ]; then
      diff -r "$work/s0/$f" "$work/s1/$f" >/dev/null 2>&1 || same=0
    fi
  done
  if [ "$same" = 1 ]; then
    identical=$((identical + 1))
  else
    different+=("$name")
  fi
done
python3 - "${#calls[@]}" "$identical" "${different[@]}" <<'PY'
import json, sys
print(json.dumps({"calls": int(sys.argv[1]), "identical": int(sys.argv[2]),
                  "different": sys.argv[3:]}))
PY
[ "${#different[@]}" -eq 0 ]
