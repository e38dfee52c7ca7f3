// Training on unlabeled 2D keypoint sequences (a detector's output on real videos, paper §4
// "in-the-wild"): PrepareTrainingClip cleans a sequence exactly as inference does
// (keypoint_preparation.h: missing-joint filling, temporal smoothing, neck / mid-hip midpoints)
// and resamples it to the training rate; Sequence2dSampler cuts the clips into the mocap
// sampler's 64-frame windows, optionally mirrored, and makes the limb-scaled copy x' with the
// same factor distribution (paper §3.1, the only perturbation 2D data allows).
//
// A 2D batch has x and x' only: no second view and no same-body pair exist for a video, so
// TrainBatch::ys and ::xv stay undefined and the trainer skips the losses that need them
// (trainer.h lists which terms those are).
//
// Every batch is a pure function of (seed, batch index), as for MocapSampler.
#ifndef TRANSMOMO_TRAINING_SEQUENCE_SAMPLER_H_
#define TRANSMOMO_TRAINING_SEQUENCE_SAMPLER_H_

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "model/keypoint_preparation.h"
#include "model/learning_space.h"
#include "training/mocap_sampler.h"
#include "training/trainer.h"

namespace transmomo {

// One prepared 2D sequence of our 15 joints.
struct Clip2d {
  std::string name;  // source path (a folder of OpenPose frames or a file)
  int64_t frames = 0;
  std::vector<float> xy;      // [frames, 15, 2] pixels (x right, y down), complete, at target_fps
  int64_t filled_points = 0;  // (frame, joint) points filled in by the preparation (source rate)
};

// PrepareOptions for 2D training clips: minimum confidence 0.05, the paper's smoothing (sigma 2
// frames), at least half of the frames with the whole torso.
inline PrepareOptions TrainingPrepareOptions() {
  PrepareOptions o;
  o.min_confidence = 0.05f;
  o.smoothing_sigma = 2.0;
  o.min_valid_fraction = 0.5;
  return o;
}

struct Clip2dOptions {
  // What inference does (server: Engine::Prepare), with the paper's smoothing (sigma 2 frames
  // of the source rate) and a stricter validity rule: a sequence where fewer than half of the
  // frames show both shoulders and both hips is mostly interpolation and is rejected.
  PrepareOptions prepare = TrainingPrepareOptions();
  double target_fps = 30;  // the rate of the mocap windows (Clip3d)
};

// Prepares a detector sequence (pixels, confidence; `fps` frames per second) for training:
// PrepareKeypoints with options.prepare, then linear resampling from `fps` to
// options.target_fps when they differ. Fails (InvalidArgument, with the reason) where
// PrepareKeypoints does (no frames, a joint never seen, too few frames with a torso), on a
// non-positive fps, and on a degenerate body (robust height not above zero).
absl::StatusOr<Clip2d> PrepareTrainingClip(const Keypoints2d& input, double fps,
                                           const Clip2dOptions& options = {});

class Sequence2dSampler {
 public:
  // Clips shorter than options.window frames cannot give a window: they are dropped and
  // counted (num_short_clips); pitch options are unused (the camera is the video's).
  Sequence2dSampler(std::vector<Clip2d> clips, SamplerOptions options, uint64_t seed);

  // Raw windows for batch `index`: x [B, T, 15, 2] pixels, image axes (mirrored for about half
  // when options.mirror), limb factors [B, 14]. xv and y are undefined.
  MocapSampler::RawBatch SampleRaw(int64_t batch, uint64_t index) const;

  // The training batch (x, x') for index `index`, in the learning space of `stats`.
  TrainBatch Sample(int64_t batch, uint64_t index, const NormStats& stats) const;

  // Localized, height-normalized frames [2 * windows * T, 15, 2] of `windows` random windows
  // and their limb-scaled copies (what ComputeStats averages), from indices never used by
  // training batches.
  torch::Tensor StatsFrames(int64_t windows) const;
  NormStats ComputeStats(int64_t windows) const;

  int64_t num_clips() const { return static_cast<int64_t>(clips_.size()); }
  int64_t num_frames() const { return total_frames_; }
  int64_t num_short_clips() const { return short_clips_; }

 private:
  std::vector<Clip2d> clips_;        // only clips with at least `window` frames
  std::vector<int64_t> cumulative_;  // cumulative usable start positions, for weighted picks
  SamplerOptions options_;
  uint64_t seed_;
  int64_t total_frames_ = 0;
  int64_t short_clips_ = 0;
};

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_SEQUENCE_SAMPLER_H_
