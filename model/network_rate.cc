// Running the network at its training frame rate; see network_rate.h.
#include "model/network_rate.h"

#include <cmath>
#include <vector>

namespace transmomo {

torch::Tensor ResampleJoints(const torch::Tensor& joints, double src_fps, double dst_fps,
                             int64_t out_frames) {
  const int64_t t = joints.size(0);
  // Position of each output frame in input frames, as double: k * src / dst.
  auto position = torch::arange(out_frames, torch::kFloat64) * (src_fps / dst_fps);
  position = position.clamp_max(static_cast<double>(t - 1));
  auto lower = (position + 1e-9).floor().clamp_max(static_cast<double>(t - 1));
  auto weight = (position - lower).clamp_min(0.0).to(joints.scalar_type());
  auto i0 = lower.to(torch::kLong);
  auto i1 = (i0 + 1).clamp_max(t - 1);
  auto a = joints.index_select(0, i0), b = joints.index_select(0, i1);
  std::vector<int64_t> shape(joints.dim(), 1);
  shape[0] = out_frames;
  weight = weight.view(shape);
  return a + weight * (b - a);
}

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
  return ResampleJoints(joints, fps_, network_fps_, network_frames_);
}

torch::Tensor NetworkRate::FromNetwork(const torch::Tensor& joints) const {
  if (!converted_) return joints;
  return ResampleJoints(joints, network_fps_, fps_, frames_);
}

}  // namespace transmomo
