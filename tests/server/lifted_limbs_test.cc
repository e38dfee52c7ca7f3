// RETARGET_METHOD_LIFTED_LIMBS through the service (random-weights model): onto itself (inline
// and as an actor) it gives back the source's own cleaned keypoints, onto a body with longer
// 3D limbs it lengthens exactly those limbs, the decoder method still works onto the same
// actors, RenderView honours the method, and an actor stored before limb lengths existed loads
// (decoder retargets work) but is FAILED_PRECONDITION for the lifted method. The validation
// rules of the method are rows of validation_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "model/skeleton.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

using Fig = Figure;
using Stub = v1::Retargeter::Stub;

// What the server's default cleaning (the robust front end) makes of a MakeSequence clip.
// [frames, 15, 2].
std::vector<float> Cleaned(const v1::KeypointSequence& seq) {
  return transmomo::testing::DefaultCleaned({seq.data().begin(), seq.data().end()}, seq.frames());
}

std::vector<float> Xy(const v1::KeypointSequence& seq) {  // the x, y of every point
  std::vector<float> xy;
  for (int i = 0; i < seq.data_size(); i += 3) {
    xy.push_back(seq.data(i));
    xy.push_back(seq.data(i + 1));
  }
  return xy;
}

float MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

float LimbLength(const std::vector<float>& xy, int frame, const Limb& limb) {
  const float* p = &xy[frame * 15 * 2];
  return std::hypot(p[2 * limb.child] - p[2 * limb.parent],
                    p[2 * limb.child + 1] - p[2 * limb.parent + 1]);
}

class LiftedLimbsTest : public FreshServerTest {
 protected:
  grpc::Status CreateActor(const std::string& id, const v1::KeypointSequence& seq,
                           v1::CreateActorResponse* out = nullptr) {
    return transmomo::testing::CreateActor(stub_.get(), id, seq, /*overwrite=*/false, out);
  }
  grpc::Status Retarget(const v1::RetargetRequest& req, v1::RetargetResponse* resp) {
    return Call(stub_.get(), &Stub::Retarget, req, resp);
  }
  // `req` is refused with FAILED_PRECONDITION and exactly `message`.
  void ExpectRefused(const v1::RetargetRequest& req, const std::string& message) {
    v1::RetargetResponse resp;
    const grpc::Status s = Retarget(req, &resp);
    EXPECT_EQ(s.error_code(), grpc::FAILED_PRECONDITION) << s.error_message();
    EXPECT_EQ(s.error_message(), message);
  }
  static v1::RetargetRequest Lifted(const v1::KeypointSequence& source) {
    v1::RetargetRequest req;
    *req.mutable_source() = source;
    req.set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
    return req;
  }
  // The target of `req`: `clip` inline, or else the actor `actor_id` (made of it).
  static void SetTarget(bool inline_target, const v1::KeypointSequence& clip,
                        const std::string& actor_id, v1::RetargetRequest* req) {
    if (inline_target) {
      *req->mutable_target_sequence() = clip;
    } else {
      req->set_actor_id(actor_id);
    }
  }
  // Every message of a RenderView; its status.
  grpc::Status Render(const v1::RenderViewRequest& req, std::vector<v1::RenderViewResponse>* out) {
    return RenderAll(stub_.get(), req, out);
  }
};

TEST_F(LiftedLimbsTest, CreateActorStoresEightPositiveLimbLengths) {
  v1::CreateActorResponse created;
  ASSERT_TRUE(CreateActor("dancer", MakeSequence(Fig::kDancer, 40), &created).ok());
  ASSERT_EQ(created.profile().limb_lengths_size(), 8);
  for (float v : created.profile().limb_lengths()) {
    EXPECT_TRUE(std::isfinite(v) && v > 0) << v;
  }
  auto stored = server_->server().store().Get("dancer");
  ASSERT_TRUE(stored.ok()) << stored.status();
  EXPECT_EQ(stored->codes.limb_lengths, std::vector<float>(created.profile().limb_lengths().begin(),
                                                           created.profile().limb_lengths().end()));
  v1::GetActorRequest get;
  get.set_actor_id("dancer");
  v1::GetActorResponse got;
  ASSERT_TRUE(Call(stub_.get(), &Stub::GetActor, get, &got).ok());
  EXPECT_EQ(got.profile().limb_lengths_size(), 8);
  // The lift geometry shows too, as stored.
  ASSERT_TRUE(got.profile().has_lift());
  EXPECT_EQ(std::vector<float>(got.profile().lift().lengths().begin(),
                               got.profile().lift().lengths().end()),
            stored->codes.lift.lengths);
  EXPECT_EQ(std::vector<float>(got.profile().lift().depth_lengths().begin(),
                               got.profile().lift().depth_lengths().end()),
            stored->codes.lift.depth_lengths);
  EXPECT_EQ(got.profile().lift().facing(), stored->codes.lift.facing);
  EXPECT_EQ(got.profile().lift().lengths_size(), 8);
}

