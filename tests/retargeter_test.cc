// The service-facing model operations: every length comes back whole, windowing reproduces the
// single pass, the round trip through the learning space is exact, inference is deterministic,
// missing joints are filled.
#include "model/retargeter.h"

#include <gtest/gtest.h>

#include "model/keypoint_preparation.h"
#include "model/learning_space.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

// Synthetic dance projected to pixels: [T, 15, 2], a person ~ 300 px tall.
torch::Tensor DancePixels(int64_t frames, double phase = 0) {
  SyntheticOptions o;
  o.style = SyntheticStyle::kDance;
  o.frames = frames;
  o.phase = phase;
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  auto t = torch::from_blob(xyz.data(), {frames, kNumJoints, 3}).clone();
  auto x = t.select(2, 0) * 200 + 640, y = 500 - t.select(2, 1) * 200;
  return torch::stack({x, y}, 2);
}

Retargeter MakeRetargeter(RetargeterOptions options = {}) {
  ModelBundle m = NewModel(3);
  m.stats.mean = torch::zeros({15, 2});
  m.stats.std = torch::full({15, 2}, 0.2);
  return Retargeter(std::move(m), options);
}

TEST(RetargeterTest, PaddedLengths) {
  EXPECT_EQ(Retargeter::PaddedLength(1), 24);
  EXPECT_EQ(Retargeter::PaddedLength(24), 24);
  EXPECT_EQ(Retargeter::PaddedLength(25), 32);
  EXPECT_EQ(Retargeter::PaddedLength(64), 64);
  auto x = torch::arange(3, torch::kFloat32);
  EXPECT_TRUE(torch::equal(Retargeter::PadTime(x, 8),
                           torch::tensor({0.f, 1.f, 2.f, 1.f, 0.f, 1.f, 2.f, 1.f})));
  EXPECT_TRUE(torch::equal(Retargeter::PadTime(torch::ones({1}), 4), torch::ones({4})));
}

TEST(RetargeterTest, EveryLengthComesBackWithEveryFrame) {
  Retargeter r = MakeRetargeter();
  auto target = r.EncodeStructure(DancePixels(64, 1.0));
  for (int64_t t : {1, 2, 7, 23, 24, 25, 63, 100, 1001, 5000}) {
    auto src = r.Encode(DancePixels(t));
    EXPECT_EQ(src.motion.size(1), Retargeter::PaddedLength(t) / 8);
    auto out = r.Retarget(src, target, target.view);
    ASSERT_EQ(out.joints2d.sizes(), torch::IntArrayRef({t, 15, 2})) << "T=" << t;
    ASSERT_EQ(out.joints3d.sizes(), torch::IntArrayRef({t, 15, 3})) << "T=" << t;
    EXPECT_TRUE(torch::isfinite(out.joints2d).all().item<bool>());
  }
}

TEST(RetargeterTest, WindowedEqualsSinglePassAwayFromTheEnds) {
  RetargeterOptions windowed;
  windowed.max_single_pass_frames = 256;
  windowed.window_core_frames = 128;
  RetargeterOptions single;
  single.max_single_pass_frames = 100000;
  Retargeter a = MakeRetargeter(windowed), b = MakeRetargeter(single);
  auto joints = DancePixels(1000);
  auto ea = a.Encode(joints), eb = b.Encode(joints);
  EXPECT_LT((ea.motion - eb.motion).abs().max().item<float>(), 1e-4);
  auto da = a.Decode(ea.motion, ea.body, ea.view, ea.placement, ea.frames);
  auto db = b.Decode(eb.motion, eb.body, eb.view, eb.placement, eb.frames);
  // Joint positions relative to the hip (the root trajectory integrates tiny float differences).
  auto rel = [](const torch::Tensor& j) { return j - j.narrow(1, kMidHip, 1); };
  auto diff = (rel(da.joints2d) - rel(db.joints2d)).abs().narrow(0, 48, 1000 - 96);
  const float scale = ea.placement.scale;
  EXPECT_LT(diff.max().item<float>() / scale, 1e-4);
}

TEST(RetargeterTest, StructureWindowsAverageTheCodesOfWindows) {
  RetargeterOptions windowed;
  windowed.structure_window_frames = 64;
  Retargeter a = MakeRetargeter(windowed), whole = MakeRetargeter();
  // Up to the window length both pool over the whole clip.
  auto short_clip = DancePixels(64);
  EXPECT_TRUE(
      torch::equal(a.EncodeStructure(short_clip).view, whole.EncodeStructure(short_clip).view));
  // 160 frames: windows at 0, 32, 64, 96 (the last one ends at the clip's end).
  auto clip = DancePixels(160);
  auto ea = a.EncodeStructure(clip);
  torch::Tensor body = torch::zeros({256}), view = torch::zeros({8});
  for (int64_t start : {0, 32, 64, 96}) {
    auto e = whole.EncodeStructure(clip.narrow(0, start, 64));
    body += e.body / 4;
    view += e.view / 4;
  }
  // A window encoded on its own is normalized with its own body height, not the clip's, so the
  // match is close, not exact; it is much closer than the whole-clip pooling is.
  auto pooled = whole.EncodeStructure(clip);
  const float to_mean = (ea.view - view).abs().max().item<float>();
  const float to_pooled = (ea.view - pooled.view).abs().max().item<float>();
  EXPECT_LT(to_mean, 0.25f * to_pooled) << to_mean << " vs " << to_pooled;
  EXPECT_LT((ea.body - body).abs().max().item<float>(),
            0.25f * (ea.body - pooled.body).abs().max().item<float>() + 1e-6f);
}

