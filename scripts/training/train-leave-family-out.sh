#!/usr/bin/env bash
# Trains (or resumes) stage 1 of the shipped recipe without one skeleton family, for the model
# card's leave-one-family-out table: FAMILY is cmu_daz (the DAZ-retargeted CMU clips) or
# bandai_namco. The benchmark's validation performers (cmu/02, cmu/05, cmu/08, bandai giant and
# masculinity) are excluded too, so that no motion the benchmark plays is trained on; cmu/05 is
# the only Character-Creator performer, so that family is left out of both runs.
# Usage: scripts/training/train-leave-family-out.sh FAMILY [RUN_DIR] [extra transmomo-train flags]
# Then score RUN_DIR/model.safetensors with transmomo-eval (default characters, by_family).
# A run folder without a checkpoint resumes from a committed one under
# model/weights/leave-out/FAMILY/ when there is one, so successive sessions continue one run.
# Runs under nice with one LibTorch thread and passive OpenMP waiting.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=lib/training-data.sh
source "$root/scripts/lib/training-data.sh"
family="${1:?usage: train-leave-family-out.sh cmu_daz|bandai_namco [RUN_DIR] [flags]}"
shift
d="${TRANSMOMO_DATA:-$root/../shared/data}/mocap"
case "$family" in
  cmu_daz) data="$d/bandai_namco_ds1,$d/cmu_fairmotion" ;;
  bandai_namco) data="$d/cmu_daz_przestr,$d/cmu_daz_salsa_beemsoft,$d/cmu_fairmotion" ;;
  *) echo "train-leave-family-out: FAMILY must be cmu_daz or bandai_namco, got '$family'" >&2; exit 2 ;;
esac
run="${1:-$root/runs/leave-out-$family}"
shift || true
mkdir -p "$run"
committed="$root/model/weights/leave-out/$family"
resume_from_committed "$run" "$committed/training-checkpoint.safetensors" "$committed/loss.csv"
train_stage1 "$data" "$run" 1 \
  --exclude '/data/02/,/data/05/,/data/08/,subjects/005/,_giant_,_masculinity_' "$@"