// Same body, same picture: every limb ratio is 1 and the hip path starts where it did, so the
// result is the source as the server cleaned it. The decoder's result is not (a random-weights
// network reconstructs nothing), so the method is really used.
TEST_F(LiftedLimbsTest, OntoItselfGivesTheSourceKeypointsBack) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kDancer, 40);
  const std::vector<float> want = Cleaned(clip);
  ASSERT_TRUE(CreateActor("self", clip).ok());
  for (const bool inline_target : {true, false}) {
    SCOPED_TRACE(inline_target ? "inline target" : "actor");
    v1::RetargetRequest req = Lifted(clip);
    SetTarget(inline_target, clip, "self", &req);
    v1::RetargetResponse resp;
    auto s = Retarget(req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.method(), v1::RETARGET_METHOD_LIFTED_LIMBS);
    ASSERT_EQ(resp.joints2d().frames(), 40);
    EXPECT_EQ(resp.joints2d().width(), 640);
    EXPECT_EQ(resp.joints2d().height(), 480);
    EXPECT_EQ(resp.joints2d().fps(), 30);
    EXPECT_EQ(resp.joints2d().layout(), v1::JOINT_LAYOUT_TRANSMOMO15);
    EXPECT_LT(MaxAbsDiff(Xy(resp.joints2d()), want), 1e-3f);
    ASSERT_EQ(resp.joints3d().frames(), 40);
    ASSERT_EQ(resp.joints3d().data_size(), 40 * 15 * 3);
    for (float v : resp.joints3d().data()) ASSERT_TRUE(std::isfinite(v));

    req.set_method(v1::RETARGET_METHOD_DECODER);
    v1::RetargetResponse decoded;
    s = Retarget(req, &decoded);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(decoded.method(), v1::RETARGET_METHOD_DECODER);
    EXPECT_GT(MaxAbsDiff(Xy(decoded.joints2d()), want), 1.f);
  }
  // An unset method is the lifted 3D retarget for the target's and the source's view, and the
  // decoder for a turn by yaw; the response says which.
  v1::RetargetRequest req = Lifted(clip);
  req.clear_method();
  req.set_actor_id("self");
  for (auto [view, method] : {std::pair{v1::VIEW_MODE_UNSPECIFIED, v1::RETARGET_METHOD_LIFTED_3D},
                              std::pair{v1::VIEW_MODE_TARGET, v1::RETARGET_METHOD_LIFTED_3D},
                              std::pair{v1::VIEW_MODE_SOURCE, v1::RETARGET_METHOD_LIFTED_3D},
                              std::pair{v1::VIEW_MODE_YAW, v1::RETARGET_METHOD_DECODER}}) {
    req.set_view(view);
    req.set_yaw(view == v1::VIEW_MODE_YAW ? 0.5 : 0.0);
    v1::RetargetResponse resp;
    auto s = Retarget(req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.method(), method) << v1::ViewMode_Name(view);
  }
}

