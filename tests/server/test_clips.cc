// Test sequences; see test_clips.h.
#include "tests/server/test_clips.h"

#include <array>
#include <vector>

#include "model/synthetic_motion.h"

namespace transmomo::testing {
namespace {

std::vector<float> Pixels(Figure figure, int frames) {  // [frames, 15, 2]
  SyntheticOptions o;
  o.frames = frames;
  o.style = figure == Figure::kWalker ? SyntheticStyle::kWalk : SyntheticStyle::kDance;
  o.heading = figure == Figure::kWalker ? 1.3 : 0.2;
  BodyShape body;
  if (figure == Figure::kDancer) body.lengths = {0.21, 0.22, 0.26, 0.24, 0.44, 0.14, 0.39, 0.37};
  const auto xyz = SynthesizeMotion(body, o);
  std::vector<float> xy(frames * 15 * 2);
  for (int i = 0; i < frames * 15; ++i) {
    xy[2 * i] = 200.f + 170.f * xyz[3 * i];
    xy[2 * i + 1] = 420.f - 170.f * xyz[3 * i + 1];
  }
  return xy;
}

v1::KeypointSequence Base(int frames, v1::JointLayout layout, int joints) {
  v1::KeypointSequence s;
  s.set_layout(layout);
  s.set_frames(frames);
  s.set_joints(joints);
  s.set_width(640);
  s.set_height(480);
  s.set_fps(30);
  s.mutable_data()->Resize(frames * joints * 3, 0.f);
  return s;
}

}  // namespace

v1::KeypointSequence MakeSequence(Figure figure, int frames) {
  auto s = Base(frames, v1::JOINT_LAYOUT_TRANSMOMO15, 15);
  const auto xy = Pixels(figure, frames);
  for (int i = 0; i < frames * 15; ++i) {
    s.set_data(3 * i, xy[2 * i]);
    s.set_data(3 * i + 1, xy[2 * i + 1]);
    s.set_data(3 * i + 2, 0.9f);
  }
  return s;
}

v1::KeypointSequence MakeBody25Sequence(Figure figure, int frames) {
  auto s = Base(frames, v1::JOINT_LAYOUT_BODY25, 25);
  const auto xy = Pixels(figure, frames);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < 15; ++j) {
      s.set_data((f * 25 + j) * 3, xy[(f * 15 + j) * 2]);
      s.set_data((f * 25 + j) * 3 + 1, xy[(f * 15 + j) * 2 + 1]);
      s.set_data((f * 25 + j) * 3 + 2, 0.9f);
    }
  }
  return s;
}

v1::KeypointSequence MakeCoco17Sequence(Figure figure, int frames) {
  // COCO index -> our joint (eyes and ears are put at the nose).
  static constexpr std::array<int, 17> kOurs = {0, 0, 0,  0, 0,  5,  2,  6, 3,
                                                7, 4, 12, 9, 13, 10, 14, 11};
  auto s = Base(frames, v1::JOINT_LAYOUT_COCO17, 17);
  const auto xy = Pixels(figure, frames);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < 17; ++c) {
      s.set_data((f * 17 + c) * 3, xy[(f * 15 + kOurs[c]) * 2]);
      s.set_data((f * 17 + c) * 3 + 1, xy[(f * 15 + kOurs[c]) * 2 + 1]);
      s.set_data((f * 17 + c) * 3 + 2, 0.9f);
    }
  }
  return s;
}

v1::Codes ZeroCodes() {
  v1::Codes c;
  c.mutable_motion()->set_frames(24);
  c.mutable_motion()->set_length(3);
  c.mutable_motion()->mutable_values()->Resize(3 * 128, 0.f);
  c.mutable_body()->Resize(256, 0.f);
  c.mutable_view()->Resize(8, 0.f);
  c.mutable_placement()->set_scale(300);
  c.mutable_placement()->set_start_x(320);
  c.mutable_placement()->set_start_y(300);
  c.set_width(640);
  c.set_height(480);
  c.set_fps(30);
  return c;
}

}  // namespace transmomo::testing
