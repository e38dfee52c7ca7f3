// Reading COCO keypoint detection results, as Detectron2, MMPose and the COCO evaluation
// tools write them: a JSON array of
//   {"image_id": 7 or "frame_0007", "category_id": 1, "keypoints": [x0, y0, v0, ... 17 x 3],
//    "score": 0.98}
// in the COCO-17 layout (keypoint_layouts.h), x, y in pixels.
//  * Frames are the distinct image_ids in ascending order: by value when every id is a
//    number, else in natural order (file_io.h) of their text. Images without any entry do
//    not appear in the file, so they cannot be known: such gaps are simply skipped, and the
//    clip is shorter than the video.
//  * Several entries of one image_id are several people: TrackPerson picks one.
//  * Entries with a category_id other than 1 (person) are skipped.
//  * Confidence: when every third value of the file is 0, 1 or 2, they are COCO visibility
//    flags: 0 gives confidence 0 (missing), 1 or 2 give the entry's score (1 when absent)
//    clipped to [0, 1]. Otherwise they are per-keypoint scores, clipped to [0, 1]
//    (Detectron2 writes heatmap logits that can leave that range).
//  * No frame size or rate is recorded: they come from ReadOptions (size guessed by
//    InferFrameSize when not given).
#ifndef TRANSMOMO_FORMATS_COCO_RESULTS_H_
#define TRANSMOMO_FORMATS_COCO_RESULTS_H_

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"
#include "formats/person_tracking.h"

namespace transmomo::formats {

// True for a non-empty array whose first element is an object with "keypoints".
bool LooksLikeCocoResults(const nlohmann::json& j);

// The clip (layout kCoco17) of a results array; `origin` names the file in errors.
// InvalidArgument for a malformed entry (says which), a keypoints list that is not 51 numbers,
// a layout option other than coco17, or no person entry at all.
absl::StatusOr<KeypointClip> ParseCocoResults(const nlohmann::json& j, const std::string& origin,
                                              const ReadOptions& options);

// The steps shared with the COCO-WholeBody reader (coco_wholebody.h): the person entries of a
// results array as frames of candidates, each candidate the entry's numbers that `keypoints_of`
// gives ([points, 3], the same count for every entry; it names `where`, "entry i", in its
// errors), confidences made as above (flags or scores), frames ordered by image_id as above.
// InvalidArgument for a malformed entry or no person entry at all.
using CocoKeypointsOf = std::function<absl::StatusOr<std::vector<float>>(
    const nlohmann::json& entry, const std::string& where)>;
absl::StatusOr<std::vector<Candidates>> CocoResultFrames(const nlohmann::json& j,
                                                         const std::string& origin,
                                                         const CocoKeypointsOf& keypoints_of);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_COCO_RESULTS_H_
