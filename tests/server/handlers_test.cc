// Retarget's and RenderView's work on plain types (server/handlers/), without gRPC, on an
// engine with a random-weights model: a plan run on the engine (an inline lifted 3D target in
// one pass equals encoding it first), an actor made again within its caller's call, the poses
// RenderView draws, and the frame loop's PNGs, writer refusal, cancellation and deadline.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "absl/time/clock.h"
#include "formats/keypoint_clip.h"
#include "server/engine/engine.h"
#include "server/handlers/actor_encoding.h"
#include "server/handlers/render_frames.h"
#include "server/handlers/retarget_planning.h"
#include "server/handlers/retarget_runner.h"
#include "server/store/keypoint_pack.h"
#include "tests/server/test_model.h"

namespace transmomo::server {
namespace {

// A person about 300 px tall swaying in a 640 x 480 frame, arms swinging with `phase`:
// our 15 joints (TRANSMOMO15), confidence 1.
formats::KeypointClip Person(int64_t frames, float scale, double phase) {
  const float base[kJoints][2] = {{0, -150},  {0, -120},  {-30, -120}, {-40, -80}, {-45, -40},
                                  {30, -120}, {40, -80},  {45, -40},   {0, -20},   {-15, -20},
                                  {-17, 50},  {-18, 120}, {15, -20},   {17, 50},   {18, 120}};
  formats::KeypointClip c;
  c.frames = frames;
  c.width = 640, c.height = 480, c.fps = 30;
  for (int64_t t = 0; t < frames; ++t) {
    const float sway = 10 * static_cast<float>(std::sin(0.2 * t + phase));
    for (int j = 0; j < kJoints; ++j) {
      float dx = base[j][0], dy = base[j][1];
      if (j == 4 || j == 7) dx += (j == 4 ? -1 : 1) * sway;  // wrists
      c.data.insert(c.data.end(), {320 + sway + scale * dx, 300 + scale * dy, 1.f});
    }
  }
  return c;
}

class HandlersTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto engine = Engine::Load(testing::MakeTestModelFile(), EngineOptions());
    ASSERT_TRUE(engine.ok()) << engine.status();
    engine_ = engine->release();
  }
  static PreparedClip Prepared(int64_t frames, float scale, double phase) {
    auto p = engine_->Prepare(Person(frames, scale, phase), {Cleaning::Mode::kOff, 0});
    EXPECT_TRUE(p.ok()) << p.status();
    return *p;
  }
  static const Engine* engine_;
};
const Engine* HandlersTest::engine_ = nullptr;

float MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST_F(HandlersTest, AnInlineLifted3dTargetInOnePassEqualsEncodingItFirst) {
  RetargetPlan plan;
  plan.source = Prepared(48, 1.0f, 0.0);
  plan.inline_target = true;
  plan.target_clip = Prepared(40, 1.2f, 1.0);
  plan.width = 640, plan.height = 480;
  plan.method = RetargetMethod::kLifted3d;
  for (ViewMode view : {ViewMode::kTarget, ViewMode::kSource}) {
    plan.view = view;
    auto got = RunRetarget(*engine_, plan, CallContext());
    ASSERT_TRUE(got.ok()) << got.status();
    EXPECT_EQ(got->decoded.frames, 48);
    EXPECT_EQ(got->width, 640);
    EXPECT_EQ(got->fps, 30);
    auto target = engine_->Encode(plan.target_clip.rows(), CodeSet::kProfile, CallContext());
    ASSERT_TRUE(target.ok()) << target.status();
    EXPECT_FLOAT_EQ(got->start_x, target->placement.start_x);
    RetargetSpec onto_codes;
    onto_codes.source = plan.source.rows();
    onto_codes.target_codes = &*target;
    onto_codes.method = RetargetMethod::kLifted3d;
    onto_codes.view = view;
    auto want = engine_->Retarget(onto_codes, CallContext());
    ASSERT_TRUE(want.ok()) << want.status();
    EXPECT_LT(MaxAbsDiff(got->decoded.joints2d, want->decoded.joints2d), 0.05f);
  }
  // The decoder onto the same inline target: the source's length in the target's frame.
  plan.method = RetargetMethod::kDecoder;
  auto decoded = RunRetarget(*engine_, plan, CallContext());
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_EQ(decoded->decoded.joints2d.size(), 48u * kJoints * 2);
}

TEST_F(HandlersTest, PosesToDrawAreTheClipsOwnOrTurnedPerFrame) {
  const PreparedClip clip = Prepared(30, 1.0f, 0.5);
  auto own = PosesToDraw(*engine_, &clip, nullptr, {}, CallContext());
  ASSERT_TRUE(own.ok()) << own.status();
  EXPECT_EQ(own->poses, clip.xy);
  EXPECT_EQ(own->frame_yaws, std::vector<double>(30, 0.0));
  auto turned = PosesToDraw(*engine_, &clip, nullptr, {0.0, 3.0}, CallContext());
  ASSERT_TRUE(turned.ok()) << turned.status();
  ASSERT_EQ(turned->frame_yaws.size(), 30u);
  EXPECT_EQ(turned->frame_yaws.front(), 0.0);
  EXPECT_NEAR(turned->frame_yaws.back(), 3.0, 1e-9);
  EXPECT_EQ(turned->poses.size(), clip.xy.size());
}