TEST(RetargeterTest, InferenceIsDeterministic) {
  Retargeter r = MakeRetargeter();
  auto joints = DancePixels(77);
  auto a = r.Encode(joints), b = r.Encode(joints);
  EXPECT_TRUE(torch::equal(a.motion, b.motion));
  auto da = r.Decode(a.motion, a.body, a.view, a.placement, a.frames, 0.3);
  auto db = r.Decode(b.motion, b.body, b.view, b.placement, b.frames, 0.3);
  EXPECT_TRUE(torch::equal(da.joints2d, db.joints2d));
}

TEST(RetargeterTest, DecodeIsPlacedAtTheTargetAndYawZeroMatchesThe3dProjection) {
  Retargeter r = MakeRetargeter();
  auto src = r.Encode(DancePixels(64));
  auto tgt = r.EncodeStructure(DancePixels(64, 2.0) * 0.5 + 100);
  auto out = r.Retarget(src, tgt, tgt.view);
  EXPECT_NEAR(out.joints2d[0][kMidHip][0].item<float>(), tgt.placement.start_x, 1e-3);
  EXPECT_NEAR(out.joints2d[0][kMidHip][1].item<float>(), tgt.placement.start_y, 1e-3);
  auto proj = torch::stack({out.joints3d.select(2, 0), out.joints3d.select(2, 2)}, 2);
  EXPECT_TRUE(torch::allclose(proj, out.joints2d, 1e-4, 1e-3));
  // Yaw pi is a mirror of the horizontal offsets about the hip.
  auto turned = r.Retarget(src, tgt, tgt.view, std::acos(-1.0));
  auto rel = [](const torch::Tensor& j) { return j - j.narrow(1, kMidHip, 1); };
  EXPECT_TRUE(torch::allclose(rel(turned.joints2d).select(2, 0), -rel(out.joints2d).select(2, 0),
                              1e-3, 1e-2));
}

TEST(KeypointPreparationTest, FillsMissingJointsByInterpolation) {
  Keypoints2d k;
  k.frames = 5;
  k.xy.assign(5 * 15 * 2, 0.f);
  k.confidence.assign(5 * 15, 1.f);
  for (int f = 0; f < 5; ++f) {
    for (int j = 0; j < 15; ++j) {
      k.xy[(f * 15 + j) * 2] = 10.f * f + j;
      k.xy[(f * 15 + j) * 2 + 1] = 100.f + j;
    }
  }
  k.confidence[2 * 15 + kRWrist] = 0.0f;  // frame 2: low confidence -> filled from 1 and 3
  k.xy[(0 * 15 + kLAnkle) * 2] = 0;       // frame 0: (0, 0) = not detected -> held from 1
  k.xy[(0 * 15 + kLAnkle) * 2 + 1] = 0;
  auto p = PrepareKeypoints(k);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->filled_points, 2);
  EXPECT_FLOAT_EQ(p->joints[2][kRWrist][0].item<float>(), 20.f + kRWrist);
  EXPECT_FLOAT_EQ(p->joints[0][kLAnkle][0].item<float>(), 10.f + kLAnkle);
  EXPECT_FLOAT_EQ(p->joints[0][kLAnkle][1].item<float>(), 100.f + kLAnkle);
  // Neck is the midpoint of the shoulders.
  EXPECT_FLOAT_EQ(p->joints[3][kNeck][0].item<float>(),
                  0.5f * (p->joints[3][kRShoulder][0].item<float>() +
                          p->joints[3][kLShoulder][0].item<float>()));
}

TEST(KeypointPreparationTest, RejectsUnusableInput) {
  Keypoints2d empty;
  EXPECT_FALSE(PrepareKeypoints(empty).ok());
  Keypoints2d k;
  k.frames = 3;
  k.xy.assign(3 * 15 * 2, 5.f);
  k.confidence.assign(3 * 15, 1.f);
  for (int f = 0; f < 3; ++f) k.confidence[f * 15 + kLWrist] = 0;
  auto p = PrepareKeypoints(k);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("LWrist is missing in every frame"), std::string::npos)
      << p.status();
  k.confidence.assign(3 * 15, 1.f);
  k.xy[7] = std::nanf("");
  EXPECT_FALSE(PrepareKeypoints(k).ok());
  k.xy.resize(10);
  EXPECT_FALSE(PrepareKeypoints(k).ok());
}

TEST(KeypointPreparationTest, GaussianSmoothingKeepsConstantsAndLength) {
  auto x = torch::full({10, 3}, 2.5f);
  auto y = GaussianSmoothTime(x, 2.0);
  EXPECT_TRUE(torch::allclose(x, y));
  auto step = torch::cat({torch::zeros({20}), torch::ones({20})});
  auto s = GaussianSmoothTime(step, 2.0);
  EXPECT_NEAR(s[19].item<float>() + s[20].item<float>(), 1.0f, 1e-5);  // symmetric
  EXPECT_GT(s[19].item<float>(), 0.3f);
}

}  // namespace
}  // namespace transmomo
