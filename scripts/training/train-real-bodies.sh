#!/usr/bin/env bash
# The shipped model's second stage (model/MODEL.md, "Recipe"): the mocap-only weights
# (model/weights/transmomo-mocap.safetensors, which scripts/training/train-shipped-model.sh trains)
# fine-tuned with real people's bodies: 30 % of the windows moved onto a CMU subject's body
# blended with the clip's own (the training side of the subject split; the validation bodies of
# `transmomo-eval --characters cmu-subjects` are never used), at the base's final learning rate.
# Usage: scripts/training/train-real-bodies.sh [RUN_DIR] [extra transmomo-train flags]; then
#   build/bin/transmomo-train --out RUN_DIR --export_model model/weights/transmomo.safetensors
# Runs under nice with passive OpenMP waiting so that builds on the same two cores stay usable.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=lib/training-data.sh
source "$root/scripts/lib/training-data.sh"
run="${1:-$root/runs/real-bodies}"
shift || true
mkdir -p "$run"
export OMP_WAIT_POLICY=PASSIVE
exec nice -n 19 "${TRANSMOMO_TRAIN_BIN:-$root/build/bin/transmomo-train}" \
  --data "$(shipped_mocap_data)" --bodies "$(shipped_body_folder)" \
  --body_fraction 0.3 --body_blend \
  --init "$root/model/weights/transmomo-mocap.safetensors" \
  --out "$run" --steps 2000 --lr 1.25e-5 --lr_step 2000 --batch 64 --threads 2 --seed 1 \
  --resume "$@"
