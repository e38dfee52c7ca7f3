// Turns 3D motion-capture clips into 2D training batches: random 64-frame windows seen by an
// orthographic camera at a random yaw (full circle, relative to the window's mean facing) and a
// small pitch, optionally mirrored, limb-scaled (the x -> x' perturbation), plus
//   xv: the same window seen from a second view b (the truth of a view change), and
//   y': a window of the same body (same bone lengths, another motion) seen from view b,
//       limb-scaled with x''s factors (the cross-motion and cross-view targets).
// With real bodies (SamplerOptions::bodies), a share of the windows is first moved onto one of
// them (mocap/body_transfer.h: limb directions kept, the body's lengths), and y' is then a
// window of any clip moved onto the same body: a real body, then the paper's limb scaling.
//
// Every batch is a pure function of (seed, batch index): a resumed run draws exactly the
// batches an uninterrupted one would, whatever thread produces them.
#ifndef TRANSMOMO_TRAINING_MOCAP_SAMPLER_H_
#define TRANSMOMO_TRAINING_MOCAP_SAMPLER_H_

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "mocap/body_transfer.h"
#include "model/learning_space.h"
#include "model/synthetic_motion.h"
#include "training/trainer.h"

namespace transmomo {

// One clip of our 15 joints in 3D.
struct Clip3d {
  std::string name;         // file path or id
  std::string performer;    // who performed it (the validation split holds out whole performers)
  std::string skeleton_id;  // clips with identical bone lengths share it
  int64_t frames = 0;
  std::vector<float> xyz;  // [frames, 15, 3], metres, Y up, at 30 fps; neck/mid-hip midpoints
};

// A synthetic clip (SynthesizeMotion) of `body` performing `options`, named `name`; `performer`
// is also its skeleton id (one body). For tests and benchmarks that need training data.
Clip3d SyntheticClip(const BodyShape& body, const SyntheticOptions& options, std::string name,
                     const std::string& performer);

struct SamplerOptions {
  int64_t window = 64;  // frames per training window
  double pitch_min_deg = -15;
  double pitch_max_deg = 15;
  bool mirror = true;    // left/right mirror half of the windows
  double limb_lo = 0.5;  // limb factors U(lo, hi), global x local (paper §3.1)
  double limb_hi = 2.0;
  // Real bodies (metres) that a share `body_fraction` of the windows is moved onto, one drawn
  // uniformly per window; empty: every window on its clip's own body.
  std::vector<mocap::Body15> bodies;
  double body_fraction = 0.5;
  // Each chosen body blended with the window's own, limb by limb: own^(1-u) x real^u, u
  // uniform in [0, 1] per window (bodies between the clip's skeleton and the real one).
  bool body_blend = false;
};

// Projects a window [T, 15, 3] (metres, Y up) to image-like 2D [T, 15, 2] (x right, y down,
// metres): the body is turned by `yaw` about the vertical axis, the camera tilted by `pitch`
// (positive looks down), orthographic, viewing along -Z. `mirror` swaps left and right first.
void ProjectWindow(const float* xyz, int64_t frames, double yaw, double pitch, bool mirror,
                   float* out);

// The yaw that turns a window [T, 15, 3] (mirrored first if `mirror`) so that its mean facing is
// +Z, toward a camera at yaw 0: its time-mean right-pointing axis
// ((RShoulder - LShoulder) + (RHip - LHip)) / 2 goes to -X. ProjectWindow(yaw = heading + a)
// then shows the body from the body-relative view a.
double WindowHeading(const float* xyz, int64_t frames, bool mirror);

// Scales the root's displacement from its first-frame position by ratio [B]: joints
// [B, T, 15, 2]. Used after ScaleLimbs so that a bigger body also travels proportionally farther
// (its velocity in body heights stays that of the unscaled motion).
torch::Tensor ScaleRootTrajectory(const torch::Tensor& joints, const torch::Tensor& ratio);

class MocapSampler {
 public:
  MocapSampler(std::vector<Clip3d> clips, SamplerOptions options, uint64_t seed);

  // Raw windows for batch `index`: x, xv, y [B, T, 15, 2] (metres, image axes) where xv is x's
  // window from view b and y another window of a clip with the same skeleton_id, from view b;
  // limb factors [B, 14].
  struct RawBatch {
    torch::Tensor x, xv, y, limb_factors;
  };
  RawBatch SampleRaw(int64_t batch, uint64_t index) const;

  // The training batch for index `index`, in the learning space of `stats`.
  TrainBatch Sample(int64_t batch, uint64_t index, const NormStats& stats) const;

  // Learning-space statistics from `windows` random windows (x and x').
  NormStats ComputeStats(int64_t windows) const;
  // The localized frames [2 * windows * T, 15, 2] that ComputeStats averages (x and x'), from
  // batch indices never used by training (the top of the range).
  torch::Tensor StatsFrames(int64_t windows) const;

  int64_t num_clips() const { return static_cast<int64_t>(clips_.size()); }
  int64_t num_frames() const { return total_frames_; }

 private:
  std::vector<Clip3d> clips_;        // only clips with at least `window` frames
  std::vector<int64_t> cumulative_;  // cumulative usable start positions, for weighted picks
  std::vector<std::vector<int>> same_body_;  // per clip: clips with the same skeleton_id
  std::vector<mocap::SourceFrame> frames_;   // per clip: its ground and leg length
  std::vector<mocap::Body15> own_bodies_;    // per clip: its median body
  SamplerOptions options_;
  uint64_t seed_;
  int64_t total_frames_ = 0;
};

// Shared by the mocap and the 2D samplers (sequence_sampler.h):
// the random stream of batch `index` of a sampler seeded with `seed` (SplitMix64-mixed).
std::mt19937_64 BatchRng(uint64_t seed, uint64_t index);
// One window's 8 limb-group factors: a global and a local factor per group, each
// U(options.limb_lo, options.limb_hi), multiplied (paper §3.1); written to out[0..7].
void DrawGroupFactors(const SamplerOptions& options, std::mt19937_64* rng, float* out);
// The localized frames [2 * windows * T, 15, 2] (x and x') of raw batches drawn by
// `sample_raw(batch, index)` in chunks of 256 from the top of the index range, which training
// batches never use: what the learning-space statistics average.
torch::Tensor StatsFramesOf(
    int64_t windows, const std::function<MocapSampler::RawBatch(int64_t, uint64_t)>& sample_raw);
// Statistics of localized frames [N, 15, 2]: per-joint mean and std (std at least 1e-4), what
// the samplers' ComputeStats give for their StatsFrames.
NormStats StatsOfFrames(const torch::Tensor& frames);

// Localized, height-normalized joints of x, x', y' and xv (xv in x's body heights) for a raw
// batch: what ToLearningSpace feeds to Standardize. Null outputs are skipped.
void PerturbedLocal(const MocapSampler::RawBatch& raw, torch::Tensor* x_local,
                    torch::Tensor* xs_local, torch::Tensor* ys_local,
                    torch::Tensor* xv_local = nullptr);
// The training batch of a raw batch: PerturbedLocal's x and x' (and y' and xv when
// `with_targets`), standardized with `stats`.
TrainBatch StandardizedLocal(const MocapSampler::RawBatch& raw, const NormStats& stats,
                             bool with_targets);

// Splits clips by performer: a seeded, reproducible choice of whole performers whose clips
// total about `fraction` of the frames goes to validation (at least one performer).
void SplitByPerformer(const std::vector<Clip3d>& clips, double fraction, uint64_t seed,
                      std::vector<Clip3d>* train, std::vector<Clip3d>* validation);

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_MOCAP_SAMPLER_H_
