// The learning-space passes of learning_space.h for one sequence, on plain float buffers in
// the time-major layout of TimeMajorNetwork: the fast path's pre- and post-processing. The same
// arithmetic as the tensor versions (RobustBodyHeight, Retargeter::PadTime, Localize,
// Standardize; Destandardize3d, Globalize, RotateYaw, ProjectOrthographic), in plain loops,
// because at batch 1 the tensor versions cost far more in operator calls than in arithmetic.
#ifndef TRANSMOMO_MODEL_LEARNING_SPACE_BUFFERS_H_
#define TRANSMOMO_MODEL_LEARNING_SPACE_BUFFERS_H_

#include <cstdint>

#include "model/learning_space.h"

namespace transmomo {

// NormStats as plain floats (row 14 = root velocity).
struct FlatStats {
  float mean[15][2];
  float std[15][2];
  static FlatStats From(const NormStats& stats);
};

// RobustBodyHeight of one sequence: joints [t, 15, 2] (any unit; midpoints recomputed) ->
// the body height in that unit (at least 1e-6).
float BodyHeight(const float* joints, int64_t t);

// joints [t, 15, 2] pixels, padded by reflection to `padded` frames (Retargeter::PadTime's
// rule), divided by `scale` (pixels per body height), localized and standardized ->
// x [padded, 30] time-major (channel = 2 * joint + coord).
void ToLearningSpaceRows(const float* joints, int64_t t, int64_t padded, float scale,
                         const FlatStats& stats, float* x);

// The decoder's rows [frames, 45] (learning space) back to pixels: de-standardized, times
// `scale`, the velocity of frame 0 set to 0, integrated from the first-frame hip
// (start_x, start_y). joints3d [frames, 15, 3] (x, depth, y) and joints2d [frames, 15, 2], the
// 3D body turned by `yaw` radians about the vertical axis and projected orthographically.
void FromDecodedRows(const float* decoded, int64_t frames, const FlatStats& stats, float scale,
                     float start_x, float start_y, double yaw, float* joints3d, float* joints2d);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_LEARNING_SPACE_BUFFERS_H_
