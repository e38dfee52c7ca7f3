// In-process tests of every RPC of transmomo.v1.Retargeter over loopback: the happy path and
// each error code, with a random-weights model made at test time.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/time/clock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "render/png.h"
#include "server/engine/slot_pool.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/sqlite_edit.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"
#include "tests/server/wait_for.h"

namespace transmomo::testing {
namespace {

using Fig = Figure;
using Stub = v1::Retargeter::Stub;

// One random-weights model for the fixtures below.
const std::string& Model() {
  static const std::string* model = new std::string(MakeTestModelFile());
  return *model;
}

// Runs rpc(ctx) with no client deadline (so that only the server's deadline can end it); a
// watchdog cancels it after 30 s so that a broken server cannot hang the test.
grpc::Status WithoutDeadline(const std::function<grpc::Status(grpc::ClientContext*)>& rpc) {
  grpc::ClientContext ctx;
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(mu);
    if (!cv.wait_for(lock, std::chrono::seconds(30), [&] { return done; })) ctx.TryCancel();
  });
  grpc::Status s = rpc(&ctx);
  {
    std::lock_guard<std::mutex> lock(mu);
    done = true;
  }
  cv.notify_all();
  watchdog.join();
  return s;
}

// Retarget of the 32-frame dancer onto the actor `actor_id` ("": no target at all).
grpc::Status RetargetDancerOnto(Stub* stub, const std::string& actor_id) {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Fig::kDancer, 32);
  if (!actor_id.empty()) req.set_actor_id(actor_id);  // an empty one would still pick the oneof
  return Call(stub, &Stub::Retarget, req);
}

class ServiceTest : public FreshServerTest {
 protected:
  grpc::Status CreateActor(const std::string& id, Fig fig, bool overwrite = false,
                           v1::CreateActorResponse* out = nullptr) {
    return transmomo::testing::CreateActor(stub_.get(), id, MakeSequence(fig, 48), overwrite, out);
  }
};

TEST_F(ServiceTest, HealthIsServingAfterWarmUp) {
  auto health = grpc::health::v1::Health::NewStub(server_->channel());
  for (const char* service : {"", "transmomo.v1.Retargeter"}) {
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(health->Check(&ctx, req, &resp).ok()) << service;
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING) << service;
  }
}

TEST_F(ServiceTest, EncodeGivesCodesOfTheDocumentedShapes) {
  v1::EncodeRequest req;
  *req.mutable_sequence() = MakeSequence(Fig::kWalker, 50);
  req.mutable_sequence()->set_data(3 * 7 + 2, 0.f);  // one missing point, filled
  v1::EncodeResponse resp;
  ASSERT_TRUE(Call(stub_.get(), &Stub::Encode, req, &resp).ok());
  EXPECT_EQ(resp.model_version(), "test-model-1");
  EXPECT_EQ(resp.filled_points(), 1);
  EXPECT_EQ(resp.codes().motion().frames(), 50);
  EXPECT_EQ(resp.codes().motion().length(), 7);  // 50 -> 56 padded -> 7 steps
  EXPECT_EQ(resp.codes().motion().values_size(), 7 * 128);
  EXPECT_EQ(resp.codes().body_size(), 256);
  EXPECT_EQ(resp.codes().view_size(), 8);
  EXPECT_GT(resp.codes().placement().scale(), 100);  // ~300 px figure
  EXPECT_EQ(resp.codes().width(), 640);
}

TEST_F(ServiceTest, EncodeAcceptsBody25AndCoco17) {
  for (auto seq : {MakeBody25Sequence(Fig::kDancer, 30), MakeCoco17Sequence(Fig::kDancer, 30)}) {
    v1::EncodeRequest req;
    *req.mutable_sequence() = seq;
    v1::EncodeResponse resp;
    auto s = Call(stub_.get(), &Stub::Encode, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.codes().motion().frames(), 30);
  }
}

TEST_F(ServiceTest, DecodeRoundTripsAndInterpolates) {
  v1::EncodeRequest ereq;
  *ereq.mutable_sequence() = MakeSequence(Fig::kWalker, 40);
  v1::EncodeResponse a, b;
  ASSERT_TRUE(Call(stub_.get(), &Stub::Encode, ereq, &a).ok());
  *ereq.mutable_sequence() = MakeSequence(Fig::kDancer, 40);
  ASSERT_TRUE(Call(stub_.get(), &Stub::Encode, ereq, &b).ok());
  v1::DecodeRequest req;
  *req.mutable_codes() = a.codes();
  *req.mutable_codes()->mutable_body() = b.codes().body();  // a mix: motion of a, body of b
  *req.mutable_blend_with() = b.codes();
  req.set_view_weight(0.5);
  req.set_yaw(0.3);
  v1::DecodeResponse resp;
  auto s = Call(stub_.get(), &Stub::Decode, req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.model_version(), "test-model-1");
  EXPECT_EQ(resp.joints2d().frames(), 40);
  EXPECT_EQ(resp.joints2d().joints(), 15);
  EXPECT_EQ(resp.joints2d().data_size(), 40 * 15 * 3);
  EXPECT_EQ(resp.joints2d().layout(), v1::JOINT_LAYOUT_TRANSMOMO15);
  EXPECT_EQ(resp.joints3d().data_size(), 40 * 15 * 3);
  for (float v : resp.joints2d().data()) ASSERT_TRUE(std::isfinite(v));
  // Mid-hip of the first frame sits at the placement's start.
  EXPECT_NEAR(resp.joints2d().data(8 * 3), a.codes().placement().start_x(), 1e-2);
  EXPECT_NEAR(resp.joints2d().data(8 * 3 + 1), a.codes().placement().start_y(), 1e-2);
}

