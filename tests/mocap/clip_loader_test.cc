// clip_loader_test.cc: the dataset rules (performer, CMU 60-fps rule, T-pose
// and glitch frames, units, up axis, skeleton_id) and clip listing, on tiny
// fixture files written to a temp dir.
#include "mocap/clip_loader.h"

#include <gtest/gtest.h>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "common/resample.h"
#include "mocap/source_rules.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

using ::transmomo::mocap::testing::Convention;

Convention MotionBuilder() {
  return {"Left",      "Right",  "L",
          "R",         {"Hips"}, {"{2}HipJoint", "{}UpLeg"},
          "{}Leg",     "{}Foot", {"LowerBack", "Spine", "Spine1"},
          "Neck",      "Head",   {"{}Shoulder", "{}Arm"},
          "{}ForeArm", "{}Hand", "{}FingerBase"};
}
Convention Daz() {
  return {"l",         "r",      "l",
          "r",         {"hip"},  {"{}Buttock", "{}Thigh"},
          "{}Shin",    "{}Foot", {"abdomen", "chest"},
          "neck",      "head",   {"{}Collar", "{}Shldr"},
          "{}ForeArm", "{}Hand", ""};
}

// Rows of `frames` frames; `root(f)` gives the 6 root values of frame f.
std::vector<std::string> Rows(const Convention& c, int frames,
                              const std::function<std::string(int)>& root) {
  std::vector<std::string> rows;
  for (int f = 0; f < frames; ++f) {
    std::string row = root(f);
    for (int k = 6; k < testing::HumanoidChannels(c); ++k) row += " 0";
    rows.push_back(row);
  }
  return rows;
}

std::string Bvh(const Convention& c, int frames, double fps,
                const std::function<std::string(int)>& root) {
  return testing::HumanoidBvh(c, frames, 1.0 / fps, Rows(c, frames, root));
}

std::string StandStill(int) { return "0 95 0 0 0 0"; }

TEST(ClipLoaderTest, PerformerFromPath) {
  EXPECT_EQ(PerformerFromPath("/d/mocap/cmu_daz_przestr/data/07/07_01.bvh"), "cmu/07");
  EXPECT_EQ(PerformerFromPath("/d/cmu_iclone_ccrig/All_BVH/subjects/005/005_02.bvh"), "cmu/05");
  EXPECT_EQ(PerformerFromPath("/d/cmu_daz_salsa_beemsoft/public/shared/bvh/60/60_01_scaled.bvh"),
            "cmu/60");
  EXPECT_EQ(PerformerFromPath("/d/cmu_fairmotion/tests/data/01_01.amc"), "cmu/01");
  EXPECT_EQ(PerformerFromPath("/d/CMU/136_19.bvh"), "cmu/136");
  EXPECT_EQ(PerformerFromPath("/d/bandai_namco_ds1/data/dataset-1_walk-back_not-confident_001.bvh"),
            "bandai/not-confident");
  EXPECT_EQ(PerformerFromPath("/d/xia_deep_motion_editing/style_transfer/data/xia_test/"
                              "angry_13_000.bvh"),
            "xia");
  EXPECT_EQ(PerformerFromPath("/d/other/takes/07_01.bvh"), "takes");  // no "cmu" folder
}

