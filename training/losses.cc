// Loss functions; see losses.h.
#include "training/losses.h"

#include <cmath>

namespace transmomo {

torch::Tensor L1(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().mean(); }

torch::Tensor TemporalTripletLoss(const torch::Tensor& a, const torch::Tensor& b,
                                  double neg_fraction, double margin) {
  namespace F = torch::nn::functional;
  auto na = F::normalize(a, F::NormalizeFuncOptions().dim(1).eps(1e-8));
  auto nb = F::normalize(b, F::NormalizeFuncOptions().dim(1).eps(1e-8));
  // Cosine similarities of every pair of steps, [B, T', T']. Broadcast products summed over the
  // channels rather than bmm: for T' x T' matrices LibTorch's CPU bmm loops over the batch with a
  // tensor view per item, which cost more than the rest of the loss together.
  auto similarity = [](const torch::Tensor& u, const torch::Tensor& v) {
    return (u.unsqueeze(3) * v.unsqueeze(2)).sum(1);
  };
  auto s_aa = similarity(na, na);
  auto s_bb = similarity(nb, nb);
  auto s_ab = similarity(na, nb);
  auto d1 = (s_ab - s_aa).flatten(1);
  auto d2 = (s_ab.transpose(1, 2) - s_bb).flatten(1);
  auto diff = torch::cat({d1, d2}, 0);  // [2B, T'^2]
  const int64_t n = diff.size(1);
  const int64_t keep = std::max<int64_t>(1, std::llround(neg_fraction * static_cast<double>(n)));
  auto top = std::get<0>(diff.topk(keep, /*dim=*/1));
  return (top + margin).clamp_min(0).mean();
}

torch::Tensor LsganGenerator(const torch::Tensor& fake_logits) {
  return (fake_logits - 1).pow(2).mean();
}

torch::Tensor LsganDiscriminator(const torch::Tensor& fake_logits,
                                 const torch::Tensor& real_logits) {
  return fake_logits.pow(2).mean() + (real_logits - 1).pow(2).mean();
}

}  // namespace transmomo