TEST_F(ServiceTest, DecodeRejectsBadCodes) {
  auto s = Call(stub_.get(), &Stub::Decode, v1::DecodeRequest());
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("codes"), std::string::npos) << s.error_message();
}

TEST_F(ServiceTest, RetargetOntoActorAndInlineTarget) {
  ASSERT_TRUE(CreateActor("walker-1", Fig::kWalker).ok());
  for (int mode = 0; mode < 2; ++mode) {
    v1::RetargetRequest req;
    *req.mutable_source() = MakeSequence(Fig::kDancer, 37);
    if (mode == 0) {
      req.set_actor_id("walker-1");
    } else {
      *req.mutable_target_sequence() = MakeSequence(Fig::kWalker, 48);
      req.mutable_target_sequence()->set_width(800);
    }
    v1::RetargetResponse resp;
    auto s = Call(stub_.get(), &Stub::Retarget, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.model_version(), "test-model-1");
    EXPECT_EQ(resp.joints2d().frames(), 37);                    // the source's length
    EXPECT_EQ(resp.joints2d().width(), mode == 0 ? 640 : 800);  // the target's frame
    EXPECT_EQ(resp.joints2d().fps(), 30);
    EXPECT_EQ(resp.joints3d().frames(), 37);
  }
}

TEST_F(ServiceTest, RetargetViewModes) {
  ASSERT_TRUE(CreateActor("a", Fig::kWalker).ok());
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Fig::kDancer, 32);
  req.set_actor_id("a");
  std::vector<std::vector<float>> outs;
  for (auto view : {v1::VIEW_MODE_TARGET, v1::VIEW_MODE_SOURCE, v1::VIEW_MODE_YAW}) {
    req.set_view(view);
    req.set_yaw(view == v1::VIEW_MODE_YAW ? 1.0 : 0.0);
    v1::RetargetResponse resp;
    auto s = Call(stub_.get(), &Stub::Retarget, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    outs.emplace_back(resp.joints2d().data().begin(), resp.joints2d().data().end());
  }
  EXPECT_NE(outs[0], outs[1]);  // target view code vs source view code
  EXPECT_NE(outs[1], outs[2]);  // rotated
  // yaw without VIEW_MODE_YAW is refused.
  req.set_view(v1::VIEW_MODE_TARGET);
  req.set_yaw(0.5);
  auto s = Call(stub_.get(), &Stub::Retarget, req);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("yaw"), std::string::npos);
}

TEST_F(ServiceTest, RetargetUnknownActorIsNotFound) {
  auto s = RetargetDancerOnto(stub_.get(), "nobody");
  EXPECT_EQ(s.error_code(), grpc::NOT_FOUND);
  EXPECT_NE(s.error_message().find("actor_id"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("nobody"), std::string::npos) << s.error_message();
}

TEST_F(ServiceTest, RetargetWithoutTargetIsInvalid) {
  auto s = RetargetDancerOnto(stub_.get(), "");
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("target"), std::string::npos);
}

TEST_F(ServiceTest, ActorLifecycle) {
  v1::CreateActorResponse created;
  ASSERT_TRUE(CreateActor("walker.v2", Fig::kWalker, false, &created).ok());
  EXPECT_EQ(created.model_version(), "test-model-1");
  EXPECT_EQ(created.profile().model_version(), "test-model-1");
  EXPECT_EQ(created.profile().body_size(), 256);
  EXPECT_EQ(created.profile().view_size(), 8);
  EXPECT_FALSE(created.replaced());

  // Creating it again: ALREADY_EXISTS, unless overwrite.
  auto again = CreateActor("walker.v2", Fig::kDancer);
  EXPECT_EQ(again.error_code(), grpc::ALREADY_EXISTS);
  v1::CreateActorResponse replaced;
  ASSERT_TRUE(CreateActor("walker.v2", Fig::kDancer, true, &replaced).ok());
  EXPECT_TRUE(replaced.replaced());

  v1::GetActorRequest get;
  get.set_actor_id("walker.v2");
  v1::GetActorResponse got;
  ASSERT_TRUE(Call(stub_.get(), &Stub::GetActor, get, &got).ok());
  EXPECT_EQ(got.model_version(), "test-model-1");
  EXPECT_EQ(got.profile().body(0), replaced.profile().body(0));

  v1::DeleteActorRequest del;
  del.set_actor_id("walker.v2");
  v1::DeleteActorResponse deleted;
  ASSERT_TRUE(Call(stub_.get(), &Stub::DeleteActor, del, &deleted).ok());
  EXPECT_EQ(deleted.model_version(), "test-model-1");
  EXPECT_EQ(Call(stub_.get(), &Stub::DeleteActor, del, &deleted).error_code(), grpc::NOT_FOUND);
  auto s = Call(stub_.get(), &Stub::GetActor, get, &got);
  EXPECT_EQ(s.error_code(), grpc::NOT_FOUND);
  EXPECT_NE(s.error_message().find("actor_id"), std::string::npos);
}

