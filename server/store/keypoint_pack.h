// The cleaned keypoints an actor profile is made from, packed compactly so that the profile can
// be made again by another model version (ActorLibrary re-encodes it on first use).
//
// Layout (little-endian): "TMK1", uint32 frames, float32 min_x, max_x, min_y, max_y, then
// frames x 15 x 2 uint16: value = min + q / 65535 x (max - min) per axis. The error of a point
// is at most half a step, (max - min) / 131070: under 0.02 px across a 1920 px frame. 2 bytes
// per coordinate instead of 4.
#ifndef TRANSMOMO_SERVER_STORE_KEYPOINT_PACK_H_
#define TRANSMOMO_SERVER_STORE_KEYPOINT_PACK_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace transmomo::server {

// `xy`: [frames, 15, 2] pixels, every value finite. INVALID_ARGUMENT for another size or a
// value that is not finite.
absl::StatusOr<std::string> PackKeypoints(const std::vector<float>& xy, int64_t frames);

// The [frames, 15, 2] pixels of `packed` (and its frame count in *frames). DATA_LOSS for bytes
// that are not such a pack.
absl::StatusOr<std::vector<float>> UnpackKeypoints(absl::string_view packed, int64_t* frames);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_KEYPOINT_PACK_H_
