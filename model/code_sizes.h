// The sizes of the network's inputs, outputs and codes, declared once for every layer of the
// project: the model (network.h), the server's plain types (server/types/clip.h) and the
// tools. Plain C++ (no LibTorch).
#ifndef TRANSMOMO_MODEL_CODE_SIZES_H_
#define TRANSMOMO_MODEL_CODE_SIZES_H_

#include "model/skeleton.h"

namespace transmomo {

inline constexpr int kInputChannels = 2 * kNumJoints;   // 15 x (x, y), joint 14 = root velocity
inline constexpr int kStructureChannels = 28;           // body/view encoders skip the velocity
inline constexpr int kOutputChannels = 3 * kNumJoints;  // 15 x (horizontal, depth, vertical)
inline constexpr int kMotionCodeChannels = 128;         // per code step of 8 frames
inline constexpr int kBodyCodeChannels = 256;
inline constexpr int kViewCodeChannels = 8;
inline constexpr int kTemporalDownsampling = 8;  // frames per motion-code step
inline constexpr int kMinFrames = 24;            // the shortest length the encoders accept

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_CODE_SIZES_H_