TEST_F(ServiceTest, InvalidActorIdsAreRejected) {
  for (const std::string& id :
       std::vector<std::string>{"", ".hidden", "has space", "slash/no", std::string(129, 'a')}) {
    auto s = CreateActor(id, Fig::kWalker);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << id;
    EXPECT_EQ(s.error_message().rfind("actor_id", 0), 0u) << s.error_message();
  }
  EXPECT_TRUE(CreateActor(std::string(128, 'a'), Fig::kWalker).ok());
}

TEST_F(ServiceTest, ListActorsPages) {
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(CreateActor("actor-" + std::to_string(i), Fig::kWalker).ok());
  std::vector<std::string> ids;
  const std::vector<v1::ListActorsResponse> pages = ListActorPages(stub_.get(), 2);
  for (const auto& page : pages) {
    EXPECT_EQ(page.model_version(), "test-model-1");
    EXPECT_LE(page.actors_size(), 2);
    for (const auto& a : page.actors()) ids.push_back(a.actor_id());
  }
  EXPECT_EQ(pages.size(), 3u);
  EXPECT_EQ(ids, (std::vector<std::string>{"actor-0", "actor-1", "actor-2", "actor-3", "actor-4"}));

  for (int bad : {-1, 1001}) {
    v1::ListActorsRequest req;
    req.set_page_size(bad);
    auto s = Call(stub_.get(), &Stub::ListActors, req);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message().rfind("page_size", 0), 0u);
  }
  v1::ListActorsRequest req;
  req.set_page_token("garbage!");
  auto s = Call(stub_.get(), &Stub::ListActors, req);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message().rfind("page_token", 0), 0u);
}

TEST_F(ServiceTest, ProfileOfAnotherModelVersionIsRefused) {
  // A profile written by "old-model" into this server's store.
  ASSERT_TRUE(
      server_->server().store().Put(StoredProfile("old", "old-model"), false, nullptr).ok());
  auto s = RetargetDancerOnto(stub_.get(), "old");
  EXPECT_EQ(s.error_code(), grpc::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("re-create"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("old-model"), std::string::npos) << s.error_message();
}

TEST_F(ServiceTest, RenderViewStreamsPngFrames) {
  ASSERT_TRUE(CreateActor("a", Fig::kWalker).ok());
  v1::RenderViewRequest req;
  req.mutable_retarget()->set_actor_id("a");
  *req.mutable_retarget()->mutable_source() = MakeSequence(Fig::kDancer, 12);
  req.set_width(128);
  req.set_height(96);
  req.add_yaws(0);
  req.add_yaws(M_PI / 2);  // turntable: frames 0-5 at 0, 6-11 at pi/2
  std::vector<v1::RenderViewResponse> frames;
  auto s = RenderAll(stub_.get(), req, &frames);
  for (size_t n = 0; n < frames.size(); ++n) {
    const v1::RenderViewResponse& msg = frames[n];
    EXPECT_EQ(msg.frame_index(), static_cast<int>(n));
    EXPECT_EQ(msg.total_frames(), 12);
    EXPECT_EQ(msg.model_version(), "test-model-1");
    EXPECT_NEAR(msg.yaw(), n < 6 ? 0 : M_PI / 2, 1e-9);
    auto img = render::DecodePng(msg.png());
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->cols, 128);
    EXPECT_EQ(img->rows, 96);
    EXPECT_EQ(img->channels(), 3);
  }
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(frames.size(), 12u);
}

TEST_F(ServiceTest, RenderViewClassIndexOfASequence) {
  v1::RenderViewRequest req;
  *req.mutable_sequence() = MakeSequence(Fig::kWalker, 3);
  req.set_format(v1::LABEL_FORMAT_CLASS_INDEX);
  std::vector<v1::RenderViewResponse> frames;
  auto s = RenderAll(stub_.get(), req, &frames);
  for (const v1::RenderViewResponse& msg : frames) {
    auto img = render::DecodePng(msg.png());
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->channels(), 1);
    EXPECT_EQ(img->cols, 640);  // 0 = the frame size
    double lo, hi;
    cv::minMaxLoc(*img, &lo, &hi);
    EXPECT_EQ(lo, 0);
    EXPECT_EQ(hi, 14);
  }
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(frames.size(), 3u);
}

