// Network shapes and parameter counts against the reference (model-reference.md §2).
#include "model/network.h"

#include <gtest/gtest.h>

#include "model/model_file.h"

namespace transmomo {
namespace {

TEST(NetworkTest, ParameterCountsMatchTheReference) {
  AutoEncoder ae;
  Discriminator disc;
  EXPECT_EQ(CountParameters(*ae->motion_encoder), 212288);
  EXPECT_EQ(CountParameters(*ae->body_encoder), 299712);
  EXPECT_EQ(CountParameters(*ae->view_encoder), 28776);
  EXPECT_EQ(CountParameters(*ae->decoder), 972589);
  EXPECT_EQ(CountParameters(*ae), 1513365);
  EXPECT_EQ(CountParameters(*disc), 163233);
}

TEST(NetworkTest, ShapesAtSeveralLengths) {
  ModelBundle m = NewModel(1);
  m.autoencoder->eval();
  for (int64_t t : {24, 64, 128, 200}) {
    auto x = torch::randn({2, kInputChannels, t});
    auto motion = m.autoencoder->motion_encoder->forward(x);
    EXPECT_EQ(motion.sizes(), torch::IntArrayRef({2, 128, t / 8}));
    auto body_seq = m.autoencoder->body_encoder->ForwardSequence(x);
    auto body = m.autoencoder->body_encoder->Pool(body_seq);
    EXPECT_EQ(body.sizes(), torch::IntArrayRef({2, 256}));
    auto view = m.autoencoder->view_encoder->forward(x);
    EXPECT_EQ(view.sizes(), torch::IntArrayRef({2, 8}));
    auto out = m.autoencoder->decoder->forward(motion, body, view);
    EXPECT_EQ(out.sizes(), torch::IntArrayRef({2, 45, t}));
    EXPECT_EQ(m.discriminator->forward(x).sizes(), torch::IntArrayRef({2, t / 8}));
  }
  // At T = 64 the per-step static codes have 6 steps (64 -> 31 -> 14 -> 6).
  EXPECT_EQ(m.autoencoder->body_encoder->ForwardSequence(torch::randn({1, 30, 64})).size(2), 6);
}

TEST(NetworkTest, InferenceIsDeterministicAndTrainingUsesDropout) {
  ModelBundle m = NewModel(7);
  auto x = torch::randn({1, kInputChannels, 64});
  auto run = [&] {
    auto& ae = *m.autoencoder;
    return ae.decoder->forward(ae.motion_encoder->forward(x), ae.body_encoder->forward(x),
                               ae.view_encoder->forward(x));
  };
  m.autoencoder->eval();
  torch::NoGradGuard no_grad;
  auto a = run(), b = run();
  EXPECT_TRUE(torch::equal(a, b));
  m.autoencoder->train();
  EXPECT_FALSE(torch::allclose(run(), run()));  // dropout is active only in training
}

TEST(NetworkTest, FastDecoderEqualsTheLiteralReference) {
  ModelBundle m = NewModel(9);
  m.autoencoder->eval();
  torch::NoGradGuard no_grad;
  for (int64_t l : {3, 4, 8, 17, 128}) {
    auto motion = torch::randn({2, 128, l}), body = torch::randn({2, 256}),
         view = torch::randn({2, 8});
    auto fast = m.autoencoder->decoder->forward(motion, body, view);
    auto ref = m.autoencoder->decoder->ForwardReference(motion, body, view);
    ASSERT_EQ(fast.sizes(), ref.sizes());
    EXPECT_LT((fast - ref).abs().max().item<float>(), 1e-4 * (1 + ref.abs().max().item<float>()))
        << "L=" << l;
  }
}

TEST(NetworkTest, PreparedInferenceKernelsGiveTheSameDecode) {
  ModelBundle m = NewModel(10);
  m.autoencoder->eval();
  torch::NoGradGuard no_grad;
  auto& dec = *m.autoencoder->decoder;
  dec.PrepareInference();
  for (int64_t l : {3, 16, 40}) {
    auto motion = torch::randn({1, 128, l}), body = torch::randn({1, 256}),
         view = torch::randn({1, 8});
    auto ref = dec.ForwardReference(motion, body, view);
    EXPECT_LT((dec.forward(motion, body, view) - ref).abs().max().item<float>(),
              1e-4 * (1 + ref.abs().max().item<float>()))
        << "L=" << l;
  }
}

TEST(NetworkTest, FastDecoderGradientsEqualTheReference) {
  // Every parameter's gradient and the codes' gradients, at lengths where the end outputs
  // overlap (3), touch the middle (4, 5) and leave a long middle (17).
  ModelBundle m = NewModel(9);
  m.autoencoder->eval();
  auto& dec = *m.autoencoder->decoder;
  for (int64_t l : {3, 4, 5, 17}) {
    auto motion = torch::randn({2, 128, l}).requires_grad_(true);
    auto body = torch::randn({2, 256}).requires_grad_(true);
    auto view = torch::randn({2, 8}).requires_grad_(true);
    std::vector<torch::Tensor> inputs{motion, body, view};
    for (const auto& p : dec.parameters()) inputs.push_back(p);
    auto weights = torch::randn({2, 45, 8 * l});  // a loss whose gradient is not uniform
    auto fast = torch::autograd::grad({(dec.forward(motion, body, view) * weights).sum()}, inputs);
    auto ref =
        torch::autograd::grad({(dec.ForwardReference(motion, body, view) * weights).sum()}, inputs);
    ASSERT_EQ(fast.size(), ref.size());
    for (size_t i = 0; i < fast.size(); ++i) {
      EXPECT_LT((fast[i] - ref[i]).abs().max().item<float>(),
                1e-4 * (1 + ref[i].abs().max().item<float>()))
          << "L=" << l << " input " << i;
    }
  }
}

TEST(NetworkTest, StaticEncoderIsTheLiteralAvgPoolNetwork) {
  // The body encoder pools pairs of steps with a reshape-and-mean; the reference uses
  // avg_pool1d(2, 2), which drops a trailing odd step (T = 64: 62 -> 31 -> 29 -> 14 -> 12 -> 6).
  namespace F = torch::nn::functional;
  ModelBundle m = NewModel(11);
  auto& enc = *m.autoencoder->body_encoder;
  auto params = enc.named_parameters();
  auto x = torch::randn({3, kInputChannels, 64}).requires_grad_(true);
  auto literal = x.narrow(1, 0, kStructureChannels);
  for (int i = 0; i < 3; ++i) {
    const std::string conv = "conv" + std::to_string(i);
    literal =
        F::conv1d(F::pad(literal, F::PadFuncOptions({2, 2}).mode(torch::kReflect)),
                  params[conv + ".weight"], F::Conv1dFuncOptions().bias(params[conv + ".bias"]));
    literal = F::avg_pool1d(F::leaky_relu(literal, F::LeakyReLUFuncOptions().negative_slope(0.2)),
                            F::AvgPool1dFuncOptions(2).stride(2));
  }
  auto ours = enc.ForwardSequence(x);
  ASSERT_EQ(ours.sizes(), literal.sizes());
  EXPECT_LT((ours - literal).abs().max().item<float>(), 1e-5);
  auto weights = torch::randn_like(literal);
  auto g_ours = torch::autograd::grad({(ours * weights).sum()}, {x, params["conv0.weight"]});
  auto g_literal = torch::autograd::grad({(literal * weights).sum()}, {x, params["conv0.weight"]});
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT((g_ours[i] - g_literal[i]).abs().max().item<float>(),
              1e-5 * (1 + g_literal[i].abs().max().item<float>()));
  }
}

TEST(NetworkTest, SeededInitialisationIsReproducible) {
  ModelBundle a = NewModel(3), b = NewModel(3), c = NewModel(4);
  auto pa = a.autoencoder->parameters(), pb = b.autoencoder->parameters();
  auto pc = c.autoencoder->parameters();
  EXPECT_TRUE(torch::equal(pa[0], pb[0]));
  EXPECT_FALSE(torch::equal(pa[0], pc[0]));
}

}  // namespace
}  // namespace transmomo
