// network_rate.h: running the network at the frame rate it was trained at. The motion encoder
// and the decoder learned motion sampled at kNetworkFps (64-frame windows of 30 fps mocap), and
// their error grows on slower clips. A clip slower than kMinNativeFps is therefore resampled up
// to kNetworkFps (linearly in time, ResampleLinear) before the network, and the result is
// resampled back to the clip's own frames.
//
// What it gains on the ground-truth benchmark at 15, 24, 60 and 120 fps, and why faster clips
// are left at their rate: model/MODEL.md (the frame-rate table, transmomo-eval --fps F
// --min_native_fps 0 or 29).
//
// Shapes: joints [frames, 15, D] (any unit, any D) in and out; times: frame k of a clip at fps
// lies at k / fps seconds.
#ifndef TRANSMOMO_MODEL_NETWORK_RATE_H_
#define TRANSMOMO_MODEL_NETWORK_RATE_H_

#include <torch/torch.h>

#include <cstdint>

namespace transmomo {

inline constexpr double kNetworkFps = 30.0;
// Clips at this rate or faster go to the network as they are (29.97 fps video included).
inline constexpr double kMinNativeFps = 29.0;

// How one clip goes through the network.
class NetworkRate {
 public:
  // A clip of `frames` frames at `fps` (> 0); `min_native_fps` is kMinNativeFps but for
  // experiments (0 never converts).
  NetworkRate(int64_t frames, double fps, double min_native_fps = kMinNativeFps);

  bool converted() const { return converted_; }
  int64_t frames() const { return frames_; }
  // Frames the network sees: round((frames - 1) * kNetworkFps / fps) + 1 when converted, else
  // frames. Their rate, network_fps(), is the one within half a frame of kNetworkFps at which
  // the first and last frames fall on the clip's first and last (exactly 30 for 15 fps clips),
  // so motion linear in time comes back unchanged.
  int64_t network_frames() const { return network_frames_; }
  double network_fps() const { return network_fps_; }

  // [frames, 15, D] -> [network_frames, 15, D]; the input itself when not converted.
  torch::Tensor ToNetwork(const torch::Tensor& joints) const;
  // [network_frames, 15, D] -> [frames, 15, D]; the input itself when not converted.
  torch::Tensor FromNetwork(const torch::Tensor& joints) const;

 private:
  int64_t frames_;
  double fps_;
  bool converted_;
  int64_t network_frames_;
  double network_fps_;
};

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_NETWORK_RATE_H_