TEST_F(ServiceTest, RenderViewErrors) {
  struct Case {
    std::function<void(v1::RenderViewRequest*)> edit;
    grpc::StatusCode code;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](v1::RenderViewRequest* r) { r->clear_sequence(); }, grpc::INVALID_ARGUMENT, "input"},
      {[](v1::RenderViewRequest* r) { r->set_width(8); }, grpc::INVALID_ARGUMENT, "width"},
      {[](v1::RenderViewRequest* r) { r->set_height(5000); }, grpc::INVALID_ARGUMENT, "height"},
      {[](v1::RenderViewRequest* r) { r->add_yaws(NAN); }, grpc::INVALID_ARGUMENT, "yaws[0]"},
      {[](v1::RenderViewRequest* r) { r->set_format(static_cast<v1::LabelFormat>(7)); },
       grpc::INVALID_ARGUMENT, "format"},
      {[](v1::RenderViewRequest* r) {
         r->set_width(4096);
         r->set_height(4096);
       },
       grpc::INVALID_ARGUMENT, "width: 4096 x 4096"},
      {[](v1::RenderViewRequest* r) {
         for (int i = 0; i < 5; ++i) r->add_yaws(0);
       },
       grpc::INVALID_ARGUMENT, "yaws"},
      {[](v1::RenderViewRequest* r) {
         r->mutable_retarget()->set_actor_id("ghost");
         *r->mutable_retarget()->mutable_source() = MakeSequence(Fig::kDancer, 4);
       },
       grpc::NOT_FOUND, "retarget.actor_id"},
  };
  for (const auto& c : cases) {
    v1::RenderViewRequest req;
    *req.mutable_sequence() = MakeSequence(Fig::kWalker, 4);
    c.edit(&req);
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = ReadAll(stub_.get(), &ctx, req);
    EXPECT_EQ(s.error_code(), c.code) << c.field << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.field, 0), 0u) << s.error_message();
  }
}

// ---- Field errors of Encode, CreateActor and Decode -----------------------------------------

struct FieldCase {
  const char* name;
  std::function<void(v1::KeypointSequence*)> edit;
  const char* message_start;
};

std::vector<FieldCase> SequenceCases() {
  return {
      {"joints", [](auto* s) { s->set_joints(17); }, "sequence.joints"},
      {"layout", [](auto* s) { s->set_layout(v1::JOINT_LAYOUT_UNSPECIFIED); }, "sequence.layout"},
      {"NaN", [](auto* s) { s->set_data(4, std::nanf("")); }, "sequence.data: frame 0 joint 1 y"},
      {"zero frames",
       [](auto* s) {
         s->set_frames(0);
         s->clear_data();
       },
       "sequence.frames"},
      {"width", [](auto* s) { s->set_width(0); }, "sequence.width"},
      {"fps", [](auto* s) { s->set_fps(0); }, "sequence.fps"},
      {"huge x", [](auto* s) { s->set_data(3 * (15 + 2), 1e6f); },
       "sequence.data: frame 1 joint 2 x = 1e+06 is outside"},
  };
}

TEST_F(ServiceTest, EncodeAndCreateActorNameTheSequenceField) {
  for (const auto& c : SequenceCases()) {
    v1::EncodeRequest ereq;
    *ereq.mutable_sequence() = MakeSequence(Fig::kWalker, 32);
    c.edit(ereq.mutable_sequence());
    auto s = Call(stub_.get(), &Stub::Encode, ereq);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << c.name << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.message_start, 0), 0u)
        << c.name << ": " << s.error_message();

    v1::CreateActorRequest creq;
    creq.set_actor_id("x");
    *creq.mutable_sequence() = MakeSequence(Fig::kWalker, 32);
    c.edit(creq.mutable_sequence());
    s = Call(stub_.get(), &Stub::CreateActor, creq);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << c.name << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.message_start, 0), 0u)
        << c.name << ": " << s.error_message();
  }
  v1::CreateActorRequest req;
  req.set_actor_id("x");
  *req.mutable_sequence() = MakeSequence(Fig::kWalker, 32);
  req.set_smoothing_sigma(11);
  auto s = Call(stub_.get(), &Stub::CreateActor, req);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message().rfind("smoothing_sigma", 0), 0u) << s.error_message();
}

// A Decode of ZeroCodes().
v1::DecodeRequest ZeroDecode() {
  v1::DecodeRequest req;
  *req.mutable_codes() = ZeroCodes();
  return req;
}

