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

TEST(TimeMajorNetworkTest, ABatchEqualsOnePassPerSequence) {
  // Sequences of different lengths (the shortest, a window's worth, an odd multiple of 8) in
  // one pass: each sequence's codes and decode as alone; a code one job does not want is left
  // untouched in its buffer.
  ModelBundle m = NewModel(23);
  m.autoencoder->eval();
  TimeMajorNetwork fast(m.autoencoder);
  torch::InferenceMode guard;
  torch::manual_seed(3);
  const std::vector<int64_t> lengths = {64, 24, 136};
  const int64_t n = static_cast<int64_t>(lengths.size());
  std::vector<std::vector<float>> x, motion(n), body(n), view(n), decoded(n);
  std::vector<TimeMajorNetwork::EncodeJob> encode(n);
  for (int64_t i = 0; i < n; ++i) {
    x.push_back(TimeMajor(torch::randn({1, kInputChannels, lengths[i]})));
    motion[i].assign((lengths[i] / 8) * kMotionCodeChannels, 0.f);
    body[i].assign(kBodyCodeChannels, 0.f);
    view[i].assign(kViewCodeChannels, -7.f);
    encode[i].x = x[i].data(), encode[i].tp = lengths[i], encode[i].motion = motion[i].data();
    encode[i].body = body[i].data();
    encode[i].view = i == 1 ? nullptr : view[i].data();
  }
  fast.Encode(encode.data(), n);
  std::vector<TimeMajorNetwork::DecodeJob> decode(n);
  for (int64_t i = 0; i < n; ++i) {
    decoded[i].assign(lengths[i] * kOutputChannels, 0.f);
    decode[i].motion = motion[i].data(), decode[i].l = lengths[i] / 8;
    decode[i].body = body[i].data(), decode[i].view = view[i].data();
    decode[i].decoded = decoded[i].data();
  }
  fast.Decode(decode.data(), n);
  auto tensor = [](std::vector<float>& v) {
    return torch::from_blob(v.data(), {static_cast<int64_t>(v.size())}, torch::kFloat32);
  };
  for (int64_t i = 0; i < n; ++i) {
    std::vector<float> m1(motion[i].size()), b1(kBodyCodeChannels), v1(kViewCodeChannels);
    fast.EncodeMotion(x[i].data(), lengths[i], m1.data());
    fast.EncodeStructure(x[i].data(), lengths[i], b1.data(), v1.data());
    EXPECT_LT(RelativeError(m1, tensor(motion[i])), 1e-6) << "motion " << i;
    EXPECT_LT(RelativeError(b1, tensor(body[i])), 1e-6) << "body " << i;
    if (i == 1) {
      EXPECT_EQ(view[i], std::vector<float>(kViewCodeChannels, -7.f)) << "an unwanted view code";
    } else {
      EXPECT_LT(RelativeError(v1, tensor(view[i])), 1e-6) << "view " << i;
    }
    std::vector<float> d1(decoded[i].size());
    fast.Decode(motion[i].data(), lengths[i] / 8, body[i].data(), view[i].data(), d1.data());
    EXPECT_LT(RelativeError(d1, tensor(decoded[i])), 1e-6) << "decode " << i;
  }
}

}  // namespace
}  // namespace transmomo