TEST(ClipLoaderTest, CmuSixtyFpsRule) {
  EXPECT_EQ(DefaultSourceFps("/d/cmu_daz_salsa/60/60_01_scaled.bvh", 120.0), 60.0);
  EXPECT_EQ(DefaultSourceFps("/d/cmu_daz_salsa/61/61_02_scaled.bvh", 120.000048), 60.0);
  EXPECT_EQ(DefaultSourceFps("/d/cmu/136_19.bvh", 120.0), 60.0);
  EXPECT_EQ(DefaultSourceFps("/d/cmu/136_18.bvh", 120.0), 120.0);
  EXPECT_EQ(DefaultSourceFps("/d/cmu_daz_przestr/07/07_01.bvh", 120.0), 120.0);
  EXPECT_EQ(DefaultSourceFps("/d/cmu_x/60/60_01.bvh", 30.0), 30.0);  // only 120 claims
  EXPECT_EQ(DefaultSourceFps("/d/other/60/60_01.bvh", 120.0), 120.0);

  const auto dir = testing::MakeTempDir();
  const std::string path = testing::WriteFile(
      dir / "cmu_salsa" / "60" / "60_01_scaled.bvh",
      Bvh(Daz(), 121, 120, [](int f) { return absl::StrCat(f, " 95 0 0 0 0"); }));
  LoadOptions options;
  options.leading_frames_to_drop = 0;
  absl::StatusOr<Clip15> clip = LoadClip15(path, options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_NEAR(clip->file_fps, 120.0, 1e-3);
  EXPECT_EQ(clip->source_fps, 60.0);
  EXPECT_EQ(clip->num_frames, ResampledFrameCount(121, 60, 30));  // 61
  EXPECT_NEAR(clip->At(1, kMidHip).x, 0.02, 1e-6);                // every 2nd source frame
  EXPECT_EQ(clip->performer, "cmu/60");

  options.source_fps = 120.0;  // the caller knows better
  clip = LoadClip15(path, options);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->num_frames, 31);
  options.source_fps.reset();
  options.apply_cmu_frame_rate_rule = false;
  clip = LoadClip15(path, options);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->num_frames, 31);
}