TEST_F(ServiceTest, DecodeErrorsNameTheField) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* name;
    std::function<void(v1::DecodeRequest*)> edit;
    const char* message_start;
  };
  const std::vector<Case> cases = {
      {"motion NaN", [&](auto* r) { r->mutable_codes()->mutable_motion()->set_values(5, nan); },
       "codes.motion.values: value 5 is NaN"},
      {"motion count", [](auto* r) { r->mutable_codes()->mutable_motion()->add_values(0); },
       "codes.motion.values: expected 384 floats"},
      {"motion length", [](auto* r) { r->mutable_codes()->mutable_motion()->set_length(2); },
       "codes.motion.length"},
      {"motion frames", [](auto* r) { r->mutable_codes()->mutable_motion()->set_frames(0); },
       "codes.motion.frames"},
      {"body NaN", [&](auto* r) { r->mutable_codes()->set_body(0, nan); }, "codes.body: value 0"},
      {"body count", [](auto* r) { r->mutable_codes()->mutable_body()->RemoveLast(); },
       "codes.body: expected 256 floats"},
      {"body magnitude", [](auto* r) { r->mutable_codes()->set_body(3, 1e5f); },
       "codes.body: value 3 = 100000 is outside"},
      {"view infinite", [&](auto* r) { r->mutable_codes()->set_view(7, inf); },
       "codes.view: value 7 is infinite"},
      {"view count", [](auto* r) { r->mutable_codes()->add_view(0); },
       "codes.view: expected 8 floats"},
      {"scale zero", [](auto* r) { r->mutable_codes()->mutable_placement()->set_scale(0); },
       "codes.placement.scale"},
      {"scale negative", [](auto* r) { r->mutable_codes()->mutable_placement()->set_scale(-1); },
       "codes.placement.scale"},
      {"scale huge", [](auto* r) { r->mutable_codes()->mutable_placement()->set_scale(2e6f); },
       "codes.placement.scale"},
      {"start huge", [](auto* r) { r->mutable_codes()->mutable_placement()->set_start_x(1e7f); },
       "codes.placement.start_x"},
      {"frame", [](auto* r) { r->mutable_codes()->set_width(0); }, "codes.width"},
      {"yaw", [&](auto* r) { r->set_yaw(nan); }, "yaw"},
      {"weight > 1", [](auto* r) { r->set_motion_weight(1.5); }, "motion_weight: must be in"},
      {"weight < 0", [](auto* r) { r->set_body_weight(-0.1); }, "body_weight: must be in"},
      {"weight without its part", [](auto* r) { r->set_view_weight(0.5); },
       "view_weight: 0.5 given but blend_with.view is absent"},
      {"blend length",
       [](auto* r) {
         auto* m = r->mutable_blend_with()->mutable_motion();
         m->set_frames(32);
         m->set_length(4);
         m->mutable_values()->Resize(4 * 128, 0.f);
         r->set_motion_weight(0.5);
       },
       "blend_with.motion.length: must equal codes.motion.length (3), got 4"},
      {"blend body NaN",
       [&](auto* r) {
         r->mutable_blend_with()->mutable_body()->Resize(256, 0.f);
         r->mutable_blend_with()->set_body(1, nan);
         r->set_body_weight(0.5);
       },
       "blend_with.body: value 1 is NaN"},
  };
  {
    auto s = Call(stub_.get(), &Stub::Decode, ZeroDecode());
    ASSERT_TRUE(s.ok()) << "the base request: " << s.error_message();
  }
  for (const auto& c : cases) {
    v1::DecodeRequest req = ZeroDecode();
    c.edit(&req);
    auto s = Call(stub_.get(), &Stub::Decode, req);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << c.name << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.message_start, 0), 0u)
        << c.name << ": " << s.error_message();
  }
}

// ---- Deadlines and cancellation, proven on the server side ----------------------------------

// One inference slot, held by the test (standing in for a long call), and a 500 ms deadline
// for calls that set none.
class SlotWaitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto options = TestServerOptions(Model());
    options.engine.slots = 1;
    options.limits.max_deadline_ms = 500;
    options.limits.max_concurrent_renders = 1;
    server_ = std::make_unique<TestServer>(options);
    stub_ = server_->stub();
    lease_ = server_->server().engine().HoldSlotForTesting();
  }
  const server::ServiceCounters& counters() { return server_->server().service().counters(); }
  static v1::EncodeRequest Encode() {
    v1::EncodeRequest req;
    *req.mutable_sequence() = MakeSequence(Fig::kWalker, 32);
    return req;
  }
  static v1::RenderViewRequest RetargetRender() {
    v1::RenderViewRequest req;
    *req.mutable_retarget()->mutable_source() = MakeSequence(Fig::kDancer, 16);
    *req.mutable_retarget()->mutable_target_sequence() = MakeSequence(Fig::kWalker, 16);
    req.set_width(64);
    req.set_height(64);
    return req;
  }

  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
  std::unique_ptr<server::SlotLease> lease_;
};

