// The conversion layer and the engine below the gRPC edge: joint layout conversion, the
// per-frame yaw projection against the model's own Decode(yaw), deadlines before inference.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <thread>

#include "formats/keypoint_layouts.h"
#include "server/api/proto_conversion.h"
#include "server/api/status_util.h"
#include "server/engine/engine.h"
#include "server/engine/slot_pool.h"
#include "server/handlers/yaw_projection.h"
#include "server/types/log_throttle.h"
#include "server/types/retry_after.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"

namespace transmomo::server {
namespace {

// One frame of `joints` points where point i sits at (10 i + 5, i + 1), confidence 0.9.
v1::KeypointSequence NumberedFrame(v1::JointLayout layout, int joints) {
  v1::KeypointSequence seq;
  seq.set_layout(layout);
  seq.set_frames(1);
  seq.set_joints(joints);
  seq.set_width(640);
  seq.set_height(480);
  seq.set_fps(30);
  for (int i = 0; i < joints; ++i) {
    seq.add_data(10.f * i + 5);
    seq.add_data(i + 1.f);
    seq.add_data(0.9f);
  }
  return seq;
}

struct WireLayoutCase {
  v1::JointLayout layout;
  int joints;
  int r_shoulder;            // the layout's index of our joint 2
  int l_ankle;               // ... of our joint 14
  int mid_hip_a, mid_hip_b;  // mid-hip: one index (b < 0) or the midpoint of two
};

class WireLayoutTest : public ::testing::TestWithParam<WireLayoutCase> {};

// The server keeps a clip in its wire layout and takes our joints of it through
// formats/keypoint_layouts when it cleans it (Engine::Prepare; the formats tests check each
// table entry); here: the enum reaches the right table and the joint count is enforced.
TEST_P(WireLayoutTest, MapsToOurJoints) {
  const WireLayoutCase c = GetParam();
  auto clip = ClipFromProto(NumberedFrame(c.layout, c.joints), "source", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  ASSERT_EQ(formats::JointCount(clip->layout), c.joints);
  const std::vector<float> ours = formats::ToTransmomo15(clip->layout, 1, clip->data.data());
  EXPECT_FLOAT_EQ(ours[3 * 2], 10.f * c.r_shoulder + 5);
  EXPECT_FLOAT_EQ(ours[3 * 14], 10.f * c.l_ankle + 5);
  const float mid = c.mid_hip_b < 0 ? 10.f * c.mid_hip_a + 5
                                    : 0.5f * (10.f * c.mid_hip_a + 5 + 10.f * c.mid_hip_b + 5);
  EXPECT_FLOAT_EQ(ours[3 * 8], mid);
  EXPECT_FLOAT_EQ(ours[3 * 8 + 2], 0.9f);
  auto wrong = ClipFromProto(NumberedFrame(c.layout, c.joints + 1), "source", {});
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("source.joints"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, WireLayoutTest,
    ::testing::Values(WireLayoutCase{v1::JOINT_LAYOUT_TRANSMOMO15, 15, 2, 14, 8, -1},
                      WireLayoutCase{v1::JOINT_LAYOUT_BODY25, 25, 2, 14, 8, -1},
                      WireLayoutCase{v1::JOINT_LAYOUT_BODY25B, 25, 6, 15, 11, 12},
                      WireLayoutCase{v1::JOINT_LAYOUT_COCO18, 18, 2, 13, 8, 11},
                      WireLayoutCase{v1::JOINT_LAYOUT_COCO17, 17, 6, 15, 11, 12},
                      WireLayoutCase{v1::JOINT_LAYOUT_MEDIAPIPE33, 33, 12, 27, 23, 24}));

TEST(WireLayoutTest, UnknownLayoutNamesTheChoices) {
  auto clip = ClipFromProto(NumberedFrame(static_cast<v1::JointLayout>(42), 15), "source", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("JOINT_LAYOUT_MEDIAPIPE33"), std::string::npos)
      << clip.status();
}

TEST(TurntableTest, YawIndexing) {
  const std::vector<double> yaws = {0, 1, 2};
  EXPECT_EQ(TurntableYaw(yaws, 0, 6), 0);
  EXPECT_EQ(TurntableYaw(yaws, 1, 6), 0);
  EXPECT_EQ(TurntableYaw(yaws, 2, 6), 1);
  EXPECT_EQ(TurntableYaw(yaws, 5, 6), 2);
  EXPECT_EQ(TurntableYaw({}, 5, 6), 0);
}

class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto e = Engine::Load(testing::MakeTestModelFile(), {});
    ASSERT_TRUE(e.ok()) << e.status();
    engine_ = *std::move(e);
    auto clip = ClipFromProto(testing::MakeSequence(testing::Figure::kDancer, 45), "s", {});
    ASSERT_TRUE(clip.ok());
    auto p = engine_->Prepare(*clip, {Cleaning::Mode::kOff, 0});
    ASSERT_TRUE(p.ok());
    clip_ = *p;
  }
  std::unique_ptr<Engine> engine_;
  PreparedClip clip_;
};

TEST_F(EngineTest, PerFrameProjectionMatchesDecodeAtYaw) {
  auto codes = engine_->Encode(clip_.rows(), CodeSet::kMotionAndStructure, CallContext());
  ASSERT_TRUE(codes.ok());
  auto flat = engine_->Decode(*codes, 0, CallContext());
  ASSERT_TRUE(flat.ok());
  for (double yaw : {0.7, -2.0}) {
    auto turned = engine_->Decode(*codes, yaw, CallContext());
    ASSERT_TRUE(turned.ok());
    const auto mine = ProjectAtYaws(flat->joints3d, flat->frames, codes->placement.start_x,
                                    std::vector<double>(flat->frames, yaw));
    ASSERT_EQ(mine.size(), turned->joints2d.size());
    for (size_t i = 0; i < mine.size(); ++i) {
      ASSERT_NEAR(mine[i], turned->joints2d[i], 1e-2) << "yaw " << yaw << " at " << i;
    }
  }
}

// A 15 fps source is retargeted at the network's 30 fps (model/network_rate.h): the result
// has the source's frames, and they are the even frames of the same motion given at 30 fps
// (its midpoints in between), for both methods.
TEST_F(EngineTest, SlowSourceRunsAtTheNetworksRateAndComesBackWhole) {
  auto target = engine_->Encode(clip_.rows(), CodeSet::kProfile, CallContext());
  ASSERT_TRUE(target.ok()) << target.status();
  PreparedClip slow = clip_;
  slow.pose.fps = 15;
  PreparedClip at30 = clip_;
  at30.pose.fps = 30;
  at30.pose.frames = 2 * clip_.frames() - 1;
  at30.xy.assign(at30.frames() * 30, 0.f);
  for (int64_t f = 0; f < at30.frames(); ++f) {
    for (int i = 0; i < 30; ++i) {
      const float a = clip_.xy[(f / 2) * 30 + i];
      at30.xy[f * 30 + i] = f % 2 == 0 ? a : 0.5f * (a + clip_.xy[(f / 2 + 1) * 30 + i]);
    }
  }
  for (bool lifted : {false, true}) {
    SCOPED_TRACE(lifted ? "lifted limbs" : "decoder");
    auto run = [&](const PreparedClip& source) {
      RetargetSpec spec;
      spec.source = source.rows();
      spec.target_codes = &*target;
      spec.method = lifted ? RetargetMethod::kLiftedLimbs : RetargetMethod::kDecoder;
      spec.view = lifted ? ViewMode::kSource : ViewMode::kTarget;
      auto r = engine_->Retarget(spec, CallContext());
      return r.ok() ? absl::StatusOr<Decoded>(r->decoded) : r.status();
    };
    auto a = run(slow);
    auto b = run(at30);
    ASSERT_TRUE(a.ok()) << a.status();
    ASSERT_TRUE(b.ok()) << b.status();
    ASSERT_EQ(a->frames, clip_.frames());
    ASSERT_EQ(b->frames, at30.frames());
    for (int64_t f = 0; f < a->frames; ++f) {
      for (int i = 0; i < 30; ++i) {
        ASSERT_NEAR(a->joints2d[f * 30 + i], b->joints2d[2 * f * 30 + i], 1e-3)
            << "frame " << f << " value " << i;
      }
      for (int i = 0; i < 45; ++i) {
        ASSERT_NEAR(a->joints3d[f * 45 + i], b->joints3d[2 * f * 45 + i], 1e-3)
            << "frame " << f << " value " << i;
      }
    }
  }
}

TEST_F(EngineTest, DeadlineCheckedBeforeInference) {
  auto codes = engine_->Encode(clip_.rows(), CodeSet::kMotionAndStructure,
                               CallContext{absl::Now() - absl::Seconds(1), {}, nullptr});
  EXPECT_EQ(codes.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_NE(codes.status().message().find("before inference"), std::string::npos);
}

TEST_F(EngineTest, AProfilesCodesHaveTheirGeometryButNoMotion) {
  auto codes = engine_->Encode(clip_.rows(), CodeSet::kProfile, CallContext());
  ASSERT_TRUE(codes.ok());
  EXPECT_TRUE(codes->motion.values.empty());
  EXPECT_EQ(codes->body.size(), 256u);
  EXPECT_EQ(codes->view.size(), 8u);
  EXPECT_EQ(codes->limb_lengths.size(), 8u);
  EXPECT_EQ(LiftGeometryProblem(codes->lift), "");
  EXPECT_FALSE(codes->lift.empty());
}

// A spec the model cannot run is refused before any model call, with the reason.
TEST_F(EngineTest, ASpecWithoutWhatItsMethodNeedsIsRefusedBeforeInference) {
  auto codes = engine_->Encode(clip_.rows(), CodeSet::kMotionAndStructure, CallContext());
  ASSERT_TRUE(codes.ok());
  int calls = 0;
  engine_->SetInferenceObserver([&](absl::string_view, absl::Duration) { ++calls; });
  RetargetSpec spec;
  spec.source = clip_.rows();
  spec.target_codes = &*codes;  // no limb lengths, no lift
  for (RetargetMethod method : {RetargetMethod::kLiftedLimbs, RetargetMethod::kLifted3d}) {
    spec.method = method;
    spec.view = method == RetargetMethod::kLiftedLimbs ? ViewMode::kSource : ViewMode::kTarget;
    auto r = engine_->Retarget(spec, CallContext());
    EXPECT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition) << r.status();
    EXPECT_NE(r.status().message().find("needs the target's"), std::string::npos) << r.status();
  }
  spec.method = RetargetMethod::kDecoder;
  spec.target_pose = clip_.rows();  // and target codes: two targets
  EXPECT_EQ(engine_->Retarget(spec, CallContext()).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(calls, 0);
  engine_->SetInferenceObserver({});
}

// Codes far outside anything the conversion layer lets through: the engine itself must not
// report the model's NaN / infinite output as a result.
TEST_F(EngineTest, NonFiniteModelOutputIsInternal) {
  auto codes = engine_->Encode(clip_.rows(), CodeSet::kMotionAndStructure, CallContext());
  ASSERT_TRUE(codes.ok());
  for (float& v : codes->body) v = 3e38f;
  auto decoded = engine_->Decode(*codes, 0, CallContext());
  ASSERT_EQ(decoded.status().code(), absl::StatusCode::kInternal) << decoded.status();
  EXPECT_NE(decoded.status().message().find("the model produced non-finite values"),
            std::string::npos);
  EXPECT_TRUE(IsClientVisible(decoded.status()));
  EXPECT_EQ(ToGrpcStatus(decoded.status()).error_message(), decoded.status().message());
}

TEST_F(EngineTest, CancelledBeforeInference) {
  auto codes = engine_->Encode(clip_.rows(), CodeSet::kMotionAndStructure,
                               CallContext{absl::InfiniteFuture(), [] { return true; }, nullptr});
  EXPECT_EQ(codes.status().code(), absl::StatusCode::kCancelled) << codes.status();
}

TEST(SlotPoolTest, WaitEndsAtTheDeadlineOrOnCancellation) {
  SlotPool pool(1);
  ASSERT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());
  const absl::Time start = absl::Now();
  auto s = pool.Acquire(absl::Now() + absl::Milliseconds(100));
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_GE(absl::Now() - start, absl::Milliseconds(90));

  std::atomic<bool> cancelled{false};
  std::thread canceller([&] {
    absl::SleepFor(absl::Milliseconds(100));
    cancelled = true;
  });
  const absl::Time wait_start = absl::Now();
  s = pool.Acquire(absl::InfiniteFuture(), [&] { return cancelled.load(); });
  canceller.join();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_LT(absl::Now() - wait_start, absl::Seconds(2));  // promptly, not at "no deadline"
  pool.Release();
  EXPECT_TRUE(pool.Acquire(absl::Now() + absl::Milliseconds(100)).ok());
}

TEST(SlotPoolTest, FullQueueIsRefusedAtOnce) {
  SlotPool pool(1, /*max_waiting=*/1);
  ASSERT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());  // the slot is taken
  std::atomic<bool> waiter_done{false};
  absl::Status waiter_status;
  std::thread waiter([&] {  // the one allowed waiter
    waiter_status = pool.Acquire(absl::Now() + absl::Seconds(10));
    waiter_done = true;
  });
  while (pool.waiting() < 1) absl::SleepFor(absl::Milliseconds(1));
  const absl::Time start = absl::Now();
  const absl::Status refused = pool.Acquire(absl::Now() + absl::Seconds(10));
  EXPECT_EQ(refused.code(), absl::StatusCode::kResourceExhausted) << refused;
  EXPECT_LT(absl::Now() - start, absl::Milliseconds(500));  // at once, not at the deadline
  EXPECT_NE(refused.message().find("--max_queued_calls"), std::string::npos);
  EXPECT_FALSE(waiter_done.load());
  pool.Release();  // the waiter gets the slot
  waiter.join();
  EXPECT_TRUE(waiter_status.ok()) << waiter_status;
  // A deadline that has already passed is refused before any waiting.
  pool.Release();
  EXPECT_EQ(pool.Acquire(absl::Now() - absl::Milliseconds(1)).code(),
            absl::StatusCode::kDeadlineExceeded);
  EXPECT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());
}

