#!/usr/bin/env bash
# Trains the ablation set of the paper's Table 2 and of the cross-motion structure loss at one shorter, equal budget:
#   paper            the paper's losses alone (recon, cross, adversarial, triplet, invariance)
#   paper-no-cross   ... without cross reconstruction
#   paper-no-triplet ... without the triplet losses
#   paper-no-adv     ... without the adversarial loss
#   shipped          the shipped recipe (paper + cross-motion structure + cross-view losses)
# Same data, seed, batch and schedule shape as the shipped recipe (learning rate halved every
# quarter of the budget). Each run resumes from its own checkpoint, so a stopped set continues.
# Usage: scripts/training/train-ablations.sh [STEPS] [VARIANT...]   (default 2000 steps, all variants)
# Env: ABLATION_ROOT (default runs/ablation), PARALLEL (runs at a time, default 2, one thread
# each), TRANSMOMO_TRAIN_BIN.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=lib/training-data.sh
source "$root/scripts/lib/training-data.sh"
data="$(shipped_mocap_data)"
ablation_args "$@"
parallel="${PARALLEL:-2}"
bin="${TRANSMOMO_TRAIN_BIN:-$root/build/bin/transmomo-train}"

flags_of() {
  case "$1" in
    paper) echo "--no_cross_motion --no_cross_view" ;;
    paper-no-cross) echo "--no_cross_motion --no_cross_view --no_cross" ;;
    paper-no-triplet) echo "--no_cross_motion --no_cross_view --no_triplet" ;;
    paper-no-adv) echo "--no_cross_motion --no_cross_view --no_adversarial" ;;
    shipped) echo "" ;;
    *) echo "unknown variant '$1' (paper, paper-no-cross, paper-no-triplet, paper-no-adv, shipped)" >&2
       return 2 ;;
  esac
}

export OMP_WAIT_POLICY=PASSIVE
running=0
for v in "${variants[@]}"; do
  extra="$(flags_of "$v")"
  run="$ablation_root/$v-$steps"
  mkdir -p "$run"
  echo "$(date +%T) start $v ($steps steps) -> $run"
  # shellcheck disable=SC2086
  nice -n 19 "$bin" \
    --data "$data" \
    --out "$run" --steps "$steps" --lr_step $((steps / 4)) --batch 64 --threads 1 --seed 1 \
    --model_version "ablation-$v-${steps}steps-seed1" --resume $extra >"$run.log" 2>&1 &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true
echo "$(date +%T) all done"
