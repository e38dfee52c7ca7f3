# Sourced by the training and evaluation scripts: the mocap folders of the shipped recipe (CMU and
# Bandai Namco only; model/MODEL.md), comma-separated for --data, and the real subjects' skeleton
# folder of --bodies; stage 1 of the recipe (train_stage1) and the resume from a committed
# checkpoint (resume_from_committed). Needs $root; honours TRANSMOMO_DATA (default ../shared/data
# beside the repository) and TRANSMOMO_TRAIN_BIN. Also the arguments that the ablation scripts
# share (ablation_args).
shipped_mocap_data() {
  local d="${TRANSMOMO_DATA:-$root/../shared/data}/mocap"
  echo "$d/cmu_daz_przestr,$d/cmu_daz_salsa_beemsoft,$d/cmu_iclone_ccrig,$d/cmu_fairmotion,$d/bandai_namco_ds1"
}

shipped_body_folder() {
  echo "${TRANSMOMO_DATA:-$root/../shared/data}/skeletons/cmu_subjects"
}

# resume_from_committed RUN CHECKPOINT [LOSS_CSV]: a run folder without a checkpoint starts from
# the committed training checkpoint (weights, optimizer moments, step and random state) and its
# loss log, so that successive sessions continue one run.
resume_from_committed() {
  local run="$1" checkpoint="$2" loss="${3:-}"
  if [ ! -f "$run/checkpoint.safetensors" ] && [ -f "$checkpoint" ]; then
    cp "$checkpoint" "$run/checkpoint.safetensors"
    if [ -n "$loss" ] && [ -f "$loss" ]; then cp "$loss" "$run/loss.csv"; fi
    echo "resuming from the committed checkpoint $checkpoint"
  fi
}

# train_stage1 DATA RUN THREADS [transmomo-train flags]: stage 1 of the shipped recipe (20,000
# steps, lr halved every 5,000, batch 64, seed 1), resumed from RUN's checkpoint, in place of
# this shell, under nice with passive OpenMP waiting so that builds on the same cores stay usable.
train_stage1() {
  local data="$1" run="$2" threads="$3"
  shift 3
  export OMP_WAIT_POLICY=PASSIVE
  exec nice -n 19 "${TRANSMOMO_TRAIN_BIN:-$root/build/bin/transmomo-train}" --data "$data" \
    --out "$run" --steps 20000 --lr_step 5000 --batch 64 --threads "$threads" --seed 1 --resume "$@"
}

# The arguments [STEPS] [VARIANT...] of train-ablations.sh and eval-ablations.sh: sets $steps
# (default 2000), $variants (default: every variant) and $ablation_root (the runs' folder:
# $ABLATION_ROOT, default runs/ablation).
ablation_args() {
  steps="${1:-2000}"
  shift || true
  variants=("$@")
  if [ ${#variants[@]} -eq 0 ]; then
    variants=(paper shipped paper-no-cross paper-no-triplet paper-no-adv)
  fi
  ablation_root="${ABLATION_ROOT:-$root/runs/ablation}"
}
