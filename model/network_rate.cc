// Running the network at its training frame rate; see network_rate.h.
#include "model/network_rate.h"

#include <cmath>
#include <vector>

#include "common/resample.h"

namespace transmomo {
namespace {

// joints [T, 15, D] at src_fps -> [out_frames, 15, D] at dst_fps, by the project's linear-in-time
// resampler (common/resample.h); the rates put the last frames together, so it gives
// exactly out_frames.
torch::Tensor Resample(const torch::Tensor& joints, double src_fps, double dst_fps,
                       int64_t out_frames) {
  const auto in = joints.to(torch::kFloat32).contiguous();
  const int64_t per_frame = in.numel() / in.size(0);
  absl::StatusOr<std::vector<float>> out =
      ResampleLinear(std::vector<float>(in.data_ptr<float>(), in.data_ptr<float>() + in.numel()),
                     static_cast<int>(per_frame), src_fps, dst_fps);
  TORCH_CHECK(out.ok(), out.status().ToString());
  TORCH_CHECK(static_cast<int64_t>(out->size()) == out_frames * per_frame, "resampled to ",
              out->size() / per_frame, " frames, expected ", out_frames);
  std::vector<int64_t> shape = in.sizes().vec();
  shape[0] = out_frames;
  return torch::from_blob(out->data(), shape, torch::kFloat32).clone().to(joints.scalar_type());
}

}  // namespace

NetworkRate::NetworkRate(int64_t frames, double fps, double min_native_fps)
    : frames_(frames),
      fps_(fps),
      converted_(frames > 1 && fps > 0 && fps < min_native_fps),
      network_frames_(frames),
      network_fps_(fps) {
  if (converted_) {
    network_frames_ = std::llround((frames - 1) * kNetworkFps / fps) + 1;
    network_fps_ = (network_frames_ - 1) * fps / (frames - 1);
  }
}

torch::Tensor NetworkRate::ToNetwork(const torch::Tensor& joints) const {
  if (!converted_) return joints;
  return Resample(joints, fps_, network_fps_, network_frames_);
}

torch::Tensor NetworkRate::FromNetwork(const torch::Tensor& joints) const {
  if (!converted_) return joints;
  return Resample(joints, network_fps_, fps_, frames_);
}

}  // namespace transmomo
