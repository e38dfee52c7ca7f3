// resample_test.cc: frame counts and interpolated values of the linear-in-time
// resampler, alone and through LoadClip15 (120 -> 30 and 60 -> 30 fps).
#include "common/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "mocap/clip_loader.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

std::vector<float> Ramp(int frames, int values_per_frame) {
  std::vector<float> v;
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < values_per_frame; ++c) v.push_back(static_cast<float>(f * 10 + c));
  }
  return v;
}

TEST(ResampleTest, FrameCounts) {
  EXPECT_EQ(ResampledFrameCount(121, 120, 30), 31);
  EXPECT_EQ(ResampledFrameCount(120, 120, 30), 30);  // last source frame at 119/120 s
  EXPECT_EQ(ResampledFrameCount(61, 60, 30), 31);
  EXPECT_EQ(ResampledFrameCount(1, 120, 30), 1);
  EXPECT_EQ(ResampledFrameCount(0, 120, 30), 0);
  EXPECT_EQ(ResampledFrameCount(11, 50, 30), 7);
  EXPECT_EQ(ResampledFrameCount(4, 30, 60), 7);
  // Counts past int's range are computed, not overflowed; absurd ones saturate.
  EXPECT_EQ(ResampledFrameCount(61, 1e-6, 30), int64_t{1'800'000'001});
  EXPECT_EQ(ResampledFrameCount(61, 1e-300, 30), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(ResampledFrameCount(61, 0, 30), 0);
}

TEST(ResampleTest, RefusesAnOutputLongerThanTheCapAndBadRates) {
  // 3 frames at 1e-6 fps span 2e6 s: 6e7 frames at 30 fps (over 10 GiB of 45 floats each).
  const absl::StatusOr<std::vector<float>> huge = ResampleLinear(Ramp(3, 45), 45, 1e-6, 30);
  ASSERT_TRUE(absl::IsInvalidArgument(huge.status())) << huge.status();
  EXPECT_TRUE(absl::StrContains(huge.status().message(), "is the source frame rate right?"))
      << huge.status();
  // Just under the cap is produced: kMaxResampledFrames frames of one value.
  const double src = 30.0 * 1 / (kMaxResampledFrames - 1);
  const absl::StatusOr<std::vector<float>> at_cap = ResampleLinear({0, 1}, 1, src, 30);
  ASSERT_TRUE(at_cap.ok()) << at_cap.status();
  EXPECT_EQ(static_cast<int64_t>(at_cap->size()), kMaxResampledFrames);
  EXPECT_FLOAT_EQ(at_cap->back(), 1.0f);
  for (double bad : {0.0, -30.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_TRUE(absl::IsInvalidArgument(ResampleLinear({0, 1}, 1, bad, 30).status())) << bad;
    EXPECT_TRUE(absl::IsInvalidArgument(ResampleLinear({0, 1}, 1, 30, bad).status())) << bad;
  }
}

TEST(ResampleTest, Decimation120And60To30) {
  const std::vector<float> a = ResampleLinear(Ramp(121, 2), 2, 120, 30).value();
  ASSERT_EQ(a.size(), 31u * 2);
  for (int k = 0; k < 31; ++k) {
    EXPECT_FLOAT_EQ(a[2 * k], 40.0f * k);  // source frame 4k
    EXPECT_FLOAT_EQ(a[2 * k + 1], 40.0f * k + 1);
  }
  const std::vector<float> b = ResampleLinear(Ramp(61, 1), 1, 60, 30).value();
  ASSERT_EQ(b.size(), 31u);
  for (int k = 0; k < 31; ++k) EXPECT_FLOAT_EQ(b[k], 20.0f * k);
}

TEST(ResampleTest, InterpolatesBetweenFrames) {
  // 50 -> 30 fps: output k lies at source frame 5k/3.
  std::vector<float> v = {0, 10, 40, 30, 0, 5, 6, 7, 8, 9, 10};
  const std::vector<float> out = ResampleLinear(v, 1, 50, 30).value();
  ASSERT_EQ(out.size(), 7u);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  EXPECT_NEAR(out[1], 10 + (2.0 / 3) * (40 - 10), 1e-5);  // s = 1.667
  EXPECT_NEAR(out[2], 30 + (1.0 / 3) * (0 - 30), 1e-5);   // s = 3.333
  EXPECT_NEAR(out[3], 5, 1e-5);                           // s = 5
  EXPECT_NEAR(out[6], 10, 1e-5);                          // s = 10, the last frame
  // Upsampling 30 -> 60 puts midpoints in between.
  const std::vector<float> up = ResampleLinear({0, 10, 20, 40}, 1, 30, 60).value();
  ASSERT_EQ(up.size(), 7u);
  EXPECT_FLOAT_EQ(up[1], 5);
  EXPECT_FLOAT_EQ(up[5], 30);
  // Same rate: unchanged.
  EXPECT_EQ(ResampleLinear(v, 1, 50, 50).value(), v);
}

// A one-joint-moving humanoid: the root slides along +X by 1 unit per frame.
std::string SlidingHumanoid(int frames, double frame_time) {
  testing::Convention c{"Left",      "Right",   "L",         "R",       {"Hips"},
                        {"{}UpLeg"}, "{}Leg",   "{}Foot",    {"Spine"}, "Neck",
                        "Head",      {"{}Arm"}, "{}ForeArm", "{}Hand",  ""};
  const int channels = testing::HumanoidChannels(c);
  std::vector<std::string> rows;
  for (int f = 0; f < frames; ++f) {
    std::string row = absl::StrCat(f, " 95 0");
    for (int k = 3; k < channels; ++k) row += " 0";
    rows.push_back(row);
  }
  return testing::HumanoidBvh(c, frames, frame_time, rows);
}

TEST(ResampleTest, LoadClip15ResamplesPositionsAfterFk) {
  const auto dir = testing::MakeTempDir();
  LoadOptions options;
  options.meters_per_unit = 0.01;
  for (const auto& [fps, frames, expected] :
       std::vector<std::tuple<double, int, int>>{{120, 121, 31}, {60, 61, 31}, {120, 122, 31}}) {
    SCOPED_TRACE(absl::StrCat(fps, " fps, ", frames, " frames"));
    const std::string path = testing::WriteFile(
        dir / absl::StrCat("slide_", frames, "_", fps, ".bvh"), SlidingHumanoid(frames, 1.0 / fps));
    absl::StatusOr<Clip15> clip = LoadClip15(path, options);
    ASSERT_TRUE(clip.ok()) << clip.status();
    EXPECT_EQ(clip->num_frames, expected);
    EXPECT_DOUBLE_EQ(clip->fps, 30.0);
    EXPECT_NEAR(clip->source_fps, fps, 1e-6);
    const double step = fps / 30.0;  // source frames per output frame
    for (int k = 0; k < clip->num_frames; ++k) {
      // MidHip = the root: x = frame index * 1 cm.
      EXPECT_NEAR(clip->At(k, kMidHip).x, 0.01 * step * k, 1e-6);
      EXPECT_NEAR(clip->At(k, kMidHip).y, 0.90, 1e-6);  // hips 5 cm below the root
    }
  }
  // target_fps <= 0 keeps every source frame.
  options.target_fps = 0;
  const std::string path = testing::WriteFile(dir / "keep.bvh", SlidingHumanoid(50, 1.0 / 120));
  absl::StatusOr<Clip15> keep = LoadClip15(path, options);
  ASSERT_TRUE(keep.ok());
  EXPECT_EQ(keep->num_frames, 50);
  EXPECT_NEAR(keep->fps, 120, 1e-6);
}

TEST(ResampleTest, LoadClip15RefusesASourceSlowerThanOneFrameASecond) {
  const auto dir = testing::MakeTempDir();
  LoadOptions options;
  options.meters_per_unit = 0.01;
  // "Frame Time: 10" (0.1 fps) would be upsampled 300 times; 1e8 s would ask for 6e9 frames.
  for (double frame_time : {10.0, 1e8}) {
    SCOPED_TRACE(frame_time);
    const std::string path = testing::WriteFile(dir / absl::StrCat("slow_", frame_time, ".bvh"),
                                                SlidingHumanoid(61, frame_time));
    absl::StatusOr<Clip15> clip = LoadClip15(path, options);
    ASSERT_TRUE(absl::IsInvalidArgument(clip.status())) << clip.status();
    EXPECT_TRUE(absl::StrContains(clip.status().message(), path)) << clip.status();
    EXPECT_TRUE(absl::StrContains(clip.status().message(), "slower than the 1 fps"))
        << clip.status();
  }
  // Exactly 1 fps is accepted: 3 frames span 2 s, 61 frames at 30 fps.
  const std::string path = testing::WriteFile(dir / "one_fps.bvh", SlidingHumanoid(3, 1.0));
  absl::StatusOr<Clip15> clip = LoadClip15(path, options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->num_frames, 61);
}

}  // namespace
}  // namespace transmomo::mocap