// The lifted 3D retarget onto the same clip in the source's view: every length ratio is 1 and
// the hip path starts where it did, so the 2D is the cleaned source. In both views joints2d is
// the projection of joints3d (in the target's view the limbs are set to the estimated 3D
// lengths, so a frame whose 2D limb is longer than that estimate differs from the source).
TEST_F(LiftedLimbsTest, Lifted3dOntoItselfGivesTheSourceKeypointsBack) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kDancer, 40);
  ASSERT_TRUE(CreateActor("self", clip).ok());
  const std::vector<float> want = Cleaned(clip);
  for (auto view : {v1::VIEW_MODE_SOURCE, v1::VIEW_MODE_TARGET}) {
    std::vector<float> onto_actor;  // an inline target (one batched pass) gives the same
    for (bool inline_target : {false, true}) {
      SCOPED_TRACE(absl::StrCat(v1::ViewMode_Name(view), inline_target ? " inline" : " actor"));
      v1::RetargetRequest req;
      *req.mutable_source() = clip;
      req.set_method(v1::RETARGET_METHOD_LIFTED_3D);
      req.set_view(view);
      SetTarget(inline_target, clip, "self", &req);
      v1::RetargetResponse resp;
      auto s = Retarget(req, &resp);
      ASSERT_TRUE(s.ok()) << s.error_message();
      EXPECT_EQ(resp.method(), v1::RETARGET_METHOD_LIFTED_3D);
      const std::vector<float> got = Xy(resp.joints2d());
      if (view == v1::VIEW_MODE_SOURCE) {
        EXPECT_LT(MaxAbsDiff(got, want), 1e-2f);
      }
      if (inline_target) {
        EXPECT_LT(MaxAbsDiff(got, onto_actor), 1e-2f);
      } else {
        onto_actor = got;
      }
      ASSERT_EQ(resp.joints3d().data_size(), 40 * 15 * 3);
      for (int i = 0; i < 40 * 15; ++i) {
        ASSERT_NEAR(resp.joints3d().data(3 * i), got[2 * i], 1e-3f);
        ASSERT_NEAR(resp.joints3d().data(3 * i + 2), got[2 * i + 1], 1e-3f);
      }
    }
  }
}

// Longer target limbs in the stored lift geometry: in the source's view exactly those 2D limbs
// come out longer, by those factors; every other limb keeps the source's length.
TEST_F(LiftedLimbsTest, Lifted3dScalesTheLimbsByTheStoredLengthRatio) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kDancer, 40);
  ASSERT_TRUE(CreateActor("self", clip).ok());
  auto tall = server_->server().store().Get("self");
  ASSERT_TRUE(tall.ok()) << tall.status();
  ASSERT_EQ(tall->codes.lift.lengths.size(), 8u);
  tall->id = "long-armed";
  tall->codes.lift.lengths[2] *= 2.f;  // arms
  ASSERT_TRUE(server_->server().store().Put(*tall, false, nullptr).ok());
  v1::RetargetRequest req;
  *req.mutable_source() = clip;
  req.set_method(v1::RETARGET_METHOD_LIFTED_3D);
  req.set_view(v1::VIEW_MODE_SOURCE);
  req.set_actor_id("long-armed");
  v1::RetargetResponse resp;
  auto s = Retarget(req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const std::vector<float> source = Cleaned(clip), out = Xy(resp.joints2d());
  auto length = [](const std::vector<float>& xy, int t, const Limb& limb) {
    const float* f = &xy[t * 30];
    return std::hypot(f[2 * limb.child] - f[2 * limb.parent],
                      f[2 * limb.child + 1] - f[2 * limb.parent + 1]);
  };
  for (int t = 0; t < 40; t += 13) {
    for (const auto& limb : kLimbs) {
      const float want = length(source, t, limb) * (limb.group == 2 ? 2.f : 1.f);
      EXPECT_NEAR(length(out, t, limb), want, 1e-2f + 1e-3f * want) << "limb group " << limb.group;
    }
  }
}

// An actor stored without the lift geometry: the default falls back to the decoder (and says
// so), an explicit RETARGET_METHOD_LIFTED_3D is FAILED_PRECONDITION saying to create it again.
TEST_F(LiftedLimbsTest, ActorStoredBeforeTheLiftGeometryFallsBackOrNeedsCreatingAgain) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kWalker, 32);
  ASSERT_TRUE(CreateActor("veteran", clip).ok());
  auto old = server_->server().store().Get("veteran");
  ASSERT_TRUE(old.ok());
  old->codes.lift = {};
  old->keypoints.clear();  // nor the keypoints (model_upgrade_test.cc: with them it is made again)
  ASSERT_TRUE(server_->server().store().Put(*old, /*overwrite=*/true, nullptr).ok());
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Fig::kDancer, 32);
  req.set_actor_id("veteran");
  v1::RetargetResponse resp;
  ASSERT_TRUE(Retarget(req, &resp).ok());
  EXPECT_EQ(resp.method(), v1::RETARGET_METHOD_DECODER);
  req.set_method(v1::RETARGET_METHOD_LIFTED_3D);
  ExpectRefused(req,
                "actor_id: actor \"veteran\" was created by an older server without its lift "
                "geometry; create it again (CreateActor with overwrite) to retarget onto it with "
                "RETARGET_METHOD_LIFTED_3D");
}