// Admission control, with one inference slot held by the test (standing in for a long call)
// and Encode calls of a 32-frame walk.
class AdmissionTest : public ::testing::Test {
 protected:
  void Start(int max_queued_calls) {
    auto options = TestServerOptions(Model());
    options.engine.slots = 1;
    options.engine.max_queued_calls = max_queued_calls;
    server_ = std::make_unique<TestServer>(options);
    stub_ = server_->stub();
    lease_ = server_->server().engine().HoldSlotForTesting();
    *request_.mutable_sequence() = MakeSequence(Fig::kWalker, 32);
  }
  grpc::Status Encode(double deadline_seconds = 30) {
    return Call(stub_.get(), &Stub::Encode, request_, nullptr, deadline_seconds);
  }
  // An Encode call on its own thread; its status lands in *status.
  std::thread EncodeInBackground(grpc::Status* status) {
    return std::thread([this, status] { *status = Encode(); });
  }
  // Waits until `n` calls wait for the held slot.
  bool SlotWaitersReach(int n) {
    return WaitFor([&] { return server_->server().engine().slot_usage().waiting == n; },
                   absl::Seconds(10));
  }
  const server::ServiceCounters& counters() { return server_->server().service().counters(); }

  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
  std::unique_ptr<server::SlotLease> lease_;
  v1::EncodeRequest request_;
};

// With the slot busy and no room to wait (--max_queued_calls 0 waiters), a call is refused at
// once instead of waiting for its deadline.
TEST_F(AdmissionTest, FullQueueAnswersResourceExhaustedAtOnce) {
  Start(/*max_queued_calls=*/0);
  const absl::Time start = absl::Now();
  const grpc::Status s = Encode();
  EXPECT_EQ(s.error_code(), grpc::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("--max_queued_calls"), std::string::npos) << s.error_message();
  EXPECT_LT(absl::Now() - start, absl::Seconds(5));  // not the 30 s deadline
  lease_.reset();                                    // the slot frees: the same call goes through
  EXPECT_TRUE(Encode().ok());
}

// A refusal tells the client when to come back: the transmomo-retry-after-ms trailer, and gRPC's
// retry pushback with the same time, since with 30 s left a retry then could be served.
TEST_F(AdmissionTest, ARefusalSaysWhenToComeBack) {
  Start(/*max_queued_calls=*/0);
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 30);
  v1::EncodeResponse resp;
  const grpc::Status s = stub_->Encode(&ctx, request_, &resp);
  ASSERT_EQ(s.error_code(), grpc::RESOURCE_EXHAUSTED) << s.error_message();
  const auto& trailers = ctx.GetServerTrailingMetadata();
  const auto after = trailers.find("transmomo-retry-after-ms");
  const auto pushback = trailers.find("grpc-retry-pushback-ms");
  ASSERT_NE(after, trailers.end());
  ASSERT_NE(pushback, trailers.end());
  const std::string ms(after->second.data(), after->second.size());
  EXPECT_GE(std::stoi(ms), 20);  // at least kMinRetryAfter
  EXPECT_EQ(std::string(pushback->second.data(), pushback->second.size()), ms);
}

// One bound over both queues: call A runs and waits for the slot, B is admitted and waits for a
// worker (server/api/call_executor.h), and with --max_queued_calls 2 (A and B wait) C is
// refused at once. Both A and B go through once the slot frees.
TEST_F(AdmissionTest, ModelCallsBeyondTheWorkerQueueAreRefusedAtOnce) {
  Start(/*max_queued_calls=*/2);
  grpc::Status a, b;
  std::thread call_a = EncodeInBackground(&a);
  ASSERT_TRUE(SlotWaitersReach(1));
  std::thread call_b = EncodeInBackground(&b);
  ASSERT_TRUE(
      WaitFor([&] { return server_->server().service().calls_queued() == 1; }, absl::Seconds(10)));
  const absl::Time start = absl::Now();
  const grpc::Status c = Encode();
  EXPECT_EQ(c.error_code(), grpc::RESOURCE_EXHAUSTED) << c.error_message();
  EXPECT_NE(c.error_message().find("--max_queued_calls"), std::string::npos) << c.error_message();
  EXPECT_LT(absl::Now() - start, absl::Seconds(5));
  lease_.reset();
  call_a.join();
  call_b.join();
  EXPECT_TRUE(a.ok()) << a.error_message();
  EXPECT_TRUE(b.ok()) << b.error_message();
}

// A call that waited in the workers' queue past its deadline ends as DEADLINE_EXCEEDED on the
// server too (counted), once a worker reaches it.
TEST_F(AdmissionTest, AQueuedCallPastItsDeadlineEndsAsDeadlineExceeded) {
  Start(/*max_queued_calls=*/4);
  grpc::Status a;
  std::thread call_a = EncodeInBackground(&a);
  ASSERT_TRUE(SlotWaitersReach(1));
  const int64_t before = counters().calls_past_deadline.load();
  EXPECT_EQ(Encode(/*deadline_seconds=*/0.3).error_code(), grpc::DEADLINE_EXCEEDED);
  absl::SleepFor(absl::Milliseconds(400));
  lease_.reset();  // A runs; then the queued call starts, sees its deadline gone
  call_a.join();
  EXPECT_TRUE(a.ok()) << a.error_message();
  EXPECT_TRUE(
      WaitFor([&] { return counters().calls_past_deadline.load() > before; }, absl::Seconds(5)));
}

