// real_data_test.cc: loads real files of every family in
// $TRANSMOMO_DATA/mocap (default: <source tree>/../shared/data) and checks
// plausibility: Y up, metres, constant bone lengths, left/right not swapped,
// ASF/AMC == BVH for CMU 01_01, shared skeleton ids, and loading speed (prints
// per-family totals). Skips when the data folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "absl/strings/match.h"
#include "mocap/clip_loader.h"

namespace transmomo::mocap {
namespace {

std::string MocapDir() {
  const char* env = std::getenv("TRANSMOMO_DATA");
  return std::string(env != nullptr && *env != '\0' ? env : TRANSMOMO_DEFAULT_DATA_DIR) + "/mocap";
}

#define SKIP_WITHOUT_DATA()                                                             \
  if (!std::filesystem::is_directory(MocapDir())) {                                     \
    GTEST_SKIP() << "real mocap data not found at " << MocapDir()                       \
                 << " (set TRANSMOMO_DATA to the shared/data folder to run this test)"; \
  }

struct Sample {
  const char* family_folder;
  const char* relative_path;
  const char* performer;
};

const Sample kSamples[] = {
    {"cmu_daz_przestr", "cmu_daz_przestr/data/07/07_01.bvh", "cmu/07"},
    {"cmu_daz_salsa_beemsoft", "cmu_daz_salsa_beemsoft/public/shared/bvh/60/60_01_scaled.bvh",
     "cmu/60"},
    {"cmu_iclone_ccrig", "cmu_iclone_ccrig/All_BVH/subjects/005/005_02.bvh", "cmu/05"},
    {"cmu_fairmotion", "cmu_fairmotion/tests/data/01_01.bvh", "cmu/01"},
    {"cmu_fairmotion", "cmu_fairmotion/tests/data/01_01.amc", "cmu/01"},
    {"bandai_namco_ds1",
     "bandai_namco_ds1/dataset/Bandai-Namco-Research-Motiondataset-1/data/"
     "dataset-1_walk_normal_001.bvh",
     "bandai/normal"},
    {"xia_deep_motion_editing",
     "xia_deep_motion_editing/style_transfer/data/xia_test/neutral_01_000.bvh", "xia"},
};

Vec3 Horizontal(const Vec3& v) { return {v.x, 0.0, v.z}; }

TEST(RealDataTest, OneClipPerFamilyIsPlausible) {
  SKIP_WITHOUT_DATA();
  for (const Sample& s : kSamples) {
    const std::string path = MocapDir() + "/" + s.relative_path;
    SCOPED_TRACE(path);
    absl::StatusOr<MotionClip> mc = LoadMotionClip(path);
    ASSERT_TRUE(mc.ok()) << mc.status();
    EXPECT_EQ(mc->info.up_axis, 1);  // every family is Y up
    EXPECT_EQ(mc->info.up_sign, 1);
    LoadOptions full_rate;
    full_rate.target_fps = 0;
    absl::StatusOr<Clip15> clip = MotionClipToClip15(*mc, full_rate);
    ASSERT_TRUE(clip.ok()) << clip.status();
    EXPECT_EQ(clip->performer, s.performer);
    EXPECT_GT(clip->num_frames, 100);
    EXPECT_GE(clip->ankle_to_head_m, 1.0);
    EXPECT_LE(clip->ankle_to_head_m, 2.2);

    // Head above the ankles (Y up, metres) in practically every frame, with a
    // standing-person-like median height.
    std::vector<double> head_height;
    int head_above = 0;
    for (int f = 0; f < clip->num_frames; ++f) {
      const double ankles = 0.5 * (clip->At(f, kLAnkle).y + clip->At(f, kRAnkle).y);
      head_height.push_back(clip->At(f, kNose).y - ankles);
      if (head_height.back() > 0.3) ++head_above;
    }
    std::sort(head_height.begin(), head_height.end());
    const double median = head_height[head_height.size() / 2];
    EXPECT_GE(head_above, 0.98 * clip->num_frames);
    EXPECT_GT(median, 1.0);
    EXPECT_LT(median, 2.0);

    // Bone lengths constant over frames (1 mm).
    constexpr int kBones[][2] = {{kRShoulder, kRElbow}, {kRElbow, kRWrist}, {kLShoulder, kLElbow},
                                 {kLElbow, kLWrist},    {kRHip, kRKnee},    {kRKnee, kRAnkle},
                                 {kLHip, kLKnee},       {kLKnee, kLAnkle}};
    for (const auto& b : kBones) {
      double lo = 1e9, hi = -1e9;
      for (int f = 0; f < clip->num_frames; ++f) {
        const double len = Norm(clip->At(f, b[0]) - clip->At(f, b[1]));
        lo = std::min(lo, len);
        hi = std::max(hi, len);
      }
      EXPECT_LT(hi - lo, 1e-3) << Joint15Name(b[0]) << "-" << Joint15Name(b[1]);
      EXPECT_GT(lo, 0.15) << Joint15Name(b[0]) << "-" << Joint15Name(b[1]);
      EXPECT_LT(hi, 0.7) << Joint15Name(b[0]) << "-" << Joint15Name(b[1]);
    }

    // Left/right not swapped: the facing direction implied by left/right,
    // up x (R - L), must agree with where the toes point (toe = the ankle
    // joint's first child), for shoulders and hips alike.
    absl::StatusOr<JointMap15> map = MapJoints15(mc->skeleton);
    ASSERT_TRUE(map.ok());
    const int l_toe = mc->skeleton.Children(map->source[kLAnkle]).at(0);
    const int r_toe = mc->skeleton.Children(map->source[kRAnkle]).at(0);
    int agree_hips = 0;
    int agree_shoulders = 0;
    std::vector<Vec3> g;
    const Vec3 up{0, 1, 0};
    for (int f = 0; f < mc->num_frames; ++f) {
      ComputeGlobalPositions(*mc, f, &g);
      auto w = [&](int j) { return ToWorldMeters(mc->info, g[j]); };
      const Vec3 toes = Horizontal(w(l_toe) - w(map->source[kLAnkle])) +
                        Horizontal(w(r_toe) - w(map->source[kRAnkle]));
      const Vec3 hips = Cross(up, w(map->source[kRHip]) - w(map->source[kLHip]));
      const Vec3 shoulders = Cross(up, w(map->source[kRShoulder]) - w(map->source[kLShoulder]));
      if (Dot(toes, hips) > 0) ++agree_hips;
      if (Dot(toes, shoulders) > 0) ++agree_shoulders;
    }
    std::printf(
        "%-22s %5d frames, ankle-to-head %.3f m, median head height %.3f m, facing "
        "agrees with toes: hips %.1f%%, shoulders %.1f%%\n",
        clip->family.c_str(), clip->num_frames, clip->ankle_to_head_m, median,
        100.0 * agree_hips / mc->num_frames, 100.0 * agree_shoulders / mc->num_frames);
    EXPECT_GE(agree_hips, 0.95 * mc->num_frames);
    EXPECT_GE(agree_shoulders, 0.85 * mc->num_frames);
  }
}

TEST(RealDataTest, AsfAmcMatchesTheBvhOfCmu01_01) {
  SKIP_WITHOUT_DATA();
  const std::string dir = MocapDir() + "/cmu_fairmotion/tests/data/";
  LoadOptions options;
  options.target_fps = 0;
  options.center_mode = CenterJointMode::kSourceJoints;
  absl::StatusOr<Clip15> amc = LoadClip15(dir + "01_01.amc", options);
  absl::StatusOr<Clip15> bvh = LoadClip15(dir + "01_01.bvh", options);
  ASSERT_TRUE(amc.ok()) << amc.status();
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  // The BVH's T-pose frame is dropped; then the takes align frame by frame.
  ASSERT_EQ(amc->num_frames, bvh->num_frames);
  EXPECT_EQ(amc->num_frames, 2751);
  EXPECT_EQ(amc->performer, bvh->performer);
  // Legs relative to the root, upper body relative to the neck base: the
  // cgspeed BVH drops the ASF "thorax" bone (its Neck/LeftShoulder sit on
  // Spine1 with a zero offset), so its upper body is ~12 cm lower.
  double worst_legs = 0.0;
  double worst_upper = 0.0;
  for (int f = 0; f < amc->num_frames; ++f) {
    for (int k : {kRHip, kRKnee, kRAnkle, kLHip, kLKnee, kLAnkle}) {
      const Vec3 d = (amc->At(f, k) - amc->At(f, kMidHip)) - (bvh->At(f, k) - bvh->At(f, kMidHip));
      worst_legs = std::max(worst_legs, Norm(d));
    }
    for (int k : {kNose, kRShoulder, kRElbow, kRWrist, kLShoulder, kLElbow, kLWrist}) {
      const Vec3 d = (amc->At(f, k) - amc->At(f, kNeck)) - (bvh->At(f, k) - bvh->At(f, kNeck));
      worst_upper = std::max(worst_upper, Norm(d));
    }
  }
  std::printf("01_01 ASF/AMC vs BVH: worst leg difference %.4f m, worst upper-body %.4f m\n",
              worst_legs, worst_upper);
  EXPECT_LT(worst_legs, 0.005);
  EXPECT_LT(worst_upper, 0.01);
  EXPECT_NEAR(amc->ankle_to_head_m - bvh->ankle_to_head_m, 2.06488 * 0.0254 / 0.45, 1e-3);
}

TEST(RealDataTest, LoadsEverythingQuicklyAndSharesSkeletons) {
  SKIP_WITHOUT_DATA();
  absl::StatusOr<std::vector<std::string>> files = ListClipFiles(MocapDir());
  ASSERT_TRUE(files.ok()) << files.status();
  struct Totals {
    int clips = 0;
    long frames_30fps = 0;
    std::map<std::string, int> skeletons;
  };
  std::map<std::string, Totals> by_folder;
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& path : *files) {
    absl::StatusOr<Clip15> clip = LoadClip15(path);
    ASSERT_TRUE(clip.ok()) << clip.status();
    const std::string rel = path.substr(MocapDir().size() + 1);
    Totals& t = by_folder[rel.substr(0, rel.find('/'))];
    ++t.clips;
    t.frames_30fps += clip->num_frames;
    ++t.skeletons[clip->skeleton_id];
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int clips = 0;
  long frames = 0;
  for (const auto& [folder, t] : by_folder) {
    std::printf("%-26s %4d clips %7ld frames at 30 fps (%.1f min), %zu skeleton id(s)\n",
                folder.c_str(), t.clips, t.frames_30fps, t.frames_30fps / 1800.0,
                t.skeletons.size());
    clips += t.clips;
    frames += t.frames_30fps;
  }
  std::printf("all: %d clips, %ld frames at 30 fps, loaded in %.2f s\n", clips, frames, seconds);
  EXPECT_EQ(clips, 253);  // 252 BVH + 1 AMC
  EXPECT_EQ(by_folder["bandai_namco_ds1"].clips, 174);
  EXPECT_EQ(by_folder["bandai_namco_ds1"].skeletons.size(), 1u);  // "proportion-aligned"
  EXPECT_EQ(by_folder["cmu_daz_przestr"].skeletons.size(), 1u);
  EXPECT_EQ(
      by_folder["cmu_daz_salsa_beemsoft"].skeletons,
      (std::map<std::string, int>{{by_folder["cmu_daz_przestr"].skeletons.begin()->first, 6}}));
  EXPECT_EQ(by_folder["cmu_iclone_ccrig"].skeletons.size(), 1u);
  EXPECT_EQ(by_folder["xia_deep_motion_editing"].skeletons.size(), 1u);
  EXPECT_LT(seconds, 60.0) << "loading should take seconds, not minutes";
}

}  // namespace
}  // namespace transmomo::mocap