TEST(ClipLoaderTest, LeadingFrameRules) {
  const auto dir = testing::MakeTempDir();
  const std::string mb = Bvh(MotionBuilder(), 20, 120, StandStill);
  const std::string cmu_mb = testing::WriteFile(dir / "cmu_fm" / "01_01.bvh", mb);
  const std::string xia_mb = testing::WriteFile(dir / "xia" / "angry_13_000.bvh", mb);
  const std::string daz =
      testing::WriteFile(dir / "any" / "x.bvh", Bvh(Daz(), 20, 120, StandStill));
  LoadOptions options;
  options.target_fps = 0;
  auto dropped = [&](const std::string& path) {
    absl::StatusOr<Clip15> c = LoadClip15(path, options);
    EXPECT_TRUE(c.ok()) << c.status();
    return c.ok() ? c->dropped_leading_frames : -1;
  };
  EXPECT_EQ(dropped(cmu_mb), 1);  // cgspeed MotionBuilder CMU: T-pose frame 0
  EXPECT_EQ(dropped(xia_mb), 0);  // same names, not CMU
  const std::string cgspeed_elsewhere = testing::WriteFile(
      dir / "takes" / "86_01.bvh", absl::StrReplaceAll(mb, {{"LeftFingerBase", "LFingers"}}));
  EXPECT_EQ(dropped(cgspeed_elsewhere), 1);  // cgspeed's "LFingers" joint
  EXPECT_EQ(dropped(daz), 5);                // cgspeed DAZ: T-pose + 4 converging frames
  options.leading_frames_to_drop = 3;
  EXPECT_EQ(dropped(cmu_mb), 3);
  EXPECT_EQ(dropped(daz), 3);
  options.leading_frames_to_drop = 0;
  EXPECT_EQ(dropped(daz), 0);

  // Glitch: frames 0-2 a metre under the floor, then a jump.
  options.leading_frames_to_drop.reset();
  const std::string glitch = testing::WriteFile(
      dir / "g" / "glitch.bvh", Bvh(MotionBuilder(), 40, 120, [](int f) {
        return f < 3 ? std::string("0 -900 0 0 0 0") : std::string("0 17 0 0 0 0");
      }));
  EXPECT_EQ(dropped(glitch), 3);
  options.drop_leading_glitches = false;
  EXPECT_EQ(dropped(glitch), 0);
  // Too short after the rule.
  const std::string tiny =
      testing::WriteFile(dir / "cmu_fm" / "02_01.bvh", Bvh(MotionBuilder(), 1, 120, StandStill));
  EXPECT_EQ(LoadClip15(tiny, {}).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ClipLoaderTest, UnitsFamiliesAndSkeletonId) {
  const auto dir = testing::MakeTempDir();
  LoadOptions options;
  options.target_fps = 0;
  options.leading_frames_to_drop = 0;
  const std::string daz = testing::WriteFile(dir / "daz.bvh", Bvh(Daz(), 2, 120, StandStill));
  absl::StatusOr<Clip15> a = LoadClip15(daz, options);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->family, "cmu_daz");
  EXPECT_DOUBLE_EQ(a->meters_per_unit, 0.01);
  // ankle->knee 40, knee->thigh 42, thigh 11.18, buttock 5, abdomen+chest 30, neck 8, head 10.
  EXPECT_NEAR(a->ankle_to_head_m, 0.01 * (40 + 42 + std::sqrt(125.0) + 5 + 30 + 8 + 10), 1e-9);
  EXPECT_NEAR(a->At(0, kLAnkle).y, 0.95 - 0.01 * (5 + 5 + 42 + 40), 1e-6);
  EXPECT_EQ(a->source_joints[kLShoulder], "lShldr");
  EXPECT_EQ(a->source_joints[kNeck], "");  // midpoint by default

  const std::string mb =
      testing::WriteFile(dir / "mb.bvh", Bvh(MotionBuilder(), 2, 120, StandStill));
  absl::StatusOr<Clip15> b = LoadClip15(mb, options);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->family, "cgspeed_motionbuilder");
  EXPECT_NEAR(b->meters_per_unit, 0.0254 / 0.45, 1e-12);

  Convention blender = {"L",          "R",       "L",       "R",    {"hips"}, {"thigh.{}"},
                        "shin.{}",    "foot.{}", {"spine"}, "neck", "head",   {"upper_arm.{}"},
                        "forearm.{}", "hand.{}", ""};
  const std::string unknown = testing::WriteFile(dir / "u.bvh", Bvh(blender, 2, 30, StandStill));
  absl::StatusOr<Clip15> u = LoadClip15(unknown, options);
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u->family, "unknown");
  EXPECT_DOUBLE_EQ(u->meters_per_unit, 0.01);  // ~1.1 m ankle-to-head in cm
  options.meters_per_unit = 0.02;
  EXPECT_DOUBLE_EQ(LoadClip15(unknown, options)->meters_per_unit, 0.02);
  options.meters_per_unit.reset();

  // Same bones, other motion and other End Sites: same id. Longer shin: other id.
  std::string other = Bvh(Daz(), 3, 60, [](int f) { return absl::StrCat(f, " 90 3 10 20 30"); });
  other = absl::StrReplaceAll(other, {{"OFFSET 0 18 0", "OFFSET 0 25 0"}});
  absl::StatusOr<Clip15> same = LoadClip15(testing::WriteFile(dir / "same.bvh", other), options);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->skeleton_id, a->skeleton_id);
  std::string longer =
      absl::StrReplaceAll(Bvh(Daz(), 2, 120, StandStill), {{"OFFSET 0 -40 0", "OFFSET 0 -41 0"}});
  absl::StatusOr<Clip15> diff = LoadClip15(testing::WriteFile(dir / "diff.bvh", longer), options);
  ASSERT_TRUE(diff.ok());
  EXPECT_NE(diff->skeleton_id, a->skeleton_id);
}

