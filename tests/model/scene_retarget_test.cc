// A scene retarget (Retargeter::RetargetScene): every person onto their own body in one batched
// pass gives what each person alone gives on the stage, and the stage keeps each person's place,
// hip path and size (so people's relative sizes and depth order) whatever body they are put on.
#include <gtest/gtest.h>

#include "absl/strings/str_format.h"
#include "model/learning_space.h"
#include "model/retargeter.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"
#include "tests/model/random_retargeter.h"

namespace transmomo {
namespace {

using testing::RandomRetargeter;

// A synthetic clip [T, 15, 2] pixels: `style`, `height_px` tall, its hip starting near (x, y).
torch::Tensor Person(SyntheticStyle style, int64_t frames, double height_px, double x, double y,
                     double phase = 0) {
  SyntheticOptions o;
  o.style = style;
  o.frames = frames;
  o.phase = phase;
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  auto t = torch::from_blob(xyz.data(), {frames, kNumJoints, 3}).clone();
  const float s = static_cast<float>(height_px / 1.7);
  auto u = t.select(2, 0) * s + static_cast<float>(x);
  auto v = static_cast<float>(y) - t.select(2, 1) * s;
  return torch::stack({u, v}, 2);
}

TEST(SceneRetargetTest, EveryPersonGetsWhatTheyGetAloneOnTheStage) {
  const Retargeter r = RandomRetargeter();
  // Three people of different lengths (one track each), two stored actors and an inline body.
  const std::vector<torch::Tensor> sources = {
      Person(SyntheticStyle::kDance, 64, 400, 400, 800),
      Person(SyntheticStyle::kWalk, 41, 250, 1000, 600, 0.5),
      Person(SyntheticStyle::kDance, 80, 320, 1500, 700, 1.0)};
  const auto actor0 = r.EncodeStructure(Person(SyntheticStyle::kWalk, 48, 500, 600, 900), true);
  const auto actor2 = r.EncodeStructure(Person(SyntheticStyle::kDance, 32, 200, 300, 400), true);
  const torch::Tensor inline_body = Person(SyntheticStyle::kWalk, 56, 700, 900, 1000, 0.3);
  std::vector<Retargeter::ScenePerson> people(3);
  for (int k = 0; k < 3; ++k) people[k].source = sources[k];
  people[0].target = &actor0;
  people[1].target_joints = inline_body;
  people[2].target = &actor2;
  const auto scene = r.RetargetScene(people);
  ASSERT_EQ(scene.people.size(), 3u);
  ASSERT_TRUE(scene.inline_targets[1].lift.lengths.defined());
  EXPECT_FALSE(scene.inline_targets[0].lift.lengths.defined());
  const auto inline_alone = r.Encode(inline_body, true, true);
  const EncodedSequence* targets[] = {&actor0, &inline_alone, &actor2};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(absl::StrFormat("person %d", k));
    const auto s = r.Encode(sources[k], true, true);
    const auto alone = Retargeter::RetargetLifted3d(
        sources[k], s, Retargeter::OnSourceStage(*targets[k], s), /*turn_to_target=*/false);
    ASSERT_EQ(scene.people[k].joints2d.sizes(), sources[k].sizes());
    EXPECT_TRUE(torch::allclose(scene.people[k].joints2d, alone.joints2d, 1e-3, 1e-2));
  }
}

TEST(SceneRetargetTest, TheStageKeepsEachPersonsPlacePathAndSize) {
  const Retargeter r = RandomRetargeter();
  // An adult in front and a child further back (higher in the frame, smaller), both put on the
  // same large body: each keeps their own hip path and height, so the child stays smaller.
  const auto adult = Person(SyntheticStyle::kDance, 64, 500, 500, 900);
  const auto child = Person(SyntheticStyle::kWalk, 64, 200, 1300, 500, 0.7);
  const auto body = r.EncodeStructure(Person(SyntheticStyle::kWalk, 64, 900, 900, 1000), true);
  std::vector<Retargeter::ScenePerson> people(2);
  people[0].source = adult;
  people[1].source = child;
  people[0].target = people[1].target = &body;
  const auto scene = r.RetargetScene(people);
  const torch::Tensor sources[] = {adult, child};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(absl::StrFormat("person %d", k));
    const auto& out = scene.people[k].joints2d;
    const auto hip_out = out.select(1, kMidHip), hip_in = sources[k].select(1, kMidHip);
    EXPECT_LT((hip_out - hip_in).abs().max().item<float>(), 0.5f);  // the source's hip path
    const float h_in = RobustBodyHeight(sources[k].unsqueeze(0)).item<float>();
    const float h_out = RobustBodyHeight(out.unsqueeze(0)).item<float>();
    EXPECT_NEAR(h_out / h_in, 1.0, 0.15);  // the source's size, not the 900 px body's
  }
  // Without the stage both would stand at the body's first hip at the body's size.
  const auto s = r.Encode(child, true, true);
  const auto framed = Retargeter::RetargetLifted3d(child, s, body, false).joints2d;
  EXPECT_GT((framed.select(1, kMidHip) - child.select(1, kMidHip)).abs().max().item<float>(),
            100.0f);
}

}  // namespace
}  // namespace transmomo
