// Reading COCO-WholeBody keypoint results (133 points per person: body 17, feet 6, face 68,
// left hand 21, right hand 21; open-mmlab/mmpose configs/_base_/datasets/coco_wholebody.py),
// as MMPose and the COCO-WholeBody tools write them: a JSON array of person entries
//   {"image_id": 7, "category_id": 1, "keypoints": [x0, y0, c0, ... 133 x 3], "score": 0.9}
// or, as MMPose's CocoWholeBodyMetric writes its results file (mmpose/evaluation/metrics/
// coco_wholebody_metric.py, results2json) and COCO-WholeBody's annotations hold them,
//   {"image_id", "category_id", "keypoints": [17 x 3], "foot_kpts": [6 x 3],
//    "face_kpts": [68 x 3], "lefthand_kpts": [21 x 3], "righthand_kpts": [21 x 3], "score"}
// (all four part arrays, else an error naming the entry and the key). x, y in pixels.
//
// Frames, people, other categories and confidences (flags or scores, decided over all 133
// points of the file) follow coco_results.h. The person is tracked on the 17 body points; the
// clip is BODY_25 (keypoint_layouts.h, body_parts.h):
//   joints 0-14   our 15 joints from COCO-17 (neck = mid-shoulders, mid-hip = mid-hips,
//                 keypoint_layouts.h's table)
//   joints 15-18  REye, LEye, REar, LEar = COCO-17 2, 1, 4, 3
//   joints 19-24  the 6 feet in WholeBody's order (LBigToe, LSmallToe, LHeel, RBigToe,
//                 RSmallToe, RHeel = WholeBody 17-22), which is BODY_25's
// with hand_left = points 91-111, hand_right = 112-132 and the 68-point face = 23-90
// (face_points 68); a part that no frame finds is left empty (person_parts.h). No frame size
// or rate is recorded: ReadOptions, else the size guessed from all points.
#ifndef TRANSMOMO_FORMATS_COCO_WHOLEBODY_H_
#define TRANSMOMO_FORMATS_COCO_WHOLEBODY_H_

#include <nlohmann/json.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

inline constexpr int kWholeBodyPoints = 133;

// True for a non-empty array whose first element is an object with a 399-number "keypoints"
// array, or with "keypoints" and any of "foot_kpts", "face_kpts", "lefthand_kpts",
// "righthand_kpts".
bool LooksLikeCocoWholeBody(const nlohmann::json& j);

// The clip (layout kBody25 with hands and face) of a results array; `origin` names the file in
// errors. InvalidArgument for a malformed entry (which entry, which key, the count found and
// expected), a layout option other than body25, or no person entry at all.
absl::StatusOr<KeypointClip> ParseCocoWholeBody(const nlohmann::json& j, const std::string& origin,
                                                const ReadOptions& options);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_COCO_WHOLEBODY_H_
