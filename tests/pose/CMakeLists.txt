#pose_tests : unit tests of transmomo_pose(part transfer, the MusePose rule) on figures made in
#the test.
transmomo_data_tests(pose_tests transmomo_pose musepose_rule_test.cc part_transfer_test.cc)
