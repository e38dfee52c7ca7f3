// Rule-based retargeting baselines of the paper's comparison (model-reference.md §5), on 2D
// sequences [T, 15, 2] (any consistent unit):
//   limb normalization (LN): every source limb rescaled to the target's length, directions
//     kept, changes propagated from the root; lengths are the maximum over time of each 2D
//     limb length, left and right combined by maximum (source lengths clamped at >= 1e-3);
//   EDN-style global normalization: from each clip's time-mean pose, height = |nose - mean of
//     the ankles| and base = (bounding-box centre x, bounding-box bottom y); the output is
//     (source - base_src) * (1, h_tgt / h_src) + base_tgt (only the vertical axis is scaled);
//   identity: the source as it is.
#ifndef TRANSMOMO_EVALUATION_BASELINES_H_
#define TRANSMOMO_EVALUATION_BASELINES_H_

#include <torch/torch.h>

namespace transmomo {

// LN's per-group lengths [8] of joints [T, 15, 2]: the maximum over time and over the group's
// limbs of the 2D limb lengths.
torch::Tensor MaxGroupLengths2d(const torch::Tensor& joints);

torch::Tensor LimbNormalization(const torch::Tensor& source, const torch::Tensor& target);
torch::Tensor EdnGlobalNormalization(const torch::Tensor& source, const torch::Tensor& target);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_BASELINES_H_
