#!/usr/bin/env bash
# How much the service's retargets shake on real detector output: every real OpenPose clip in
# $TRANSMOMO_DATA/keypoints2d (ChrisWu's tall_man, small_man and model, the treadmill walks 27
# and 32, Pose2Sim's four lab cameras of the balancing trial) retargeted onto every other one
# (an inline target; no method named: the server's default) by a server with the shipped
# model, and for each pair the result's mean acceleration per body height over the source's
# (`transmomo shake`, client/cli/shake.h). Prints a markdown table per source (mean and largest
# ratio over its targets) for each --smoothing mode asked for; --json FILE writes every pair.
#
# Usage: scripts/eval/real-clip-shake.sh [--smoothing auto,off] [--json FILE]
#   (modes: the CLI's --smoothing values; auto is the server's default)
# Needs build/bin/transmomo-server and build/bin/transmomo; TRANSMOMO_DATA (default
# ../shared/data), TRANSMOMO_MODEL, TRANSMOMO_PORT (default 50561).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
modes="auto,off"
json=""
while [ $# -gt 0 ]; do
  case "$1" in
    --smoothing) modes="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    *) echo "usage: $0 [--smoothing MODES] [--json FILE]" >&2; exit 2 ;;
  esac
done
data="${TRANSMOMO_DATA:-$root/../shared/data}/keypoints2d"
if [ ! -d "$data" ]; then
  echo "real-clip-shake: no real clips at $data (set TRANSMOMO_DATA)" >&2
  exit 1
fi
port="${TRANSMOMO_PORT:-50561}"
model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"
ex="$data/chriswu_2d_motion_retargeting/examples"
tm="$data/deep_motion_editing_treadmill/style_transfer/data/treadmill/json_inputs"
p2s="$data/pose2sim_demo/Pose2Sim/S00_Demo_BatchSession/S00_P00_SingleParticipant/S00_P00_T01_BalancingTrial/pose"
clips=("$ex/tall_man" "$ex/small_man" "$ex/model" "$tm/27" "$tm/32"
       "$p2s/cam01_json" "$p2s/cam02_json" "$p2s/cam03_json" "$p2s/cam04_json")
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
start_server >&2
lines="$work/shake.jsonl"
for mode in ${modes//,/ }; do
  for s in "${clips[@]}"; do
    for t in "${clips[@]}"; do
      [ "$s" = "$t" ] && continue
      "${client[@]}" shake "$s" --target "$t" --smoothing "$mode" |
        python3 -c 'import json,sys; j=json.loads(sys.stdin.read()); j["mode"]=sys.argv[1]; print(json.dumps(j))' "$mode" >>"$lines"
    done
  done
done
stop_server >&2
python3 - "$lines" "$data" "$json" <<'PY'
import json, os, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
data = sys.argv[2]
name = lambda p: os.path.relpath(p, data).replace("chriswu_2d_motion_retargeting/examples/", "") \
    .replace("deep_motion_editing_treadmill/style_transfer/data/treadmill/json_inputs/", "treadmill ") \
    .replace("pose2sim_demo/Pose2Sim/S00_Demo_BatchSession/S00_P00_SingleParticipant/S00_P00_T01_BalancingTrial/pose/", "pose2sim ")
modes = list(dict.fromkeys(r["mode"] for r in rows))
print("result shake over source shake (mean acceleration per body height), each source onto "
      "every other clip\n")
print("| source | frames | source shake | " + " | ".join(f"{m}: mean | {m}: max" for m in modes) + " |")
print("|---|---|---|" + "---|---|" * len(modes))
for src in dict.fromkeys(r["source"] for r in rows):
    mine = [r for r in rows if r["source"] == src]
    cells = []
    for m in modes:
        ratios = [r["ratio"] for r in mine if r["mode"] == m]
        cells += [f"{sum(ratios) / len(ratios):.2f}x", f"{max(ratios):.2f}x"]
    print(f"| {name(src)} | {mine[0]['frames']} | {mine[0]['source_shake']:.4f} | " + " | ".join(cells) + " |")
for m in modes:
    ratios = [r["ratio"] for r in rows if r["mode"] == m]
    print(f"\n{m}: {len(ratios)} pairs, largest ratio {max(ratios):.2f}x, mean {sum(ratios) / len(ratios):.2f}x")
if sys.argv[3]:
    with open(sys.argv[3], "w") as f:
        json.dump([{**r, "source": name(r["source"]), "target": name(r["target"])} for r in rows], f, indent=1)
PY
