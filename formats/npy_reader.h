// Reading NumPy .npy arrays of 2D joint positions (our 15 joints, pixels).
//
// Accepted files: format version 1.0, 2.0 or 3.0; dtype '<f4' (float32) or '<f8' (float64);
// fortran_order False or True; shape
//   [15, 2, T]  (the TransMoMo reference's layout: joint, x/y, frame), or
//   [T, 15, 2]  (frame, joint, x/y), or
//   [T, 15, 3]  (frame, joint, x/y/confidence),
// told apart by the middle dimension (2 for the first, 15 for the others), so no shape is
// ambiguous; T >= 1. Confidence is 1 (or the third channel), except that a point at exactly
// (0, 0) or with a NaN becomes (0, 0, 0) (missing). Frame size and rate are not stored: they
// come from ReadOptions (size guessed by InferFrameSize when not given).
// Errors (InvalidArgument, naming the file): not an .npy file, other versions, dtypes
// (big-endian, integers, ...), shapes, or fewer data bytes than the shape needs.
#ifndef TRANSMOMO_FORMATS_NPY_READER_H_
#define TRANSMOMO_FORMATS_NPY_READER_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<double> values;  // C (row-major) order, whatever the file's order
};

// Any-rank '<f4' / '<f8' array of an .npy file's bytes; `origin` names it in errors.
absl::StatusOr<NpyArray> ParseNpyArray(std::string_view bytes, const std::string& origin);

// The clip (layout kTransmomo15) of an .npy file's bytes.
absl::StatusOr<KeypointClip> ParseNpyClip(std::string_view bytes, const std::string& origin,
                                          const ReadOptions& options);

absl::StatusOr<KeypointClip> ReadNpy(const std::string& path, const ReadOptions& options);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_NPY_READER_H_