TEST_F(SlotWaitTest, ServerDeadlineEndsTheWaitForASlot) {
  // No client deadline: only the server's own (--max_deadline_ms) can end the call, so the
  // status and its message come from the server.
  v1::EncodeResponse resp;
  const absl::Time start = absl::Now();
  auto s = WithoutDeadline(
      [&](grpc::ClientContext* ctx) { return stub_->Encode(ctx, Encode(), &resp); });
  EXPECT_EQ(s.error_code(), grpc::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_NE(s.error_message().find("deadline passed while waiting for an inference slot"),
            std::string::npos)
      << s.error_message();
  EXPECT_GE(absl::Now() - start, absl::Milliseconds(450));
  EXPECT_LT(absl::Now() - start, absl::Seconds(10));
}

TEST_F(SlotWaitTest, ClientDeadlineEndsTheServersWait) {
  const int64_t before = counters().calls_past_deadline.load();
  auto s = Call(stub_.get(), &Stub::Encode, Encode(), nullptr, 0.3);
  EXPECT_EQ(s.error_code(), grpc::DEADLINE_EXCEEDED);
  // The handler itself gave up at the deadline (the slot is still held, so it did not run).
  EXPECT_TRUE(
      WaitFor([&] { return counters().calls_past_deadline.load() > before; }, absl::Seconds(2)));
}

TEST_F(SlotWaitTest, CancelledCallStopsWaitingPromptly) {
  const int64_t before = counters().calls_cancelled.load();
  v1::EncodeResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 60);
  grpc::Status s;
  std::thread call([&] { s = stub_->Encode(&ctx, Encode(), &resp); });
  absl::SleepFor(absl::Milliseconds(200));  // it is waiting for the slot by now
  const absl::Time cancelled = absl::Now();
  ctx.TryCancel();
  call.join();
  EXPECT_EQ(s.error_code(), grpc::CANCELLED);
  // The server's handler returned CANCELLED well before any deadline (the slot is still held).
  EXPECT_TRUE(
      WaitFor([&] { return counters().calls_cancelled.load() > before; }, absl::Seconds(2)));
  EXPECT_LT(absl::Now() - cancelled, absl::Seconds(2));
}

TEST_F(SlotWaitTest, RenderViewIsValidatedBeforeInference) {
  // The slot is held: a request that reached the model would wait and time out instead.
  for (auto [edit, field] :
       std::vector<std::pair<std::function<void(v1::RenderViewRequest*)>, std::string>>{
           {[](auto* r) { r->set_width(8); }, "width"},
           {[](auto* r) { r->set_height(5000); }, "height"},
           {[](auto* r) {
              for (int i = 0; i < 17; ++i) r->add_yaws(0.1 * i);
            },
            "yaws"},
           {[](auto* r) {
              r->set_width(0);
              r->mutable_retarget()->mutable_target_sequence()->set_width(5000);
            },
            "width: 0 means the frame size"},
       }) {
    v1::RenderViewRequest req = RetargetRender();
    edit(&req);
    grpc::ClientContext ctx;
    SetDeadline(&ctx, 5);
    auto s = ReadAll(stub_.get(), &ctx, req);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << field << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(field, 0), 0u) << s.error_message();
  }
}

TEST_F(SlotWaitTest, RendersOverTheLimitAreRefused) {
  // Render A takes the only render slot, then waits for the (held) inference slot.
  grpc::ClientContext a_ctx;
  SetDeadline(&a_ctx, 60);
  grpc::Status a_status;
  int a_frames = 0;
  std::thread a([&] { a_status = ReadAll(stub_.get(), &a_ctx, RetargetRender(), &a_frames); });
  // Only once A holds the render slot may B try (else B could take it first).
  ASSERT_TRUE(WaitFor([&] { return counters().renders_admitted.load() == 1; }, absl::Seconds(10)))
      << (a_ctx.TryCancel(), lease_.reset(), a.join(), a_status.error_message());
  v1::RenderViewRequest small;  // needs no model
  *small.mutable_sequence() = MakeSequence(Fig::kWalker, 3);
  grpc::Status b;
  const bool refused = WaitFor(
      [&] {
        grpc::ClientContext ctx;
        SetDeadline(&ctx, 5);
        b = ReadAll(stub_.get(), &ctx, small);
        return b.error_code() == grpc::RESOURCE_EXHAUSTED;
      },
      absl::Seconds(10));
  if (!refused) {  // never leave thread `a` running: cancel it, then report both statuses
    a_ctx.TryCancel();
    lease_.reset();
    a.join();
    FAIL() << "B was never refused; last B: " << b.error_message()
           << "; A: " << a_status.error_code() << " " << a_status.error_message();
  }
  EXPECT_NE(b.error_message().find("--max_concurrent_renders"), std::string::npos)
      << b.error_message();
  lease_.reset();  // A runs and finishes; its render slot frees up
  a.join();
  EXPECT_TRUE(a_status.ok()) << a_status.error_message();
  EXPECT_EQ(a_frames, 16);
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 10);
  EXPECT_TRUE(ReadAll(stub_.get(), &ctx, small).ok());
}

