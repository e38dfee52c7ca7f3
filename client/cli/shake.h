// How much a 2D keypoint sequence shakes: the mean over frames and joints of the length of its
// acceleration, x[t+1] - 2 x[t] + x[t-1], in body heights per frame squared (detector-noise.md's
// jitter measure without a truth). For the 13 joints a detector gives (neck and mid-hip, which
// the service recomputes, left out), counting only points seen (confidence >= 0.05 and not
// (0, 0)) in all three frames. Plain C++ on [frames, 15, 3] (x, y, confidence) pixels.
#ifndef TRANSMOMO_CLIENT_CLI_SHAKE_H_
#define TRANSMOMO_CLIENT_CLI_SHAKE_H_

#include <cstdint>
#include <vector>

namespace transmomo::client {

struct Shake {
  double acceleration = 0;  // mean |a|, pixels per frame squared
  double body_height = 0;   // pixels: nose-neck + spine + thigh + shin, 90th percentile over frames
  int64_t samples = 0;      // (frame, joint) accelerations measured
  double per_height() const { return body_height > 0 ? acceleration / body_height : 0; }
};

// `joints` [frames, 15, 3] in our joint order (model/skeleton.h).
Shake ShakeOf(const std::vector<float>& joints, int64_t frames);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_SHAKE_H_
