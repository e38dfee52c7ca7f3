# formats/: pose-detector keypoint files in and out (no LibTorch, gRPC or protobuf), for the
# client CLI and the server.
#   keypoint_layouts  detector layouts and the conversion to our 15 joints
#   person_tracking   the main person of multi-person detections over time
#   people_tracking   every person of multi-person detections over time, one track each
#   body_parts        eyes, ears, feet, hands and face beside our joints; BODY_25 / COCO-18
#   keypoint_clip     the clip struct, read options, tracking + frame size for readers
#   frame_size        the frame-size guess for files that record none
#   file_io           whole-file reads, atomic writes, natural file-name order
#   person_parts      hands, face and feet of detected people; the tracked person's
#   openpose_*        OpenPose JSON folders (BODY_25, BODY_25B, COCO-18; hands, face) in and out
#   coco_results      COCO keypoint results arrays (Detectron2, MMPose)
#   coco_wholebody    COCO-WholeBody 133-point results (MMPose) as BODY_25 + hands + face
#   pose_keypoint     ComfyUI POSE_KEYPOINT JSON (DWPose / OpenPose nodes) in and out
#   mediapipe_json    MediaPipe Pose landmark dumps
#   npy_*             NumPy .npy joint arrays in and out
#   transmomo_json    our JSON clip format "transmomo.keypoints/1" in and out
#   tar_archive       the files of a tar archive in memory (OpenPose frame files as one archive)
#   zip_archive       the files of a zip archive in memory (stored or deflated; zlib)
#   keypoint_file     any of these from a path or from bytes, told apart by content
add_library(transmomo_formats STATIC
  coco_results.cc
  coco_wholebody.cc
  file_io.cc
  frame_size.cc
  keypoint_file.cc
  body_parts.cc
  keypoint_clip.cc
  keypoint_layouts.cc
  mediapipe_json.cc
  npy_reader.cc
  npy_writer.cc
  openpose_reader.cc
  openpose_writer.cc
  person_parts.cc
  people_tracking.cc
  person_tracking.cc
  tar_archive.cc
  transmomo_json.cc
  zip_archive.cc
  pose_keypoint.cc
)
target_include_directories(transmomo_formats PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)
target_link_libraries(transmomo_formats PUBLIC nlohmann_json::nlohmann_json absl::status
  absl::statusor absl::strings absl::str_format ZLIB::ZLIB)
target_compile_options(transmomo_formats PRIVATE ${TRANSMOMO_WARNINGS})