// ---- A damaged store -------------------------------------------------------------------------

TEST(DamagedStoreTest, CorruptProfileIsDataLossNamingTheActor) {
  auto options = TestServerOptions(Model());
  const std::string db_path = MakeTempDir("damaged") + "/p.db";
  options.store = "sqlite:" + db_path;
  options.profile_cache = 0;  // every read goes to the database
  TestServer server(options);
  auto stub = server.stub();
  ASSERT_TRUE(CreateActor(stub.get(), "broken", MakeSequence(Fig::kWalker, 32)).ok());
  ASSERT_TRUE(testing::ExecSql(
                  db_path, "UPDATE stored_profiles SET profile = zeroblob(40) WHERE id = 'broken'")
                  .ok());

  auto s = RetargetDancerOnto(stub.get(), "broken");
  EXPECT_EQ(s.error_code(), grpc::DATA_LOSS) << s.error_message();
  EXPECT_EQ(s.error_message().rfind("actor_id", 0), 0u) << s.error_message();
  EXPECT_NE(s.error_message().find("\"broken\""), std::string::npos) << s.error_message();
  EXPECT_EQ(s.error_message().find(db_path), std::string::npos) << s.error_message();

  v1::GetActorRequest get;
  get.set_actor_id("broken");
  EXPECT_EQ(Call(stub.get(), &Stub::GetActor, get).error_code(), grpc::DATA_LOSS);
}

// ---- Health during start-up ------------------------------------------------------------------

// Records when the server logs the end of its warm-up.
class WarmUpWatch : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::atomic<int64_t> done_unix_ns{0};

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    const std::string text(msg.payload.data(), msg.payload.size());
    if (text.find("warm-up done") != std::string::npos) {
      done_unix_ns = absl::ToUnixNanos(absl::Now());
    }
  }
  void flush_() override {}
};

int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    close(fd);
    return 0;
  }
  close(fd);
  return ntohs(addr.sin_port);
}

TEST(StartUpTest, HealthAnswersOnlyAfterWarmUp) {
  auto options = TestServerOptions(Model());
  const int port = FreePort();
  ASSERT_GT(port, 0);
  options.listen = "127.0.0.1:" + std::to_string(port);
  options.warmup_iterations = 3;
  auto watch = std::make_shared<WarmUpWatch>();
  auto logger = spdlog::default_logger();
  const auto level = logger->level();
  std::vector<spdlog::level::level_enum> sink_levels;
  for (auto& sink : logger->sinks()) {
    sink_levels.push_back(sink->level());
    sink->set_level(std::max(sink->level(), level));  // keep the console as quiet as before
  }
  logger->sinks().push_back(watch);
  logger->set_level(spdlog::level::info);

  std::unique_ptr<TestServer> server;
  std::thread start([&] { server = std::make_unique<TestServer>(options); });
  int64_t first_answer_ns = 0;
  std::vector<grpc::health::v1::HealthCheckResponse::ServingStatus> first;
  const absl::Time give_up = absl::Now() + absl::Seconds(120);
  while (first.size() < 2 && absl::Now() < give_up) {
    first.clear();
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // no shared reconnect back-off
    auto health = grpc::health::v1::Health::NewStub(
        grpc::CreateCustomChannel(options.listen, grpc::InsecureChannelCredentials(), args));
    for (const char* service : {"", "transmomo.v1.Retargeter"}) {
      grpc::health::v1::HealthCheckRequest req;
      req.set_service(service);
      grpc::health::v1::HealthCheckResponse resp;
      grpc::ClientContext ctx;
      SetDeadline(&ctx, 0.2);
      if (!health->Check(&ctx, req, &resp).ok()) break;
      if (first_answer_ns == 0) first_answer_ns = absl::ToUnixNanos(absl::Now());
      first.push_back(resp.status());
    }
    if (first.size() < 2) absl::SleepFor(absl::Milliseconds(5));
  }
  start.join();
  logger->sinks().pop_back();
  for (size_t i = 0; i < sink_levels.size(); ++i) logger->sinks()[i]->set_level(sink_levels[i]);
  logger->set_level(level);

  ASSERT_EQ(first.size(), 2u);
  ASSERT_GT(watch->done_unix_ns.load(), 0);
  // The first answer of the health service came after the warm-up, and said SERVING.
  EXPECT_GE(first_answer_ns, watch->done_unix_ns.load());
  EXPECT_EQ(first[0], grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(first[1], grpc::health::v1::HealthCheckResponse::SERVING);
}

}  // namespace
}  // namespace transmomo::testing
