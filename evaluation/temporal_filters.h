// The temporal filters users of the per-limb rules add to detector output, for the noisy
// benchmark's filtered baselines, on sequences [T, 15, 2] (any unit; T >= 1):
//   Savitzky-Golay: a least-squares polynomial of `order` over `window` frames around each
//     frame (scipy.signal.savgol_filter, mode 'interp': the first and last window/2 frames from
//     the polynomial fitted to the first and last window); window 7, order 2 is what DWPose's
//     authors advise. Clips shorter than the window use the longest odd window that fits.
//   One-Euro (Casiez et al. 2012): causal, cut-off min_cutoff + beta |speed| Hz, the speed
//     low-passed at d_cutoff Hz; its parameters are for pixels, so the clip is filtered in
//     pixels of a body `pixels_per_height` tall (height: the body's height in the input's unit).
#ifndef TRANSMOMO_EVALUATION_TEMPORAL_FILTERS_H_
#define TRANSMOMO_EVALUATION_TEMPORAL_FILTERS_H_

#include <torch/torch.h>

namespace transmomo {

torch::Tensor SavitzkyGolay(const torch::Tensor& joints, int64_t window = 7, int64_t order = 2);

struct OneEuroOptions {
  double fps = 30;
  double min_cutoff = 1.7;  // MMPose's One-Euro test values at 30 fps
  double beta = 0.3;
  double d_cutoff = 1.0;
  double pixels_per_height = 500;  // a body in a 720p frame
};
torch::Tensor OneEuro(const torch::Tensor& joints, double height,
                      const OneEuroOptions& options = {});

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_TEMPORAL_FILTERS_H_