// A target whose network-decoded upper arms are twice and thighs 1.5 times the source's (its
// stored limb lengths edited; a random-weights network would not decode a longer-limbed clip
// reliably longer), in the same picture: exactly those 2D limbs come out longer, by those
// factors, every other limb as long as the source's. The decoder retargets onto it too.
TEST_F(LiftedLimbsTest, LongerTargetLimbsGiveLongerLimbsAndTheDecoderStillWorks) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kDancer, 40);
  ASSERT_TRUE(CreateActor("self", clip).ok());
  auto tall = server_->server().store().Get("self");
  ASSERT_TRUE(tall.ok()) << tall.status();
  ASSERT_EQ(tall->codes.limb_lengths.size(), 8u);
  tall->id = "long-limbed";
  std::vector<float> factor(kNumLimbGroups, 1.f);
  factor[2] = 2.f;   // arms
  factor[6] = 1.5f;  // thighs
  for (int g = 0; g < kNumLimbGroups; ++g) tall->codes.limb_lengths[g] *= factor[g];
  ASSERT_TRUE(server_->server().store().Put(*tall, false, nullptr).ok());

  v1::RetargetRequest req = Lifted(clip);
  req.set_actor_id("long-limbed");
  v1::RetargetResponse resp;
  auto s = Retarget(req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const std::vector<float> source = Cleaned(clip), out = Xy(resp.joints2d());
  ASSERT_EQ(out.size(), source.size());
  double longer_sum = 0, source_sum = 0;
  for (int f = 0; f < 40; ++f) {
    for (const Limb& limb : kLimbs) {
      const float before = LimbLength(source, f, limb), after = LimbLength(out, f, limb);
      ASSERT_NEAR(after, factor[limb.group] * before, 1e-3f * before + 1e-3f)
          << "frame " << f << " limb " << limb.parent << "-" << limb.child;
      if (factor[limb.group] > 1) longer_sum += after, source_sum += before;
    }
  }
  EXPECT_GT(longer_sum, 1.4 * source_sum);
  // The mid-hip (the root) keeps its path: same picture, same start.
  for (int f = 0; f < 40; ++f) {
    for (int d = 0; d < 2; ++d) {
      EXPECT_NEAR(out[(f * 15 + kMidHip) * 2 + d], source[(f * 15 + kMidHip) * 2 + d], 1e-3f);
    }
  }

  req.set_method(v1::RETARGET_METHOD_DECODER);
  v1::RetargetResponse decoded;
  s = Retarget(req, &decoded);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(decoded.method(), v1::RETARGET_METHOD_DECODER);
  EXPECT_EQ(decoded.joints2d().frames(), 40);
  EXPECT_EQ(decoded.joints2d().data_size(), 40 * 15 * 3);
  for (float v : decoded.joints2d().data()) ASSERT_TRUE(std::isfinite(v));
}

// The source's picture differs from the target's: the result lives in the target's (its frame
// size, its first-frame hip), and the hip path is scaled by the ratio of the body heights.
TEST_F(LiftedLimbsTest, ResultIsPlacedInTheTargetsPicture) {
  const v1::KeypointSequence source = MakeSequence(Fig::kDancer, 32);
  v1::KeypointSequence target = MakeSequence(Fig::kWalker, 48);
  target.set_width(800);
  for (int i = 0; i < target.data_size(); i += 3) target.set_data(i, target.data(i) + 150.f);
  v1::CreateActorResponse created;
  ASSERT_TRUE(CreateActor("walker", target, &created).ok());
  v1::RetargetRequest req = Lifted(source);
  req.set_actor_id("walker");
  v1::RetargetResponse resp;
  auto s = Retarget(req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.joints2d().width(), 800);
  EXPECT_EQ(resp.joints2d().frames(), 32);
  const std::vector<float> out = Xy(resp.joints2d());
  EXPECT_NEAR(out[2 * kMidHip], created.profile().placement().start_x(), 1e-3f);
  EXPECT_NEAR(out[2 * kMidHip + 1], created.profile().placement().start_y(), 1e-3f);
}

