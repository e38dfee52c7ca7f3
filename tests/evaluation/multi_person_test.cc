// The multi-person protocol on synthetic performers (no data needed): identities are kept in
// every layout, the scene keeps where people stand, how big they are and who is in front where
// the per-person baseline loses it, and a person nobody hides is retargeted as well as alone.
#include "evaluation/multi_person.h"

#include <gtest/gtest.h>

#include "model/learning_space.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"
#include "tests/model/random_retargeter.h"

namespace transmomo {
namespace {

using testing::RandomRetargeter;

// Synthetic motions on three body shapes (characters), each seen at its own yaw: what
// BuildBenchmark makes of mocap clips.
std::vector<BenchmarkMotion> SyntheticMotions() {
  const SyntheticStyle styles[] = {SyntheticStyle::kDance, SyntheticStyle::kWalk,
                                   SyntheticStyle::kWave, SyntheticStyle::kDance};
  std::vector<BodyShape> bodies(3);
  for (double& l : bodies[1].lengths) l *= 1.15;
  bodies[2].lengths[6] *= 0.8;  // short thighs and shins
  bodies[2].lengths[7] *= 0.8;
  std::vector<BenchmarkMotion> motions;
  for (int m = 0; m < 4; ++m) {
    BenchmarkMotion motion;
    motion.name = "synthetic" + std::to_string(m);
    motion.yaw = 0.3 * m;
    motion.skeleton_id = "synthetic";
    motion.family = "synthetic";
    for (const BodyShape& body : bodies) {
      SyntheticOptions o;
      o.style = styles[m];
      o.frames = 90;
      o.phase = 0.7 * m;
      auto xyz = SynthesizeMotion(body, o);
      auto positions = torch::from_blob(xyz.data(), {o.frames, kNumJoints, 3}).clone();
      motion.views.push_back(ProjectAtYaw(positions, motion.yaw));
      motion.heights.push_back(positions[0].select(1, 1).max().item<double>() -
                               positions[0].select(1, 1).min().item<double>());
      motion.group_lengths.push_back(MedianGroupLengths(positions.unsqueeze(0)).squeeze(0));
      motion.positions.push_back(std::move(positions));
    }
    motions.push_back(std::move(motion));
  }
  return motions;
}

TEST(MultiPersonTest, TheSceneKeepsIdentitiesPlacesSizesAndDepthOrder) {
  const auto motions = SyntheticMotions();
  const Retargeter r = RandomRetargeter();
  MultiPersonOptions options;
  options.scenes = 8;  // every layout twice
  const MultiPersonResult result = RunMultiPersonBenchmark(motions, r, options);
  ASSERT_EQ(result.by_layout.size(), 4u);
  const LayoutResult& all = result.all;
  EXPECT_EQ(all.scenes, 8);
  EXPECT_EQ(all.people, 2 * 2 + 2 * 2 + 2 * 2 + 2 * 3);
  EXPECT_GT(all.person_frames, 0.9 * 90 * all.people);
  EXPECT_EQ(all.identity_switches, 0);
  // Only someone standing behind another can be hidden too much to place.
  EXPECT_EQ(all.refused_people, result.by_layout.at("one_behind").refused_people);
  const PlacementSums& scene = all.placement.at("scene");
  const PlacementSums& baseline = all.placement.at("per_person");
  ASSERT_GT(scene.frames, 0);
  EXPECT_LT(scene.distance_error(), 0.05);  // the pair's distance, in body heights
  EXPECT_GT(baseline.distance_error(), 0.5);
  // (Sizes carry the untrained network's proportions.)
  EXPECT_LT(scene.size_ratio_error(), 0.5 * baseline.size_ratio_error());
  ASSERT_GT(scene.order_frames, 0);
  EXPECT_EQ(scene.order_kept_fraction(), 1.0);
  EXPECT_LT(baseline.order_kept_fraction(), 0.9);
  // Nobody hides anybody side by side: each person as well as alone on the same pair.
  const LayoutResult& side = result.by_layout.at("side_by_side");
  const double alone = side.errors.at("single_person_unoccluded").mse();
  ASSERT_GT(side.errors.at("scene_unoccluded").count, 0);
  EXPECT_LT(side.errors.at("scene_unoccluded").mse(), 1.1 * alone);
  // One behind the other: the one behind is hidden in part.
  const LayoutResult& behind = result.by_layout.at("one_behind");
  EXPECT_LT(behind.errors.at("scene_unoccluded").pairs, behind.errors.at("scene").pairs);
  // Every point of every person is seen, hidden or in a frame the person is not detected in,
  // for the scene and the single-person protocol alike (the same points).
  for (const auto& [name, layout] : result.by_layout) {
    for (const std::string method : {"scene", "single_person"}) {
      double points = 0;
      for (const char* part : {"_seen", "_hidden", "_undetected"}) {
        const auto it = layout.errors.find(method + part);
        if (it != layout.errors.end()) points += it->second.count;
      }
      EXPECT_EQ(points, layout.errors.at("scene").count) << name << " " << method;
    }
  }
  ASSERT_GT(behind.errors.at("scene_hidden").count, 0);
  // What nobody saw is guessed: worse than what the camera showed.
  EXPECT_GT(behind.errors.at("scene_hidden").mse(), behind.errors.at("scene_seen").mse());
}

}  // namespace
}  // namespace transmomo