TEST_F(HandlersTest, RenderFramesWritesOnePngPerFrameAndStopsWhenTold) {
  RenderJob job;
  job.poses = Prepared(5, 1.0f, 0.0).xy;
  job.frames = 5;
  job.frame_w = 640, job.frame_h = 480, job.out_w = 320, job.out_h = 240;
  std::string png;
  std::vector<std::string> written;
  auto all = RenderFrames(job, CallContext(), &png, [&](int64_t t) {
    EXPECT_EQ(t, static_cast<int64_t>(written.size()));
    written.push_back(png);
    return true;
  });
  ASSERT_TRUE(all.ok()) << all;
  ASSERT_EQ(written.size(), 5u);
  for (const auto& frame : written) EXPECT_EQ(frame.substr(0, 4), "\x89PNG");
  EXPECT_NE(written[0], written[4]);  // the figure moves
  // The reader goes away at frame 2.
  auto gone = RenderFrames(job, CallContext(), &png, [](int64_t t) { return t < 2; });
  EXPECT_EQ(gone.code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(gone.message(), "the client went away after 2 of 5 frames");
  // Cancelled, or past the deadline, before any frame: nothing is written.
  int calls = 0;
  CallContext cancelled;
  cancelled.is_cancelled = [] { return true; };
  EXPECT_EQ(RenderFrames(job, cancelled, &png, [&](int64_t) { return ++calls > 0; }).code(),
            absl::StatusCode::kCancelled);
  CallContext late;
  late.deadline = absl::Now() - absl::Seconds(1);
  EXPECT_EQ(RenderFrames(job, late, &png, [&](int64_t) { return ++calls > 0; }).code(),
            absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(calls, 0);
}

// The view and method a request gets, and the combinations refused before any clip is cleaned.
TEST(RetargetPlanningTest, ViewAndMethodDefaultsAndRefusals) {
  auto plain = ChooseViewAndMethod(std::nullopt, std::nullopt, 0, "");
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_EQ(plain->view, ViewMode::kTarget);
  EXPECT_EQ(plain->method, RetargetMethod::kLifted3d);
  EXPECT_FALSE(plain->method_asked);
  auto turn = ChooseViewAndMethod(ViewMode::kYaw, std::nullopt, 0.5, "");
  ASSERT_TRUE(turn.ok()) << turn.status();
  EXPECT_EQ(turn->method, RetargetMethod::kDecoder);  // the default for a turn
  EXPECT_EQ(turn->yaw, 0.5);
  auto lifted = ChooseViewAndMethod(std::nullopt, RetargetMethod::kLiftedLimbs, 0, "");
  ASSERT_TRUE(lifted.ok()) << lifted.status();
  EXPECT_EQ(lifted->view, ViewMode::kSource);  // its only view
  EXPECT_TRUE(lifted->method_asked);

  auto wrong_view =
      ChooseViewAndMethod(ViewMode::kTarget, RetargetMethod::kLiftedLimbs, 0, "retarget.");
  EXPECT_EQ(wrong_view.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(wrong_view.status().message().rfind(
                "retarget.view: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view "
                "(got VIEW_MODE_TARGET)",
                0),
            0u)
      << wrong_view.status();
  auto turned_lifted = ChooseViewAndMethod(ViewMode::kSource, RetargetMethod::kLiftedLimbs, 1, "");
  EXPECT_EQ(turned_lifted.status().message().rfind("yaw: method RETARGET_METHOD_LIFTED_LIMBS", 0),
            0u)
      << turned_lifted.status();
  auto stray_yaw = ChooseViewAndMethod(ViewMode::kTarget, std::nullopt, 1, "");
  EXPECT_EQ(stray_yaw.status().message(),
            "yaw: only used with view = VIEW_MODE_YAW (got VIEW_MODE_TARGET)");
}

// An actor profile of another model is made again from its stored keypoints with
// ActorReencoder, within the call that needs it: an expired deadline or a cancelled caller stops
// it (the stored profile stays as it was), and otherwise it is made as EncodeActor makes it,
// with the limb lengths and lift geometry, and stored for this model.
TEST_F(HandlersTest, AReencodeRunsWithinTheCallersDeadlineAndCancellation) {
  auto store = NewMemoryProfileStore();
  ActorLibrary actors(store.get(), engine_->model_version(), 10, 100);
  const PreparedClip clip = Prepared(40, 1.1f, 0.3);
  auto codes = EncodeActor(*engine_, clip, CallContext());
  ASSERT_TRUE(codes.ok()) << codes.status();
  EXPECT_EQ(codes->limb_lengths.size(), static_cast<size_t>(kLimbGroups));
  EXPECT_FALSE(codes->lift.empty());
  EXPECT_EQ(codes->hand_size, 0);  // no hands in this clip
  bool replaced = false;
  ASSERT_TRUE(
      actors.Create("", "old", *codes, 40, false, &replaced, *PackKeypoints(clip.xy, clip.frames()))
          .ok());
  ActorProfile stale = *store->Get("old");
  stale.model_version = "an-older-model";
  ASSERT_TRUE(store->Put(stale, /*overwrite=*/true, nullptr).ok());
  const ViewAndMethod by_default = *ChooseViewAndMethod(std::nullopt, std::nullopt, 0, "");

  CallContext expired;
  expired.deadline = absl::Now() - absl::Seconds(1);
  auto late = PlanOntoActor(by_default, Prepared(32, 1, 0), actors, "", "old", "",
                            ActorReencoder(*engine_, expired));
  EXPECT_EQ(late.status().code(), absl::StatusCode::kDeadlineExceeded) << late.status();
  EXPECT_EQ(late.status().message().rfind("actor_id: actor \"old\"", 0), 0u) << late.status();
  CallContext cancelled;
  cancelled.is_cancelled = [] { return true; };
  auto gone = PlanOntoActor(by_default, Prepared(32, 1, 0), actors, "", "old", "",
                            ActorReencoder(*engine_, cancelled));
  EXPECT_EQ(gone.status().code(), absl::StatusCode::kCancelled) << gone.status();
  EXPECT_EQ(store->Get("old")->model_version, "an-older-model");
  EXPECT_EQ(actors.reencoded(), 0);

  auto made = PlanOntoActor(by_default, Prepared(32, 1, 0), actors, "", "old", "",
                            ActorReencoder(*engine_, CallContext()));
  ASSERT_TRUE(made.ok()) << made.status();
  EXPECT_EQ(made->method, RetargetMethod::kLifted3d);
  EXPECT_EQ(store->Get("old")->model_version, engine_->model_version());
  EXPECT_EQ(actors.reencoded(), 1);
  // From the packed keypoints (under 0.02 px off): the same codes up to that rounding.
  EXPECT_LT(MaxAbsDiff(made->target.body, codes->body), 1e-3f);
}

// Onto an actor: the profile's frame and codes; the default lifted 3D falls back to the decoder
// for a profile without lift geometry, an asked-for one and lifted limbs without limb lengths
// are FAILED_PRECONDITION; an inline clip is encoded when the plan runs.
TEST_F(HandlersTest, PlansOntoAnActorFallBackOrRefuseWhereTheProfileLacksGeometry) {
  auto store = NewMemoryProfileStore();
  ActorLibrary actors(store.get(), engine_->model_version(), 10, 100);
  auto codes = engine_->Encode(Prepared(40, 1.1f, 0.3).rows(), CodeSet::kProfile, CallContext());
  ASSERT_TRUE(codes.ok()) << codes.status();
  bool replaced = false;
  ASSERT_TRUE(actors.Create("", "full", *codes, 40, false, &replaced).ok());
  Codes bare = *codes;
  bare.lift = LiftGeometry();
  bare.limb_lengths.clear();
  ASSERT_TRUE(actors.Create("", "bare", bare, 40, false, &replaced).ok());

  const ViewAndMethod by_default = *ChooseViewAndMethod(std::nullopt, std::nullopt, 0, "");
  auto full = PlanOntoActor(by_default, Prepared(32, 1, 0), actors, "", "full", "");
  ASSERT_TRUE(full.ok()) << full.status();
  EXPECT_EQ(full->method, RetargetMethod::kLifted3d);
  EXPECT_FALSE(full->inline_target);
  EXPECT_EQ(full->width, 640);
  EXPECT_EQ(full->target.body, codes->body);
  auto fallback = PlanOntoActor(by_default, Prepared(32, 1, 0), actors, "", "bare", "");
  ASSERT_TRUE(fallback.ok()) << fallback.status();
  EXPECT_EQ(fallback->method, RetargetMethod::kDecoder);

  const ViewAndMethod asked = *ChooseViewAndMethod(std::nullopt, RetargetMethod::kLifted3d, 0, "");
  auto refused = PlanOntoActor(asked, Prepared(32, 1, 0), actors, "", "bare", "retarget.");
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(refused.status().message().rfind("retarget.actor_id: actor \"bare\"", 0), 0u)
      << refused.status();
  const ViewAndMethod limbs =
      *ChooseViewAndMethod(std::nullopt, RetargetMethod::kLiftedLimbs, 0, "");
  EXPECT_EQ(PlanOntoActor(limbs, Prepared(32, 1, 0), actors, "", "bare", "").status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(PlanOntoActor(by_default, Prepared(32, 1, 0), actors, "", "nobody", "").status().code(),
            absl::StatusCode::kNotFound);

  const RetargetPlan onto_clip =
      PlanOntoClip(by_default, Prepared(32, 1, 0), Prepared(40, 1.2f, 1));
  EXPECT_TRUE(onto_clip.inline_target);
  EXPECT_EQ(onto_clip.target_clip.frames(), 40);
  EXPECT_EQ(onto_clip.view, ViewMode::kTarget);
}

}  // namespace
}  // namespace transmomo::server
