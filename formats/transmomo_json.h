// Our JSON clip format, "transmomo.keypoints/1" (docs/api.md), read and written: x, y in pixels
// of the W x H frame, x right, y down; c = confidence in [0, 1]; hands and face in
// body_parts.h's orders:
//   {"format": "transmomo.keypoints/1", "layout": <LayoutName(), any case>,
//    "width": W, "height": H, "fps": F,
//    "frames": [[[x, y, c], ... one per joint], ... one per frame],
//    "hand_left": [[[x, y, c] x 21], ... one per frame], "hand_right": (the same),
//    "face": [[[x, y, c] x 68 or 70], ... one per frame], "normalized_input": true}
// the last four keys optional (absent or null = none; normalized_input: KeypointClip's);
// other top-level keys are ignored (the CLI's outputs add "model_version", "joints3d", ...).
#ifndef TRANSMOMO_FORMATS_TRANSMOMO_JSON_H_
#define TRANSMOMO_FORMATS_TRANSMOMO_JSON_H_

#include <nlohmann/json.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

inline constexpr char kTransmomoJsonFormat[] = "transmomo.keypoints/1";

// `origin` names the file in errors. InvalidArgument for another "format", an unknown layout, a
// frame, rate or point that is not as above, or a part whose frames or points do not fit.
absl::StatusOr<KeypointClip> ParseTransmomoJson(const nlohmann::json& j, const std::string& origin);

// The document of `clip`; coordinates rounded to `decimals` (confidence to 3 decimals); the
// hands and face when the clip has them (missing points as [0, 0, 0]), "normalized_input":
// true when set.
nlohmann::json TransmomoJson(const KeypointClip& clip, int decimals = 2);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_TRANSMOMO_JSON_H_