// RenderView of a lifted retarget: without yaws it draws the lifted 2D, so a retarget of a
// clip onto itself looks exactly like the clip; with yaws it draws its joints3d at them.
TEST_F(LiftedLimbsTest, RenderViewHonoursTheMethod) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kDancer, 8);
  v1::RenderViewRequest plain;
  *plain.mutable_sequence() = clip;
  plain.set_width(128);
  plain.set_height(96);
  std::vector<v1::RenderViewResponse> want;
  ASSERT_TRUE(Render(plain, &want).ok());
  ASSERT_EQ(want.size(), 8u);
  EXPECT_EQ(want[0].method(), v1::RETARGET_METHOD_UNSPECIFIED);  // not a retarget

  v1::RenderViewRequest req = plain;
  *req.mutable_retarget() = Lifted(clip);
  *req.mutable_retarget()->mutable_target_sequence() = clip;
  std::vector<v1::RenderViewResponse> got;
  auto s = Render(req, &got);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(got.size(), 8u);
  for (size_t t = 0; t < got.size(); ++t) {
    EXPECT_EQ(got[t].method(), v1::RETARGET_METHOD_LIFTED_LIMBS);
    EXPECT_EQ(got[t].yaw(), 0);
    EXPECT_EQ(got[t].png(), want[t].png()) << "frame " << t;
  }

  req.add_yaws(0.5);
  req.add_yaws(-1);
  got.clear();
  s = Render(req, &got);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(got.size(), 8u);
  EXPECT_EQ(got[0].yaw(), 0.5);
  EXPECT_EQ(got[7].yaw(), -1);
  EXPECT_NE(got[0].png(), want[0].png());  // the 3D reconstruction turned, not the clip

  req.clear_yaws();
  req.mutable_retarget()->set_method(v1::RETARGET_METHOD_DECODER);
  got.clear();
  ASSERT_TRUE(Render(req, &got).ok());
  ASSERT_EQ(got.size(), 8u);
  EXPECT_EQ(got[0].method(), v1::RETARGET_METHOD_DECODER);
}

// A profile stored before limb lengths existed (what an older release's value reads back as):
// decoder retargets onto it work, and a lifted retarget is FAILED_PRECONDITION
// saying to create it again. Created again, the lifted retarget works.
TEST_F(LiftedLimbsTest, ActorStoredBeforeLimbLengthsNeedsCreatingAgain) {
  const v1::KeypointSequence clip = MakeSequence(Fig::kWalker, 32);
  ASSERT_TRUE(CreateActor("veteran", clip).ok());
  auto current = server_->server().store().Get("veteran");
  ASSERT_TRUE(current.ok());
  // What such a profile reads back as (legacy_json_profile.h): no limb lengths, and no
  // keypoints either, which came after them.
  server::ActorProfile older = *current;
  older.codes.limb_lengths.clear();
  older.keypoints.clear();
  ASSERT_TRUE(server_->server().store().Put(older, /*overwrite=*/true, nullptr).ok());

  v1::RetargetRequest req = Lifted(MakeSequence(Fig::kDancer, 32));
  req.set_actor_id("veteran");
  ExpectRefused(req,
                "actor_id: actor \"veteran\" was created by an older server without limb "
                "lengths; create it again (CreateActor with overwrite) to retarget onto it with "
                "RETARGET_METHOD_LIFTED_LIMBS");
  // The same through RenderView, with its field prefix.
  v1::RenderViewRequest render;
  *render.mutable_retarget() = req;
  render.set_width(64);
  render.set_height(48);
  std::vector<v1::RenderViewResponse> frames;
  grpc::Status s = Render(render, &frames);
  EXPECT_EQ(s.error_code(), grpc::FAILED_PRECONDITION) << s.error_message();
  EXPECT_EQ(s.error_message().rfind("retarget.actor_id: actor \"veteran\"", 0), 0u)
      << s.error_message();
  EXPECT_TRUE(frames.empty());

  req.set_method(v1::RETARGET_METHOD_DECODER);
  v1::RetargetResponse resp;
  EXPECT_TRUE(Retarget(req, &resp).ok());

  v1::CreateActorResponse created;
  ASSERT_TRUE(
      transmomo::testing::CreateActor(stub_.get(), "veteran", clip, /*overwrite=*/true, &created)
          .ok());
  EXPECT_EQ(created.profile().limb_lengths_size(), 8);
  req.set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
  s = Retarget(req, &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
