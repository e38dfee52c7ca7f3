# pose_tests: unit tests of transmomo_pose (part transfer) on figures made in the test.
transmomo_data_tests(pose_tests transmomo_pose part_transfer_test.cc)
