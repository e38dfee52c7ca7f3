# Sourced by the training and evaluation scripts: the mocap folders of the shipped recipe (CMU and
# Bandai Namco only; model/MODEL.md), comma-separated for --data, and the real subjects' skeleton
# folder of --bodies. Needs $root; honours TRANSMOMO_DATA (default ../shared/data beside the
# repository). Also the arguments that the
# ablation scripts share (ablation_args).
shipped_mocap_data() {
  local d="${TRANSMOMO_DATA:-$root/../shared/data}/mocap"
  echo "$d/cmu_daz_przestr,$d/cmu_daz_salsa_beemsoft,$d/cmu_iclone_ccrig,$d/cmu_fairmotion,$d/bandai_namco_ds1"
}

shipped_body_folder() {
  echo "${TRANSMOMO_DATA:-$root/../shared/data}/skeletons/cmu_subjects"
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
