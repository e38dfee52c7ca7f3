// 2D sequences -> training batches; see sequence_sampler.h.
#include "training/sequence_sampler.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/resample.h"
#include "model/perturbation.h"
#include "model/skeleton.h"

namespace transmomo {
absl::StatusOr<Clip2d> PrepareTrainingClip(const Keypoints2d& input, double fps,
                                           const Clip2dOptions& options) {
  if (!(fps > 0) || !(options.target_fps > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("frame rates must be positive (source ", fps,
                                                   ", target ", options.target_fps, ")"));
  }
  absl::StatusOr<PreparedKeypoints> prepared;
  {
    torch::NoGradGuard no_grad;
    prepared = PrepareKeypoints(input, options.prepare);
  }
  if (!prepared.ok()) return prepared.status();
  auto joints = prepared->joints.contiguous();
  std::vector<float> xy(joints.data_ptr<float>(), joints.data_ptr<float>() + joints.numel());
  Clip2d clip;
  clip.filled_points = prepared->filled_points;
  absl::StatusOr<std::vector<float>> resampled =
      ResampleLinear(xy, kNumJoints * 2, fps, options.target_fps);
  if (!resampled.ok()) return resampled.status();
  clip.xy = *std::move(resampled);
  clip.frames = static_cast<int64_t>(clip.xy.size()) / (kNumJoints * 2);
  for (float v : clip.xy) {
    if (!std::isfinite(v)) return absl::InvalidArgumentError("prepared coordinates are not finite");
  }
  auto all = torch::from_blob(clip.xy.data(), {1, clip.frames, kNumJoints, 2}, torch::kFloat32);
  const double height = RobustBodyHeight(all).item<double>();
  if (!(height > 1e-5)) {  // RobustBodyHeight clamps at 1e-6
    return absl::InvalidArgumentError(
        absl::StrFormat("degenerate body: robust height %g (every limb has zero length)", height));
  }
  return clip;
}

Sequence2dSampler::Sequence2dSampler(std::vector<Clip2d> clips, SamplerOptions options,
                                     uint64_t seed)
    : options_(options), seed_(seed) {
  for (auto& c : clips) {
    if (c.frames >= options_.window) {
      clips_.push_back(std::move(c));
    } else {
      ++short_clips_;
    }
  }
  int64_t acc = 0;
  for (const auto& c : clips_) {
    acc += c.frames - options_.window + 1;
    cumulative_.push_back(acc);
    total_frames_ += c.frames;
  }
}

MocapSampler::RawBatch Sequence2dSampler::SampleRaw(int64_t batch, uint64_t index) const {
  TORCH_CHECK(!clips_.empty(), "no 2D sequence has at least ", options_.window, " frames");
  std::mt19937_64 rng = BatchRng(seed_, index);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int64_t t = options_.window;
  MocapSampler::RawBatch raw;
  raw.x = torch::empty({batch, t, kNumJoints, 2});
  auto group = torch::empty({batch, kNumLimbGroups});
  for (int64_t b = 0; b < batch; ++b) {
    const int64_t r = static_cast<int64_t>(unit(rng) * static_cast<double>(cumulative_.back()));
    const size_t c =
        std::upper_bound(cumulative_.begin(), cumulative_.end(), r) - cumulative_.begin();
    const Clip2d& clip = clips_[c];
    const int64_t start = r - (c == 0 ? 0 : cumulative_[c - 1]);
    const bool mirror = options_.mirror && unit(rng) < 0.5;
    float* out = raw.x[b].data_ptr<float>();
    for (int64_t f = 0; f < t; ++f) {
      for (int j = 0; j < kNumJoints; ++j) {
        // A mirrored video: x negated and left / right swapped (y is kept).
        const int src = mirror ? kMirrorJoint[j] : j;
        const float* p = clip.xy.data() + ((start + f) * kNumJoints + src) * 2;
        out[(f * kNumJoints + j) * 2 + 0] = mirror ? -p[0] : p[0];
        out[(f * kNumJoints + j) * 2 + 1] = p[1];
      }
    }
    DrawGroupFactors(options_, &rng, group[b].data_ptr<float>());
  }
  raw.limb_factors = GroupToLimbFactors(group);
  return raw;
}

TrainBatch Sequence2dSampler::Sample(int64_t batch, uint64_t index, const NormStats& stats) const {
  torch::NoGradGuard no_grad;
  return StandardizedLocal(SampleRaw(batch, index), stats, /*with_targets=*/false);
}

torch::Tensor Sequence2dSampler::StatsFrames(int64_t windows) const {
  return StatsFramesOf(windows, [this](int64_t b, uint64_t i) { return SampleRaw(b, i); });
}

NormStats Sequence2dSampler::ComputeStats(int64_t windows) const {
  return StatsOfFrames(StatsFrames(windows));
}

}  // namespace transmomo
