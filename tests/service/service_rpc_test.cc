// In-process tests of every RPC of transmomo.v1.Retargeter over loopback: the happy path and
// each error code, with a random-weights model made at test time.
#include <gtest/gtest.h>

#include <cmath>

#include "grpc/health/v1/health.grpc.pb.h"
#include "render/png.h"
#include "tests/service/test_clips.h"
#include "tests/service/test_model.h"
#include "tests/service/test_server.h"

namespace transmomo::testing {
namespace {

using Fig = Figure;

class ServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new std::string(MakeTestModelFile()); }
  void SetUp() override {
    server_ = std::make_unique<TestServer>(TestServerOptions(*model_));
    stub_ = server_->stub();
  }

  grpc::Status CreateActor(const std::string& id, Fig fig, bool overwrite = false,
                           v1::CreateActorResponse* out = nullptr) {
    v1::CreateActorRequest req;
    req.set_actor_id(id);
    *req.mutable_sequence() = MakeSequence(fig, 48);
    req.set_overwrite(overwrite);
    v1::CreateActorResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->CreateActor(&ctx, req, &resp);
    if (out != nullptr) *out = resp;
    return s;
  }

  static std::string* model_;
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
};
std::string* ServiceTest::model_ = nullptr;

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
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  ASSERT_TRUE(stub_->Encode(&ctx, req, &resp).ok());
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
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->Encode(&ctx, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.codes().motion().frames(), 30);
  }
}

TEST_F(ServiceTest, DecodeRoundTripsAndInterpolates) {
  v1::EncodeRequest ereq;
  *ereq.mutable_sequence() = MakeSequence(Fig::kWalker, 40);
  v1::EncodeResponse a, b;
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(stub_->Encode(&ctx, ereq, &a).ok());
  }
  *ereq.mutable_sequence() = MakeSequence(Fig::kDancer, 40);
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(stub_->Encode(&ctx, ereq, &b).ok());
  }
  v1::DecodeRequest req;
  *req.mutable_codes() = a.codes();
  *req.mutable_codes()->mutable_body() = b.codes().body();  // a mix: motion of a, body of b
  *req.mutable_blend_with() = b.codes();
  req.set_view_weight(0.5);
  req.set_yaw(0.3);
  v1::DecodeResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Decode(&ctx, req, &resp);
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
  v1::DecodeRequest req;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::DecodeResponse resp;
  auto s = stub_->Decode(&ctx, req, &resp);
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
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->Retarget(&ctx, req, &resp);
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
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->Retarget(&ctx, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    outs.emplace_back(resp.joints2d().data().begin(), resp.joints2d().data().end());
  }
  EXPECT_NE(outs[0], outs[1]);  // target view code vs source view code
  EXPECT_NE(outs[1], outs[2]);  // rotated
  // yaw without VIEW_MODE_YAW is refused.
  req.set_view(v1::VIEW_MODE_TARGET);
  req.set_yaw(0.5);
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Retarget(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("yaw"), std::string::npos);
}

TEST_F(ServiceTest, RetargetUnknownActorIsNotFound) {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Fig::kDancer, 32);
  req.set_actor_id("nobody");
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Retarget(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::NOT_FOUND);
  EXPECT_NE(s.error_message().find("actor_id"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("nobody"), std::string::npos) << s.error_message();
}

TEST_F(ServiceTest, RetargetWithoutTargetIsInvalid) {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Fig::kDancer, 32);
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Retarget(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("target"), std::string::npos);
}

