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
  ModelBundle m = NewModel(9);
  m.autoencoder->eval();
  auto motion = torch::randn({2, 128, 8}), body = torch::randn({2, 256}), view = torch::randn({2, 8});
  auto& dec = *m.autoencoder->decoder;
  dec.forward(motion, body, view).pow(2).sum().backward();
  auto fast = dec.parameters()[0].grad().clone();
  dec.zero_grad();
  dec.ForwardReference(motion, body, view).pow(2).sum().backward();
  auto ref = dec.parameters()[0].grad();
  EXPECT_LT((fast - ref).abs().max().item<float>(), 1e-3 * (1 + ref.abs().max().item<float>()));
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
