# Sourced by the training and evaluation scripts: the mocap folders of the shipped recipe (CMU and
# Bandai Namco only; model/MODEL.md), comma-separated for --data. Needs $root; honours
# TRANSMOMO_DATA (default ../shared/data beside the repository).
shipped_mocap_data() {
  local d="${TRANSMOMO_DATA:-$root/../shared/data}/mocap"
  echo "$d/cmu_daz_przestr,$d/cmu_daz_salsa_beemsoft,$d/cmu_iclone_ccrig,$d/cmu_fairmotion,$d/bandai_namco_ds1"
}
