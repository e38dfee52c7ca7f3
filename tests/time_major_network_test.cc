// TimeMajorNetwork (the BLAS inference pass) against the LibTorch modules it re-lays out: the
// same codes and the same decode, up to float rounding, at several lengths, with random weights
// and with the shipped model.
#include "model/time_major_network.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "model/model_file.h"

namespace transmomo {
namespace {

// [1, C, T] -> [T, C] floats (time-major).
std::vector<float> TimeMajor(const torch::Tensor& x) {
  auto t = x.squeeze(0).t().contiguous();
  return std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
}

// Largest |a - b| relative to (1 + max |b|).
double RelativeError(const std::vector<float>& a, const torch::Tensor& b) {
  auto bt = b.contiguous();
  EXPECT_EQ(static_cast<int64_t>(a.size()), bt.numel());
  auto av = torch::from_blob(const_cast<float*>(a.data()), {bt.numel()}, torch::kFloat32);
  return (av - bt.view({-1})).abs().max().item<double>() / (1 + bt.abs().max().item<double>());
}

void ExpectSameAsModules(ModelBundle& m, uint64_t seed) {
  m.autoencoder->eval();
  m.autoencoder->decoder->PrepareInference();
  TimeMajorNetwork fast(m.autoencoder);
  torch::InferenceMode guard;
  torch::manual_seed(seed);
  auto& ae = *m.autoencoder;
  for (int64_t tp : {24, 32, 64, 136, 512}) {
    auto x = torch::randn({1, kInputChannels, tp});
    const auto xt = TimeMajor(x);

    std::vector<float> motion((tp / 8) * kMotionCodeChannels);
    fast.EncodeMotion(xt.data(), tp, motion.data());
    auto ref_motion = ae.motion_encoder->forward(x);  // [1, 128, L]
    EXPECT_LT(RelativeError(motion, ref_motion.squeeze(0).t()), 1e-5) << "motion, T=" << tp;

    std::vector<float> body(kBodyCodeChannels), view(kViewCodeChannels);
    fast.EncodeStructure(xt.data(), tp, body.data(), view.data());
    auto ref_body = ae.body_encoder->forward(x).squeeze(0);
    auto ref_view = ae.view_encoder->forward(x).squeeze(0);
    EXPECT_LT(RelativeError(body, ref_body), 1e-5) << "body, T=" << tp;
    EXPECT_LT(RelativeError(view, ref_view), 1e-5) << "view, T=" << tp;

    // Decode the reference codes with both, so that the decoder is compared on equal inputs.
    const int64_t l = tp / 8;
    auto m_tm = TimeMajor(ref_motion);
    auto b = ref_body.contiguous(), v = ref_view.contiguous();
    std::vector<float> decoded(8 * l * kOutputChannels);
    fast.Decode(m_tm.data(), l, b.data_ptr<float>(), v.data_ptr<float>(), decoded.data());
    auto ref_decoded = ae.decoder->ForwardReference(ref_motion, b.unsqueeze(0), v.unsqueeze(0));
    EXPECT_LT(RelativeError(decoded, ref_decoded.squeeze(0).t()), 1e-5) << "decode, T=" << tp;
  }
}

TEST(TimeMajorNetworkTest, EqualsTheModulesWithRandomWeights) {
  ModelBundle m = NewModel(21);
  ExpectSameAsModules(m, 1);
}

TEST(TimeMajorNetworkTest, EqualsTheModulesWithTheShippedWeights) {
  if (!std::filesystem::exists(TRANSMOMO_SHIPPED_MODEL)) {
    GTEST_SKIP() << "no shipped model at " << TRANSMOMO_SHIPPED_MODEL;
  }
  auto m = LoadModel(TRANSMOMO_SHIPPED_MODEL);
  ASSERT_TRUE(m.ok()) << m.status();
  ExpectSameAsModules(*m, 2);
}

TEST(TimeMajorNetworkTest, ShortestDecodeHasEveryEndSampleRight) {
  // L = 3: the head and tail end samples overlap the whole output (6 of 6 frames at each layer
  // boundary are end samples at the first layer).
  ModelBundle m = NewModel(22);
  m.autoencoder->eval();
  TimeMajorNetwork fast(m.autoencoder);
  torch::InferenceMode guard;
  auto motion = torch::randn({1, kMotionCodeChannels, 3}), body = torch::randn({kBodyCodeChannels}),
       view = torch::randn({kViewCodeChannels});
  auto mt = TimeMajor(motion);
  std::vector<float> decoded(24 * kOutputChannels);
  fast.Decode(mt.data(), 3, body.data_ptr<float>(), view.data_ptr<float>(), decoded.data());
  auto ref = m.autoencoder->decoder->ForwardReference(motion, body.unsqueeze(0), view.unsqueeze(0));
  EXPECT_LT(RelativeError(decoded, ref.squeeze(0).t()), 1e-5);
}

}  // namespace
}  // namespace transmomo
