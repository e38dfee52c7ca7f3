#!/usr/bin/env bash
# Trains (or resumes) the shipped model: CMU and Bandai Namco clips only, the recipe recorded
# in model/MODEL.md. Usage: scripts/training/train-shipped-model.sh [RUN_DIR] [extra transmomo-train flags]
# Runs under nice with passive OpenMP waiting so that builds on the same two cores stay usable.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=lib/training-data.sh
source "$root/scripts/lib/training-data.sh"
data="$(shipped_mocap_data)"
run="${1:-$root/runs/shipped}"
shift || true
mkdir -p "$run"
# A fresh machine resumes from the committed training checkpoint (weights, optimizer moments,
# step and random state), so successive sessions continue one run.
committed="$root/model/weights/training-checkpoint.safetensors"
if [ ! -f "$run/checkpoint.safetensors" ] && [ -f "$committed" ]; then
  cp "$committed" "$run/checkpoint.safetensors"
  [ -f "$root/model/weights/loss.csv" ] && cp "$root/model/weights/loss.csv" "$run/loss.csv"
  echo "resuming from the committed checkpoint $committed"
fi
export OMP_WAIT_POLICY=PASSIVE
exec nice -n 19 "${TRANSMOMO_TRAIN_BIN:-$root/build/bin/transmomo-train}" \
  --data "$data" \
  --out "$run" --steps 20000 --lr_step 5000 --batch 64 --threads 2 --seed 1 --resume "$@"
