// Writing NumPy .npy arrays: any float32 array, and a clip as the TransMoMo reference's
// [15, 2, T] float32 joint array (pixels).
#ifndef TRANSMOMO_FORMATS_NPY_WRITER_H_
#define TRANSMOMO_FORMATS_NPY_WRITER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

// The bytes of a version 1.0 .npy file: dtype '<f4', C order, `shape`; `values` hold the
// product of `shape` numbers in C (row-major) order.
std::string EncodeNpyFloat32(const std::vector<int64_t>& shape, const std::vector<float>& values);

// `clip` (any layout; converted by ToOurJoints) as [15, 2, T] float32: element [j, 0, t] is
// joint j's x in frame t, [j, 1, t] its y, in pixels; missing points are (0, 0), which
// ReadNpy reads back as missing. Confidence is not stored. Written atomically.
// InvalidArgument for a clip whose data does not match its frames and layout.
absl::Status WriteNpy(const KeypointClip& clip, const std::string& path);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_NPY_WRITER_H_