// A refusal says when to come back (retry_after.h): once the calls waiting ahead of it have had
// their slots. A call refused for its deadline could not be served by a retry either (it would
// meet as long a queue with less time left); one refused by a full queue with time to spare
// could. Before any measurement there is no estimate.
TEST(SlotPoolTest, ARefusalSaysWhenToComeBack) {
  SlotPool pool(1, /*max_waiting=*/1);
  ASSERT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());  // the slot is taken
  std::thread waiter([&] { (void)pool.Acquire(absl::Now() + absl::Seconds(30)); });
  while (pool.waiting() < 1) absl::SleepFor(absl::Milliseconds(1));
  const absl::Status unmeasured = pool.Acquire(absl::Now() + absl::Seconds(10));
  EXPECT_EQ(unmeasured.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_FALSE(RetryAfterOf(unmeasured).has_value());
  pool.Release(absl::Milliseconds(100));  // the waiter takes the slot; the hold is measured
  waiter.join();
  for (int i = 0; i < 64; ++i) {  // the mean hold converges on 100 ms
    pool.Release(absl::Milliseconds(100));
    ASSERT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());
  }
  // Busy, nobody waiting: ~100 ms ahead of a new call, then its own ~100 ms.
  const absl::Status late = pool.Acquire(absl::Now() + absl::Milliseconds(250));
  ASSERT_EQ(late.code(), absl::StatusCode::kResourceExhausted) << late;
  std::optional<RetryAfter> after = RetryAfterOf(late);
  ASSERT_TRUE(after.has_value());
  EXPECT_GE(after->ms, 95);
  EXPECT_LE(after->ms, 101);
  EXPECT_FALSE(after->within_call);

  std::thread second([&] { (void)pool.Acquire(absl::Now() + absl::Seconds(30)); });
  while (pool.waiting() < 1) absl::SleepFor(absl::Milliseconds(1));
  // The queue is full (one waiter): ~200 ms ahead, so a retry then with 10 s left could be
  // served.
  const absl::Status full = pool.Acquire(absl::Now() + absl::Seconds(10));
  ASSERT_EQ(full.code(), absl::StatusCode::kResourceExhausted) << full;
  after = RetryAfterOf(full);
  ASSERT_TRUE(after.has_value());
  EXPECT_GE(after->ms, 190);
  EXPECT_LE(after->ms, 201);
  EXPECT_TRUE(after->within_call);
  pool.Release(absl::Milliseconds(100));
  second.join();
  pool.Release(absl::Milliseconds(100));
}