TEST_F(ServiceTest, ExpiredDeadlineIsDeadlineExceeded) {
  v1::EncodeRequest req;
  *req.mutable_sequence() = MakeSequence(Fig::kWalker, 2000);
  v1::EncodeResponse resp;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(1));
  auto s = stub_->Encode(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::DEADLINE_EXCEEDED);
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
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(stub_->GetActor(&ctx, get, &got).ok());
  }
  EXPECT_EQ(got.model_version(), "test-model-1");
  EXPECT_EQ(got.profile().body(0), replaced.profile().body(0));

  v1::DeleteActorRequest del;
  del.set_actor_id("walker.v2");
  v1::DeleteActorResponse deleted;
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(stub_->DeleteActor(&ctx, del, &deleted).ok());
    EXPECT_EQ(deleted.model_version(), "test-model-1");
  }
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    EXPECT_EQ(stub_->DeleteActor(&ctx, del, &deleted).error_code(), grpc::NOT_FOUND);
  }
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->GetActor(&ctx, get, &got);
    EXPECT_EQ(s.error_code(), grpc::NOT_FOUND);
    EXPECT_NE(s.error_message().find("actor_id"), std::string::npos);
  }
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
  std::string token;
  int pages = 0;
  do {
    v1::ListActorsRequest req;
    req.set_page_size(2);
    req.set_page_token(token);
    v1::ListActorsResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(stub_->ListActors(&ctx, req, &resp).ok());
    EXPECT_EQ(resp.model_version(), "test-model-1");
    EXPECT_LE(resp.actors_size(), 2);
    for (const auto& a : resp.actors()) ids.push_back(a.actor_id());
    token = resp.next_page_token();
    ++pages;
  } while (!token.empty());
  EXPECT_EQ(pages, 3);
  EXPECT_EQ(ids, (std::vector<std::string>{"actor-0", "actor-1", "actor-2", "actor-3", "actor-4"}));

  for (int bad : {-1, 1001}) {
    v1::ListActorsRequest req;
    req.set_page_size(bad);
    v1::ListActorsResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->ListActors(&ctx, req, &resp);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message().rfind("page_size", 0), 0u);
  }
  v1::ListActorsRequest req;
  req.set_page_token("garbage!");
  v1::ListActorsResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->ListActors(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message().rfind("page_token", 0), 0u);
}

TEST_F(ServiceTest, ProfileOfAnotherModelVersionIsRefused) {
  // A profile written by "old-model" into this server's store.
  server::ActorProfile p;
  p.id = "old";
  p.body.assign(256, 0.1f);
  p.view.assign(8, 0.1f);
  p.placement = {300, 200, 300};
  p.width = 640, p.height = 480, p.fps = 30, p.frames = 48;
  p.model_version = "old-model";
  ASSERT_TRUE(server_->server().store().Put(p, false, nullptr).ok());
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Fig::kDancer, 32);
  req.set_actor_id("old");
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Retarget(&ctx, req, &resp);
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
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto reader = stub_->RenderView(&ctx, req);
  v1::RenderViewResponse msg;
  int n = 0;
  while (reader->Read(&msg)) {
    EXPECT_EQ(msg.frame_index(), n);
    EXPECT_EQ(msg.total_frames(), 12);
    EXPECT_EQ(msg.model_version(), "test-model-1");
    EXPECT_NEAR(msg.yaw(), n < 6 ? 0 : M_PI / 2, 1e-9);
    auto img = render::DecodePng(msg.png());
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->cols, 128);
    EXPECT_EQ(img->rows, 96);
    EXPECT_EQ(img->channels(), 3);
    ++n;
  }
  auto s = reader->Finish();
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(n, 12);
}

TEST_F(ServiceTest, RenderViewClassIndexOfASequence) {
  v1::RenderViewRequest req;
  *req.mutable_sequence() = MakeSequence(Fig::kWalker, 3);
  req.set_format(v1::LABEL_FORMAT_CLASS_INDEX);
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto reader = stub_->RenderView(&ctx, req);
  v1::RenderViewResponse msg;
  int n = 0;
  while (reader->Read(&msg)) {
    auto img = render::DecodePng(msg.png());
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->channels(), 1);
    EXPECT_EQ(img->cols, 640);  // 0 = the frame size
    double lo, hi;
    cv::minMaxLoc(*img, &lo, &hi);
    EXPECT_EQ(lo, 0);
    EXPECT_EQ(hi, 14);
    ++n;
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(n, 3);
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
    auto reader = stub_->RenderView(&ctx, req);
    v1::RenderViewResponse msg;
    while (reader->Read(&msg)) {
    }
    auto s = reader->Finish();
    EXPECT_EQ(s.error_code(), c.code) << c.field << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.field, 0), 0u) << s.error_message();
  }
}

}  // namespace
}  // namespace transmomo::testing
