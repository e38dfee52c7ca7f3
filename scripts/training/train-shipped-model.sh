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
resume_from_committed "$run" "$root/model/weights/training-checkpoint.safetensors" \
  "$root/model/weights/loss.csv"
train_stage1 "$data" "$run" 2 "$@"
