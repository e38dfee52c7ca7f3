# mocap_tests: unit tests of transmomo_mocap on hand-written fixtures (written
# to a temp dir at test time) plus a real-data test that skips unless
# $TRANSMOMO_DATA (default: <source>/../shared/data) holds the mocap folder.
transmomo_data_tests(mocap_tests transmomo_mocap
  asf_amc_reader_test.cc
  body_transfer_test.cc
  bone_chains_test.cc
  bvh_reader_test.cc
  clip_loader_test.cc
  joint_mapping_test.cc
  real_data_test.cc
  resample_test.cc
  subject_bodies_test.cc
)
