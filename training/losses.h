// Loss functions of TransMoMo (../shared/notes/model-reference.md §3.3).
#ifndef TRANSMOMO_TRAINING_LOSSES_H_
#define TRANSMOMO_TRAINING_LOSSES_H_

#include <torch/torch.h>

namespace transmomo {

// Mean absolute error.
torch::Tensor L1(const torch::Tensor& a, const torch::Tensor& b);

// The reference's temporal triplet loss between per-step codes a and b, [B, C, T']: with
// cosine similarities S_aa, S_bb (within) and S_ab (across) of every pair of time steps, the
// differences S_ab - S_aa and S_ab^T - S_bb are stacked (2B rows of T'^2 values); the largest
// neg_fraction of each row are kept and the loss is mean(max(0, diff + margin)). It pushes codes
// of a sequence to be more similar to each other than to those of the other sequence.
torch::Tensor TemporalTripletLoss(const torch::Tensor& a, const torch::Tensor& b,
                                  double neg_fraction = 0.5, double margin = 0.2);

// LSGAN terms: generator mean((D(fake) - 1)^2); discriminator mean(D(fake)^2) +
// mean((D(real)-1)^2).
torch::Tensor LsganGenerator(const torch::Tensor& fake_logits);
torch::Tensor LsganDiscriminator(const torch::Tensor& fake_logits,
                                 const torch::Tensor& real_logits);

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_LOSSES_H_
