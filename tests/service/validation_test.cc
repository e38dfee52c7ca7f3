// Bad input answers INVALID_ARGUMENT (or the right code) with a message naming the field:
// wrong joint count, NaN / infinite coordinates, zero frames, more frames than the limit,
// frame size zero, fps, confidence range, unknown actor (NOT_FOUND), oversized messages
// (RESOURCE_EXHAUSTED).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "tests/service/test_clips.h"
#include "tests/service/test_model.h"
#include "tests/service/test_server.h"

namespace transmomo::testing {
namespace {

class ValidationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new std::string(MakeTestModelFile()); }
  void SetUp() override {
    auto options = TestServerOptions(*model_);
    options.limits.max_frames = 500;
    options.max_message_bytes = 256 << 10;
    server_ = std::make_unique<TestServer>(options);
    stub_ = server_->stub();
  }

  // Retarget with the source edited; returns the status.
  grpc::Status RetargetWithSource(const std::function<void(v1::KeypointSequence*)>& edit) {
    v1::RetargetRequest req;
    *req.mutable_source() = MakeSequence(Figure::kDancer, 32);
    edit(req.mutable_source());
    *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 32);
    v1::RetargetResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    return stub_->Retarget(&ctx, req, &resp);
  }

  static std::string* model_;
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
};
std::string* ValidationTest::model_ = nullptr;

struct Case {
  const char* name;
  std::function<void(v1::KeypointSequence*)> edit;
  const char* message_start;  // the field path the message must start with
  const char* mentions;       // and something it must say
};

TEST_F(ValidationTest, SourceErrorsNameTheField) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Case> cases = {
      {"wrong joint count", [](auto* s) { s->set_joints(17); }, "source.joints", "15 joints"},
      {"body25 with 15 joints", [](auto* s) { s->set_layout(v1::JOINT_LAYOUT_BODY25); },
       "source.joints", "25 joints"},
      {"no layout", [](auto* s) { s->set_layout(v1::JOINT_LAYOUT_UNSPECIFIED); }, "source.layout",
       "JOINT_LAYOUT"},
      {"NaN", [nan](auto* s) { s->set_data(3 * 20 + 1, nan); }, "source.data", "NaN"},
      {"infinite", [inf](auto* s) { s->set_data(3 * 5, inf); }, "source.data", "infinite"},
      {"zero frames",
       [](auto* s) {
         s->set_frames(0);
         s->clear_data();
       },
       "source.frames", "zero frames"},
      {"too many frames", [](auto* s) { s->set_frames(501); }, "source.frames", "500"},
      {"data size", [](auto* s) { s->mutable_data()->RemoveLast(); }, "source.data", "floats"},
      {"frame width zero", [](auto* s) { s->set_width(0); }, "source.width", "width"},
      {"frame height zero", [](auto* s) { s->set_height(0); }, "source.height", "height"},
      {"fps zero", [](auto* s) { s->set_fps(0); }, "source.fps", "> 0"},
      {"fps negative", [](auto* s) { s->set_fps(-30); }, "source.fps", "> 0"},
      {"confidence > 1", [](auto* s) { s->set_data(2, 1.5f); }, "source.data", "[0, 1]"},
      {"x far outside the frame", [](auto* s) { s->set_data(3 * 16, 1e7f); }, "source.data",
       "frame 1 joint 1 x = 1e+07 is outside +-6400 pixels"},
      {"y far outside the frame", [](auto* s) { s->set_data(3 * 16 + 1, -5000.f); }, "source.data",
       "10 x the frame height"},
      {"confidence < 0", [](auto* s) { s->set_data(5, -0.1f); }, "source.data", "[0, 1]"},
      {"joint never seen",
       [](auto* s) {
         for (int f = 0; f < s->frames(); ++f) s->set_data((f * 15 + 4) * 3 + 2, 0.f);
       },
       "source", "RWrist"},
  };
  for (const auto& c : cases) {
    const grpc::Status s = RetargetWithSource(c.edit);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << c.name << ": " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.message_start, 0), 0u)
        << c.name << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(c.mentions), std::string::npos)
        << c.name << ": " << s.error_message();
  }
}

TEST_F(ValidationTest, NaNMessageSaysWhere) {
  const grpc::Status s =
      RetargetWithSource([](auto* seq) { seq->set_data((3 * 15 + 7) * 3, std::nanf("")); });
  EXPECT_EQ(s.error_message(), "source.data: frame 3 joint 7 x is NaN");
}

TEST_F(ValidationTest, TargetSequenceErrorsNameTheTarget) {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 32);
  *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 32);
  req.mutable_target_sequence()->set_width(0);
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Retarget(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message().rfind("target_sequence.width", 0), 0u) << s.error_message();
}

TEST_F(ValidationTest, OtherFields) {
  {
    v1::EncodeRequest req;
    v1::EncodeResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->Encode(&ctx, req, &resp);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message(), "sequence: required");
  }
  {
    v1::EncodeRequest req;
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 32);
    req.set_smoothing_sigma(-1);
    v1::EncodeResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->Encode(&ctx, req, &resp);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message().rfind("smoothing_sigma", 0), 0u);
  }
  {
    v1::RetargetRequest req;
    *req.mutable_source() = MakeSequence(Figure::kDancer, 32);
    *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 32);
    req.set_view(v1::VIEW_MODE_YAW);
    req.set_yaw(std::numeric_limits<double>::infinity());
    v1::RetargetResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto s = stub_->Retarget(&ctx, req, &resp);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message().rfind("yaw", 0), 0u) << s.error_message();
  }
}

TEST_F(ValidationTest, UnknownActorIsNotFound) {
  v1::GetActorRequest req;
  req.set_actor_id("no-such-actor");
  v1::GetActorResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->GetActor(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::NOT_FOUND);
  EXPECT_EQ(s.error_message(), "actor_id: no actor \"no-such-actor\"");
}

TEST_F(ValidationTest, OversizedMessageIsResourceExhausted) {
  // 480 frames x 15 joints x 3 floats = 86 KB packed; 4 of them exceed the 256 KB limit.
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 480);
  *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 480);
  const google::protobuf::RepeatedField<float> copy = req.source().data();
  for (int i = 0; i < 2; ++i) req.mutable_source()->mutable_data()->MergeFrom(copy);
  ASSERT_GT(req.ByteSizeLong(), 256u << 10);
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub_->Retarget(&ctx, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::RESOURCE_EXHAUSTED) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