TEST(ClipLoaderTest, ZUpFilesAreTurnedYUp) {
  // Root Xrotation 90 tips the whole body so that its up is +Z.
  const auto dir = testing::MakeTempDir();
  const std::string path = testing::WriteFile(
      dir / "zup.bvh", Bvh(MotionBuilder(), 3, 30, [](int) { return "0 0 17 0 90 0"; }));
  LoadOptions options;
  options.leading_frames_to_drop = 0;
  absl::StatusOr<MotionClip> mc = LoadMotionClip(path, options);
  ASSERT_TRUE(mc.ok()) << mc.status();
  EXPECT_EQ(mc->info.up_axis, 2);
  EXPECT_EQ(mc->info.up_sign, 1);
  absl::StatusOr<Clip15> clip = MotionClipToClip15(*mc, options);
  ASSERT_TRUE(clip.ok());
  // Root height 17; the hip joints hang 2 x 5 units below it.
  EXPECT_NEAR(clip->At(0, kMidHip).y, 7 * clip->meters_per_unit, 1e-6);
  EXPECT_GT(clip->At(0, kNose).y, clip->At(0, kLAnkle).y + 0.5);

  ClipInfo info;
  info.meters_per_unit = 2;
  const Vec3 p{1, 2, 3};
  info.up_axis = 1;
  testing::ExpectNear(ToWorldMeters(info, p), {2, 4, 6});
  info.up_axis = 2;
  testing::ExpectNear(ToWorldMeters(info, {0, 0, 1}), {0, 2, 0});
  info.up_sign = -1;
  testing::ExpectNear(ToWorldMeters(info, {0, 0, -1}), {0, 2, 0});
  info.up_axis = 0;
  testing::ExpectNear(ToWorldMeters(info, {-1, 0, 0}), {0, 2, 0});
  info.up_sign = 1;
  testing::ExpectNear(ToWorldMeters(info, {1, 0, 0}), {0, 2, 0});
  info.up_axis = 1;
  info.up_sign = -1;
  testing::ExpectNear(ToWorldMeters(info, {0, -1, 0}), {0, 2, 0});
}

TEST(ClipLoaderTest, RefusesPositionsBeyondFloatRange) {
  // The root 1e41 cm (1e39 m) along X: finite in the file's doubles, infinite as the float
  // positions training reads. Refused, naming the file, the frame and a joint.
  const auto dir = testing::MakeTempDir();
  const std::string path = testing::WriteFile(
      dir / "far.bvh", Bvh(Daz(), 4, 30, [](int) { return std::string("1e41 95 0 0 0 0"); }));
  LoadOptions options;
  options.meters_per_unit = 0.01;
  options.leading_frames_to_drop = 0;
  absl::StatusOr<Clip15> clip = LoadClip15(path, options);
  ASSERT_TRUE(absl::IsInvalidArgument(clip.status())) << clip.status();
  EXPECT_TRUE(absl::StrContains(clip.status().message(), path + ": frame 0: joint "))
      << clip.status();
  EXPECT_TRUE(absl::StrContains(clip.status().message(), "beyond what a float holds"))
      << clip.status();
  // 1e39 cm (1e37 m) still fits a float and loads.
  const std::string near = testing::WriteFile(
      dir / "near.bvh", Bvh(Daz(), 4, 30, [](int) { return std::string("1e39 95 0 0 0 0"); }));
  EXPECT_TRUE(LoadClip15(near, options).ok()) << LoadClip15(near, options).status();
}

TEST(ClipLoaderTest, ListClipFilesIsRecursiveAndSorted) {
  const auto dir = testing::MakeTempDir();
  for (const char* f :
       {"b.bvh", "sub/A.BVH", "sub/c.amc", "sub/c.asf", "notes.txt", "z/deeper/e.bvh", "a.bvhx"}) {
    testing::WriteFile(dir / f, "x");
  }
  absl::StatusOr<std::vector<std::string>> files = ListClipFiles(dir.string());
  ASSERT_TRUE(files.ok()) << files.status();
  const std::string d = dir.string();
  EXPECT_EQ(*files, (std::vector<std::string>{d + "/b.bvh", d + "/sub/A.BVH", d + "/sub/c.amc",
                                              d + "/z/deeper/e.bvh"}));
  EXPECT_EQ(ListClipFiles(d + "/nope").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(LoadClip15(d + "/notes.txt").status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace transmomo::mocap
