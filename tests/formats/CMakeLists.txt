# formats_tests: unit tests of transmomo_formats on fixtures written to a temp dir at test
# time, plus real-data tests that skip unless $TRANSMOMO_DATA (default:
# <source>/../shared/data) holds the keypoints2d folder.
transmomo_data_tests(formats_tests transmomo_formats
  coco_results_test.cc
  coco_wholebody_test.cc
  file_io_test.cc
  keypoint_file_test.cc
  keypoint_layouts_test.cc
  mediapipe_json_test.cc
  npy_test.cc
  openpose_test.cc
  openpose_whole_body_test.cc
  people_tracking_test.cc
  person_tracking_test.cc
  pose_keypoint_test.cc
  real_data_test.cc
)