// Under overload one line per status code and interval reaches the log; the next one says how
// many it stands for.
TEST(LogThrottleTest, OneLinePerCodeAndIntervalWithTheCountHeldBack) {
  LogThrottle throttle(absl::Milliseconds(200));
  int64_t held_back = -1;
  EXPECT_TRUE(throttle.ShouldLog(absl::StatusCode::kResourceExhausted, &held_back));
  EXPECT_EQ(held_back, 0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_FALSE(throttle.ShouldLog(absl::StatusCode::kResourceExhausted, &held_back));
  }
  // Another code has its own allowance.
  EXPECT_TRUE(throttle.ShouldLog(absl::StatusCode::kDeadlineExceeded, &held_back));
  EXPECT_EQ(held_back, 0);
  absl::SleepFor(absl::Milliseconds(250));
  EXPECT_TRUE(throttle.ShouldLog(absl::StatusCode::kResourceExhausted, &held_back));
  EXPECT_EQ(held_back, 5);
  EXPECT_FALSE(throttle.ShouldLog(absl::StatusCode::kResourceExhausted, &held_back));
}

// Admission by deadline: once model calls are known to hold a slot for about 100 ms, a call
// whose deadline is shorter than the wait ahead of it plus its own run is refused at once, and
// a call with time to spare is admitted and waits; an admission made ahead counts once among
// the waiters, and gives its place back when dropped unused.
TEST(SlotPoolTest, AdmitsByDeadlineAndCountsAnAdmissionOnce) {
  SlotPool pool(1);
  for (int i = 0; i < 64; ++i) {  // the mean converges on 100 ms
    ASSERT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());
    pool.Release(absl::Milliseconds(100));
  }
  EXPECT_GT(pool.mean_hold(), absl::Milliseconds(95));
  EXPECT_LE(pool.mean_hold(), absl::Milliseconds(100));
  // A free slot admits any call that has time left, however short.
  ASSERT_TRUE(pool.Acquire(absl::Now() + absl::Milliseconds(5)).ok());  // the slot is taken

  // Busy: a wait of ~100 ms (the running call) and its own ~100 ms do not fit in 150 ms.
  const absl::Time start = absl::Now();
  const absl::Status late = pool.Acquire(absl::Now() + absl::Milliseconds(150));
  EXPECT_EQ(late.code(), absl::StatusCode::kResourceExhausted) << late;
  EXPECT_NE(late.message().find("within its deadline"), std::string::npos) << late;
  EXPECT_LT(absl::Now() - start, absl::Milliseconds(100));  // at once
  auto refused = pool.Admit(absl::Now() + absl::Milliseconds(150));
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(pool.waiting(), 0);

  // 10 s leaves time: admitted ahead, counted once from Admit through its wait.
  auto admitted = pool.Admit(absl::Now() + absl::Seconds(10));
  ASSERT_TRUE(admitted.ok()) << admitted.status();
  EXPECT_EQ(pool.waiting(), 1);
  // With one call waiting, a third needs ~300 ms: 250 ms is refused, 10 s admitted.
  EXPECT_EQ(pool.Admit(absl::Now() + absl::Milliseconds(250)).status().code(),
            absl::StatusCode::kResourceExhausted);
  {
    auto dropped = pool.Admit(absl::Now() + absl::Seconds(10));
    ASSERT_TRUE(dropped.ok());
    EXPECT_EQ(pool.waiting(), 2);
  }
  EXPECT_EQ(pool.waiting(), 1);  // the dropped admission gave its place back
  absl::Status waited;
  std::thread waiter(
      [&] { waited = pool.Acquire(absl::Now() + absl::Seconds(10), {}, admitted->get()); });
  absl::SleepFor(absl::Milliseconds(50));
  EXPECT_EQ(pool.waiting(), 1);  // still one: the admission waits in its own place
  pool.Release(absl::Milliseconds(100));
  waiter.join();
  EXPECT_TRUE(waited.ok()) << waited;
  EXPECT_EQ(pool.waiting(), 0);
  admitted->reset();  // used: dropping it changes nothing
  EXPECT_EQ(pool.waiting(), 0);
  EXPECT_EQ(pool.in_use(), 1);
  pool.Release(absl::Milliseconds(100));
}

TEST(StatusUtilTest, InternalDetailsStayOnTheServer) {
  const auto s = ToGrpcStatus(
      absl::InternalError("profile store /srv/secret/p.db: get: database disk image is malformed"));
  EXPECT_EQ(s.error_code(), grpc::INTERNAL);
  EXPECT_EQ(s.error_message().find("/srv"), std::string::npos) << s.error_message();
  EXPECT_EQ(s.error_message(), kInternalErrorMessage);
  EXPECT_EQ(ToGrpcStatus(absl::UnknownError("c10::Error at foo.cpp:12")).error_message(),
            kInternalErrorMessage);
  // Other codes keep their messages; a client-visible INTERNAL keeps its own.
  EXPECT_EQ(ToGrpcStatus(absl::InvalidArgumentError("x: bad")).error_message(), "x: bad");
  EXPECT_EQ(ToGrpcStatus(ClientVisible(absl::InternalError("m: non-finite"))).error_message(),
            "m: non-finite");
}

}  // namespace
}  // namespace transmomo::server
