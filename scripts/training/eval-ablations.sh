#!/usr/bin/env bash
# Scores the ablation runs of scripts/training/train-ablations.sh on the ground-truth benchmark: exports
# each finished run's model and runs transmomo-eval with the source-view and target-view
# protocols (2,000 pairs, the held-out performers), writing
# model/weights/eval/ablation/<variant>-<steps>.<protocol>.json; then prints the table
# (scripts/eval/model-card-tables.py --ablation).
# Usage: scripts/training/eval-ablations.sh [STEPS] [VARIANT...]   (default 2000, every finished run)
# Env: ABLATION_ROOT (default runs/ablation), TRANSMOMO_TRAIN_BIN, TRANSMOMO_EVAL_BIN, THREADS (2).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
# shellcheck source=lib/training-data.sh
source "$root/scripts/lib/training-data.sh"
data="$(shipped_mocap_data)"
ablation_args "$@"
train="${TRANSMOMO_TRAIN_BIN:-$root/build/bin/transmomo-train}"
eval_bin="${TRANSMOMO_EVAL_BIN:-$root/build/bin/transmomo-eval}"
out="$root/model/weights/eval/ablation"
mkdir -p "$out"
for v in "${variants[@]}"; do
  run="$ablation_root/$v-$steps"
  if ! grep -q "step $steps/$steps" "$run.log" 2>/dev/null; then
    echo "eval-ablations: $v has not finished $steps steps ($run.log); skipped"
    continue
  fi
  model="$run/model.safetensors"
  [ -f "$model" ] || "$train" --out "$run" --export_model "$model" >/dev/null
  for protocol in source-view target-view; do
    "$eval_bin" --data "$data" --protocol "$protocol" --max_pairs 2000 \
      --threads "${THREADS:-2}" --model "$model" --json "$out/$v-$steps.$protocol.json" >/dev/null
  done
  echo "eval-ablations: $v scored"
done
python3 "$root/scripts/eval/model-card-tables.py" --ablation "$out"
