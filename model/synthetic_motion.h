// Procedural 3D motion of our 15-joint skeleton: walking, waving and dancing figures with chosen
// bone lengths. Used by tests (small fixtures made at test time) and to make the example clips;
// never used to train the shipped model.
#ifndef TRANSMOMO_MODEL_SYNTHETIC_MOTION_H_
#define TRANSMOMO_MODEL_SYNTHETIC_MOTION_H_

#include <array>
#include <cstdint>
#include <vector>

namespace transmomo {

// Bone lengths in metres, per limb group (see skeleton.h): neck, shoulders (half width),
// arms, forearms, spine, pelvis (half width), thighs, shins.
struct BodyShape {
  std::array<double, 8> lengths = {0.25, 0.18, 0.30, 0.27, 0.50, 0.10, 0.45, 0.43};
};

enum class SyntheticStyle { kWalk, kWave, kDance };

struct SyntheticOptions {
  SyntheticStyle style = SyntheticStyle::kWalk;
  int64_t frames = 120;
  double fps = 30;
  double tempo = 1.0;   // cycles per second
  double phase = 0.0;   // radians
  double heading = 0.0; // direction the figure faces, radians about +Y (0 = +Z)
};

// Returns [frames, 15, 3] joint positions (metres, Y up, the figure starts at the origin facing
// +Z, so its right side is -X); neck and mid-hip are midpoints.
std::vector<float> SynthesizeMotion(const BodyShape& body, const SyntheticOptions& options);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_SYNTHETIC_MOTION_H_
