// The service-facing model operations: every length comes back whole, windowing reproduces the
// single pass, the round trip through the learning space is exact, inference is deterministic,
// missing joints are filled.
#include "model/retargeter.h"

#include <gtest/gtest.h>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "model/keypoint_preparation.h"
#include "model/learning_space.h"
#include "model/learning_space_buffers.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"
#include "tests/model/random_retargeter.h"

namespace transmomo {
namespace {

using testing::RandomRetargeter;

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

// Joints [T, 15, D] relative to each frame's mid-hip (comparisons that leave out the root path,
// which integrates float rounding over the whole clip).
torch::Tensor HipRelative(const torch::Tensor& joints) {
  return joints - joints.narrow(1, kMidHip, 1);
}

// Options under which a clip of 1,000 frames goes through windows: single passes up to 256
// frames, windows of 128 core frames.
RetargeterOptions Windowed() {
  RetargeterOptions options;
  options.max_single_pass_frames = 256;
  options.window_core_frames = 128;
  return options;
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
  Retargeter r = RandomRetargeter();
  auto target = r.EncodeStructure(DancePixels(64, 1.0));
  for (int64_t t : {1, 2, 7, 23, 24, 25, 63, 100, 1001, 5000}) {
    auto src = r.Encode(DancePixels(t));
    EXPECT_EQ(src.motion.size(0), Retargeter::PaddedLength(t) / 8);
    auto out = r.Retarget(src, target, target.view);
    ASSERT_EQ(out.joints2d.sizes(), torch::IntArrayRef({t, 15, 2})) << "T=" << t;
    ASSERT_EQ(out.joints3d.sizes(), torch::IntArrayRef({t, 15, 3})) << "T=" << t;
    EXPECT_TRUE(torch::isfinite(out.joints2d).all().item<bool>());
  }
}

TEST(RetargeterTest, WindowedEqualsSinglePassAwayFromTheEnds) {
  RetargeterOptions single;
  single.max_single_pass_frames = 100000;
  Retargeter a = RandomRetargeter(Windowed()), b = RandomRetargeter(single);
  auto joints = DancePixels(1000);
  auto ea = a.Encode(joints), eb = b.Encode(joints);
  EXPECT_LT((ea.motion - eb.motion).abs().max().item<float>(), 1e-4);
  auto da = a.Decode(ea.motion, ea.body, ea.view, ea.placement, ea.frames);
  auto db = b.Decode(eb.motion, eb.body, eb.view, eb.placement, eb.frames);
  auto diff = (HipRelative(da.joints2d) - HipRelative(db.joints2d)).abs().narrow(0, 48, 1000 - 96);
  const float scale = ea.placement.scale;
  EXPECT_LT(diff.max().item<float>() / scale, 1e-4);
}

TEST(RetargeterTest, FastPathEqualsTheLibTorchModules) {
  RetargeterOptions slow_options;
  slow_options.fast_path = false;
  Retargeter fast = RandomRetargeter(), slow = RandomRetargeter(slow_options);
  const auto target = DancePixels(90, 1.3) * 0.7 + 40;
  auto max_diff = [](const torch::Tensor& a, const torch::Tensor& b) {
    EXPECT_EQ(a.sizes(), b.sizes());
    return (a - b).abs().max().item<float>();
  };
  for (int64_t t : {1, 5, 24, 37, 64, 200}) {
    SCOPED_TRACE("T=" + std::to_string(t));
    const auto source = DancePixels(t);
    auto ef = fast.Encode(source, true, true), es = slow.Encode(source, true, true);
    EXPECT_NEAR(ef.placement.scale, es.placement.scale, 1e-4 * es.placement.scale);
    EXPECT_EQ(ef.placement.start_x, es.placement.start_x);
    EXPECT_EQ(ef.placement.start_y, es.placement.start_y);
    EXPECT_LT(max_diff(ef.motion, es.motion), 1e-4);
    EXPECT_LT(max_diff(ef.body, es.body), 1e-4);
    EXPECT_LT(max_diff(ef.view, es.view), 1e-4);
    EXPECT_LT(max_diff(ef.limb_lengths, es.limb_lengths), 1e-4);
    auto tf = fast.EncodeStructure(target, true), ts = slow.EncodeStructure(target, true);
    EXPECT_FALSE(tf.motion.defined());
    EXPECT_LT(max_diff(tf.body, ts.body), 1e-4);
    EXPECT_LT(max_diff(tf.limb_lengths, ts.limb_lengths), 1e-4);
    for (double yaw : {0.0, 0.7}) {
      // Both decode the same codes (the slow path's), so only the decoders are compared.
      auto rf = fast.Retarget(es, ts, ts.view, yaw), rs = slow.Retarget(es, ts, ts.view, yaw);
      EXPECT_LT(max_diff(rf.joints3d, rs.joints3d) / ts.placement.scale, 1e-4) << "yaw " << yaw;
      EXPECT_LT(max_diff(rf.joints2d, rs.joints2d) / ts.placement.scale, 1e-4) << "yaw " << yaw;
    }
  }
}

TEST(RetargeterTest, FastPathWindowsLikeTheLibTorchModules) {
  const RetargeterOptions fast_options = Windowed();
  RetargeterOptions slow_options = fast_options;
  slow_options.fast_path = false;
  Retargeter fast = RandomRetargeter(fast_options), slow = RandomRetargeter(slow_options);
  auto joints = DancePixels(1000);
  auto ef = fast.Encode(joints), es = slow.Encode(joints);
  EXPECT_LT((ef.motion - es.motion).abs().max().item<float>(), 1e-4);
  auto df = fast.Decode(es.motion, es.body, es.view, es.placement, es.frames);
  auto ds = slow.Decode(es.motion, es.body, es.view, es.placement, es.frames);
  // Joints relative to the hip to 1e-4 body heights; the hip path integrates 1,000 frames of
  // float rounding (the fast path accumulates in double), so it is held to 1e-3.
  const float scale = es.placement.scale;
  EXPECT_LT((HipRelative(df.joints2d) - HipRelative(ds.joints2d)).abs().max().item<float>() / scale,
            1e-4);
  EXPECT_LT((df.joints2d - ds.joints2d).abs().max().item<float>() / scale, 1e-3);
}

TEST(RetargeterTest, StructureWindowsAverageTheCodesOfWindows) {
  RetargeterOptions windowed;
  windowed.structure_window_frames = 64;
  Retargeter a = RandomRetargeter(windowed), whole = RandomRetargeter();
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
  Retargeter r = RandomRetargeter();
  auto joints = DancePixels(77);
  auto a = r.Encode(joints), b = r.Encode(joints);
  EXPECT_TRUE(torch::equal(a.motion, b.motion));
  auto da = r.Decode(a.motion, a.body, a.view, a.placement, a.frames, 0.3);
  auto db = r.Decode(b.motion, b.body, b.view, b.placement, b.frames, 0.3);
  EXPECT_TRUE(torch::equal(da.joints2d, db.joints2d));
}

TEST(RetargeterTest, DecodeIsPlacedAtTheTargetAndYawZeroMatchesThe3dProjection) {
  Retargeter r = RandomRetargeter();
  auto src = r.Encode(DancePixels(64));
  auto tgt = r.EncodeStructure(DancePixels(64, 2.0) * 0.5 + 100);
  auto out = r.Retarget(src, tgt, tgt.view);
  EXPECT_NEAR(out.joints2d[0][kMidHip][0].item<float>(), tgt.placement.start_x, 1e-3);
  EXPECT_NEAR(out.joints2d[0][kMidHip][1].item<float>(), tgt.placement.start_y, 1e-3);
  auto proj = torch::stack({out.joints3d.select(2, 0), out.joints3d.select(2, 2)}, 2);
  EXPECT_TRUE(torch::allclose(proj, out.joints2d, 1e-4, 1e-3));
  // Yaw pi is a mirror of the horizontal offsets about the hip.
  auto turned = r.Retarget(src, tgt, tgt.view, std::acos(-1.0));
  EXPECT_TRUE(torch::allclose(HipRelative(turned.joints2d).select(2, 0),
                              -HipRelative(out.joints2d).select(2, 0), 1e-3, 1e-2));
}

TEST(LimbLengthsTest, MedianGroupLengthsAndSetLimbLengthsByHand) {
  // A T-pose-like figure where every limb has length 1 but the right thigh is 3 in frame 0 only:
  // the median over three frames ignores it; left and right thighs average.
  auto frame = torch::zeros({kNumJoints, 2});
  for (int j : {kNeck, kNose, kRShoulder, kRElbow, kRWrist, kLShoulder, kLElbow, kLWrist, kRHip,
                kRKnee, kRAnkle, kLHip, kLKnee, kLAnkle}) {       // parents first
    frame[j] = frame[kParents[j]] + torch::tensor({0.6f, 0.8f});  // every limb of length 1
  }
  auto joints = frame.unsqueeze(0).repeat({3, 1, 1}).unsqueeze(0);   // [1, 3, 15, 2]
  joints[0][0].narrow(0, kRKnee, 2) += torch::tensor({1.2f, 1.6f});  // r_thigh 3 in frame 0
  auto lengths = MedianGroupLengths(joints);
  ASSERT_EQ(lengths.sizes(), torch::IntArrayRef({1, kNumLimbGroups}));
  EXPECT_TRUE(torch::allclose(lengths, torch::ones({1, kNumLimbGroups}), 1e-5, 1e-5)) << lengths;

  // Setting group lengths 1..8: each limb gets its group's length, directions unchanged.
  auto wanted = torch::arange(1, kNumLimbGroups + 1, torch::kFloat32).unsqueeze(0);
  auto out = SetLimbLengths(joints.narrow(1, 1, 2), wanted);
  for (const auto& limb : kLimbs) {
    auto v = out[0][0][limb.child] - out[0][0][limb.parent];
    EXPECT_NEAR(v.norm().item<float>(), limb.group + 1, 1e-4);
    EXPECT_NEAR((v / v.norm())[0].item<float>(), 0.6f, 1e-5);
  }
  EXPECT_TRUE(torch::equal(out[0][0][kMidHip], joints[0][1][kMidHip]));  // the root stays
}

TEST(RetargeterTest, LiftedLimbsScalesTheSourcesOwn2dLimbsByTheLengthRatio) {
  Retargeter r = RandomRetargeter();
  const auto joints = DancePixels(40);
  auto source = r.Encode(joints, /*with_structure=*/true, /*with_limb_lengths=*/true);
  ASSERT_TRUE(source.limb_lengths.defined());
  ASSERT_EQ(source.limb_lengths.sizes(), torch::IntArrayRef({kNumLimbGroups}));
  EXPECT_TRUE((source.limb_lengths > 0).all().item<bool>());
  // Onto itself: the source comes back exactly.
  auto same = r.RetargetLiftedLimbs(joints, source, source);
  EXPECT_TRUE(torch::allclose(same.joints2d, joints, 1e-4, 1e-3));
  ASSERT_EQ(same.joints3d.sizes(), torch::IntArrayRef({40, 15, 3}));

  // A target whose arms are twice as long (3D) and whose picture is 1.5x larger, elsewhere:
  // arm limbs come out 2 x 1.5 = 3x the source's 2D limbs, others 1.5x; the hip path starts at
  // the target's first hip and moves 1.5x as far.
  EncodedSequence target = source;
  target.limb_lengths = source.limb_lengths.clone();
  target.limb_lengths[2] *= 2;  // "arms"
  target.placement.scale = source.placement.scale * 1.5f;
  target.placement.start_x = 100;
  target.placement.start_y = 50;
  auto out = r.RetargetLiftedLimbs(joints, source, target).joints2d;
  for (const auto& limb : kLimbs) {
    auto before = (joints.select(1, limb.child) - joints.select(1, limb.parent)).norm(2, -1);
    auto after = (out.select(1, limb.child) - out.select(1, limb.parent)).norm(2, -1);
    const float factor = limb.group == 2 ? 3.0f : 1.5f;
    EXPECT_TRUE(torch::allclose(after, before * factor, 1e-3, 1e-2)) << "limb " << limb.child;
  }
  auto hip = out.select(1, kMidHip), src_hip = joints.select(1, kMidHip);
  EXPECT_NEAR(hip[0][0].item<float>(), 100, 1e-3);
  EXPECT_NEAR(hip[0][1].item<float>(), 50, 1e-3);
  EXPECT_TRUE(torch::allclose(hip - hip[0], (src_hip - src_hip[0]) * 1.5, 1e-3, 1e-2));
}

TEST(RetargeterTest, LimbLengthsOnlyWhenAskedFor) {
  Retargeter r = RandomRetargeter();
  EXPECT_FALSE(r.Encode(DancePixels(32)).limb_lengths.defined());
  EXPECT_FALSE(r.EncodeStructure(DancePixels(32)).limb_lengths.defined());
  auto a = r.EncodeStructure(DancePixels(32), /*with_limb_lengths=*/true);
  auto b = r.Encode(DancePixels(32), true, true);
  ASSERT_TRUE(a.limb_lengths.defined());
  EXPECT_TRUE(torch::allclose(a.limb_lengths, b.limb_lengths, 1e-5, 1e-6));
}

TEST(RetargeterTest, EncodeWithLiftEqualsOneEncodePerSequence) {
  // Lengths in one batch (64, 24, 41 frames) and one beyond a single pass (windowed alone).
  RetargeterOptions options;
  options.max_single_pass_frames = 96;
  options.window_core_frames = 48;
  options.window_context_frames = 24;
  Retargeter r = RandomRetargeter(options);
  const std::vector<torch::Tensor> clips = {DancePixels(64), DancePixels(24, 0.5) * 0.8,
                                            DancePixels(41, 1.0), DancePixels(130, 1.5)};
  const auto batch = r.EncodeWithLift(clips);
  ASSERT_EQ(batch.size(), clips.size());
  for (size_t i = 0; i < clips.size(); ++i) {
    SCOPED_TRACE(absl::StrFormat("clip %d (%d frames)", i, clips[i].size(0)));
    const auto one = r.Encode(clips[i], /*with_structure=*/true, /*with_limb_lengths=*/true);
    const auto& got = batch[i];
    EXPECT_EQ(got.frames, one.frames);
    EXPECT_FLOAT_EQ(got.placement.scale, one.placement.scale);
    EXPECT_TRUE(torch::allclose(got.motion, one.motion, 1e-4, 1e-5));
    EXPECT_TRUE(torch::allclose(got.body, one.body, 1e-4, 1e-5));
    EXPECT_TRUE(torch::allclose(got.view, one.view, 1e-4, 1e-5));
    EXPECT_TRUE(torch::allclose(got.limb_lengths, one.limb_lengths, 1e-4, 1e-3));
    EXPECT_TRUE(torch::allclose(got.lift.lengths, one.lift.lengths, 1e-4, 1e-3));
    EXPECT_TRUE(torch::allclose(got.lift.recon3d, one.lift.recon3d, 1e-4, 1e-2));
    EXPECT_NEAR(got.lift.facing, one.lift.facing, 1e-4);
  }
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

TEST(KeypointPreparationTest, RejectsABodyCollapsedToAPoint) {
  // Every keypoint of every frame at one pixel, as a failed detection gives.
  Keypoints2d point;
  point.frames = 4;
  for (int i = 0; i < 4 * 15; ++i) point.xy.insert(point.xy.end(), {300.f, 200.f});
  auto p = PrepareKeypointRows(point);
  ASSERT_TRUE(absl::IsInvalidArgument(p.status())) << p.status();
  EXPECT_NE(p.status().message().find("the body is 0 tall"), std::string::npos) << p.status();
  EXPECT_NE(p.status().message().find("all lie at one point"), std::string::npos) << p.status();

  // A dancer passes a minimum just under its robust height and fails one just over it; the
  // tensor preparation says the same.
  auto dance = DancePixels(16).contiguous();
  Keypoints2d k;
  k.frames = 16;
  k.xy.assign(dance.data_ptr<float>(), dance.data_ptr<float>() + dance.numel());
  auto prepared = PrepareKeypointRows(k);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  const float height = BodyHeight(prepared->xy.data(), 16);
  ASSERT_GT(height, 100.f);  // a person ~ 300 px tall
  PrepareOptions options;
  options.min_body_height = 0.99 * height;
  EXPECT_TRUE(PrepareKeypointRows(k, options).ok());
  EXPECT_TRUE(PrepareKeypoints(k, options).ok());
  options.min_body_height = 1.01 * height;
  p = PrepareKeypointRows(k, options);
  ASSERT_TRUE(absl::IsInvalidArgument(p.status())) << p.status();
  EXPECT_NE(p.status().message().find(absl::StrFormat("the body is %.3g tall", height)),
            std::string::npos)
      << p.status();
  EXPECT_FALSE(PrepareKeypoints(k, options).ok());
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

// The plain-loop smoothing against a direct evaluation of scipy's gaussian_filter1d (mode
// 'reflect', truncate 4) on a clip shorter than the kernel's radius (reflected more than once).
TEST(KeypointPreparationTest, GaussianSmoothRowsIsScipysReflectFilter) {
  const int64_t frames = 5, width = 2;
  const double sigma = 2.0;  // radius 8 > frames
  std::vector<float> rows = {0, 10, 1, 11, 4, 9, 9, 3, 16, 0};
  const std::vector<float> in = rows;
  GaussianSmoothRows(&rows, frames, width, sigma);
  auto reflect = [&](int64_t n) {  // half-sample symmetric, by repeated mirroring
    while (n < 0 || n >= frames) n = n < 0 ? -n - 1 : 2 * frames - n - 1;
    return n;
  };
  for (int64_t f = 0; f < frames; ++f) {
    for (int64_t c = 0; c < width; ++c) {
      double num = 0, den = 0;
      for (int64_t i = -8; i <= 8; ++i) {
        const double k = std::exp(-0.5 * i * i / (sigma * sigma));
        num += k * in[reflect(f + i) * width + c];
        den += k;
      }
      EXPECT_NEAR(rows[f * width + c], num / den, 1e-4) << "frame " << f << " column " << c;
    }
  }
}

// PrepareKeypoints is PrepareKeypointRows plus a tensor copy: the same numbers and counts.
TEST(KeypointPreparationTest, RowsAndTensorPreparationAgree) {
  Keypoints2d k;
  k.frames = 12;
  for (int64_t f = 0; f < k.frames; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      k.xy.push_back(100.0f + 3.0f * j + f);
      k.xy.push_back(200.0f - 2.0f * j + 0.5f * f);
      k.confidence.push_back((f + j) % 5 == 0 && j != kRHip ? 0.0f : 0.9f);
    }
  }
  PrepareOptions options;
  options.smoothing_sigma = 1.5;
  auto rows = PrepareKeypointRows(k, options);
  auto tensor = PrepareKeypoints(k, options);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_TRUE(tensor.ok()) << tensor.status();
  EXPECT_GT(rows->filled_points, 0);
  EXPECT_EQ(rows->filled_points, tensor->filled_points);
  auto t = tensor->joints.contiguous();
  ASSERT_EQ(t.numel(), static_cast<int64_t>(rows->xy.size()));
  EXPECT_TRUE(std::equal(rows->xy.begin(), rows->xy.end(), t.data_ptr<float>()));
}

}  // namespace
}  // namespace transmomo
