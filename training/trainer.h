// One TransMoMo training step (auto-encoder update, then discriminator update) with every loss
// of ../shared/notes/model-reference.md §3.3, the two Adam optimizers of §3.4 and a StepLR
// schedule, plus the optional cross-motion structure loss. Its whole state
// (weights, optimizer moments, step, random generators) goes into a checkpoint file so that a
// resumed run takes exactly the step an uninterrupted one would.
#ifndef TRANSMOMO_TRAINING_TRAINER_H_
#define TRANSMOMO_TRAINING_TRAINER_H_

#include <torch/torch.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "model/model_file.h"

namespace transmomo {

struct LossWeights {
  double recon = 10;          // reconstruction of x and x_s
  double cross = 4;           // cross reconstruction x <-> x_s (limb-scaled copy)
  double inv_view_ls = 2;     // view code invariant to limb scaling
  double inv_motion_ls = 2;   // motion code invariant to limb scaling
  double inv_body_rot = 2;    // body code invariant to rotation
  double inv_motion_rot = 2;  // motion code invariant to rotation
  double gan = 2;             // adversarial (generator side; the discriminator loss uses it too)
  double triplet_body = 10;
  double triplet_view = 10;
  double cross_motion = 4;      // decode(motion(x), body(y'), view(x)) = x'
  double cross_motion_inv = 2;  // body(x') = body(y')
  double cross_view = 4;        // decode(motion(x), body(x), view(y')) = x seen from y''s view
  double inv_motion_view = 2;   // motion(x seen from another view) = motion(x)
};

struct TrainOptions {
  LossWeights weights;
  bool use_cross = true;  // the paper's ablation switches (Table 2)
  bool use_triplet = true;
  bool use_adversarial = true;
  bool use_cross_motion = true;  // needs batches with a same-body pair (mocap)
  bool use_cross_view = true;    // needs batches with a second true view (mocap)
  double lr = 2e-4;
  double weight_decay = 1e-4;
  int64_t total_steps = 20000;
  int64_t lr_step = 0;  // StepLR period; 0 = total_steps / 10 (the paper's 20k of 200k)
  double lr_gamma = 0.5;
  int num_views = 3;    // K rotations per step
  bool dropout = true;  // the decoder's Dropout(0.2); off only for exactness tests
};

// One batch, every tensor [B, 30, T] in the learning space (standardized, T = 64 frames).
// Rows [0, P) may carry mocap-only targets (P = ys.size(0), 0 when ys is undefined); rows
// [P, B) are 2D-only samples (batch_mix.h puts the mocap rows first).
//
// Which losses a 2D-only sample gets. Defined from the 2D input x alone (its limb-scaled copy
// x' is made from x; the rotations R_k turn the network's OWN 3D decode, so they need no
// truth), computed on all B rows:
//   recon, cross (cross reconstruction x <-> x'), inv_view_ls, inv_motion_ls (limb-scaling
//   invariance), triplet_body, inv_motion_rot, inv_body_rot, triplet_view (rotation
//   invariance and the view triplet on R_k of the decode), gan and disc (adversarial: real = x).
//   These are the paper's losses, so a 2D-only run trains exactly the paper's objective.
// Need mocap, computed on rows [0, P) only:
//   cross_motion, cross_motion_inv: y' is another window of the SAME performer,
//     which a video does not give;
//   cross_view, inv_motion_view: xv is the same window seen from a true second camera.
//   The eval-only retarget_mse_* diagnostics use y' too.
struct TrainBatch {
  torch::Tensor x;   // source windows [B, 30, T]
  torch::Tensor xs;  // x limb-scaled (x') [B, 30, T]
  torch::Tensor ys;  // [P, 30, T]: another window of the same body as x's first P rows,
                     // limb-scaled with the same factors (y'), seen from view b; undefined when
                     // no row has a same-body pair (2D-only)
  torch::Tensor xv;  // [P, 30, T]: x's first P windows seen from view b, in x's body heights;
                     // undefined for 2D-only batches
};

using LossValues = std::map<std::string, double>;

// Copies each parameter of `from` into the parameter of the same name of `to` (modules of the
// same architecture), outside autograd: a checkpoint's weights, or a fine-tune's init model.
void CopyParameters(const torch::nn::Module& from, torch::nn::Module& to);

class Trainer {
 public:
  Trainer(ModelBundle* model, const TrainOptions& options, uint64_t seed);

  // Runs one step and returns the loss terms (unweighted) and "total" (weighted sum).
  LossValues Step(const TrainBatch& batch);
  // Losses of a batch without updating anything (eval mode, no dropout), plus diagnostics:
  // "recon_error_bh" (mean 2D distance between x and its reconstruction over the 14
  // hip-relative joints, in body heights) and, with mocap rows, "retarget_mse_*".
  LossValues Evaluate(const TrainBatch& batch);

  // Called with a network's parameters after each backward pass and before its optimizer
  // step (data-parallel training averages the gradients across processes here).
  using GradientHook = std::function<void(const std::vector<torch::Tensor>& parameters)>;
  void set_gradient_hook(GradientHook hook) { gradient_hook_ = std::move(hook); }

  int64_t step() const { return step_; }
  double learning_rate() const;
  const TrainOptions& options() const { return options_; }

  // Writes model, optimizer moments, step and generator states atomically to `path`.
  absl::Status SaveCheckpoint(const std::string& path) const;
  // Restores everything SaveCheckpoint wrote (the model must have the same architecture).
  absl::Status LoadCheckpoint(const std::string& path);

 private:
  struct Forward;
  Forward RunForward(const TrainBatch& batch, const torch::Tensor& yaws);
  void UpdateLearningRate();

  ModelBundle* model_;
  TrainOptions options_;
  std::unique_ptr<torch::optim::Adam> ae_opt_;
  std::unique_ptr<torch::optim::Adam> disc_opt_;
  mutable torch::Generator generator_;  // get_state() is non-const in LibTorch
  GradientHook gradient_hook_;
  int64_t step_ = 0;
};

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_TRAINER_H_
