// Every rule the server enforces on requests, one row each of the table in
// EveryRuleNamesTheFieldAndTheFix: the row's request breaks exactly that rule (the base request of
// its RPC, accepted as it is: BaseRequestsAreAccepted), and the server must answer the row's
// status code with a message that starts with the field's path ("source.data: ...") and says how
// to fix it (the accepted range, the values to use, what to set). The rules, by field:
//  * keypoint sequences (source, target_sequence, Encode / CreateActor / RenderView sequence,
//    RenderView retarget.*): layout and joint count, frames in [1, --max_frames], data size,
//    frame size, frame rate, finite numbers, coordinates within 10 frame sizes, confidence in
//    [0, 1], and the model's cleaning (a joint never seen, no visible torso);
//  * the cleaning of every sequence (Retarget, Encode, CreateActor, RenderView): smoothing mode
//    (known values), sigma in [0, 10] and only with SMOOTHING_GAUSSIAN (which needs one), at
//    least half of the points detected;
//  * Retarget: source and target required, view mode, yaw only with VIEW_MODE_YAW, finite yaw;
//    the method (known values; RETARGET_METHOD_LIFTED_LIMBS keeps
//    the source's view: no VIEW_MODE_TARGET or VIEW_MODE_YAW, yaw 0, and an actor target must
//    have limb lengths, FAILED_PRECONDITION for one created by an older server);
//  * actor ids (actor_id of every RPC): empty, too long, leading '.', "../x", '/', NUL, non-ASCII;
//    unknown (NOT_FOUND), existing without overwrite (ALREADY_EXISTS), made by another model
//    (FAILED_PRECONDITION);
//  * ListActors: page size in [0, 1000], page tokens;
//  * Decode: codes and motion required, motion length and frames, value counts, finite values of
//    at most 1e4, frame, placement scale and start, yaw, weights in [0, 1] and only with their
//    part, blend_with checked like codes;
//  * RenderView: input required, label format, finite yaws, at most one yaw per frame, output
//    size in [16, 4096] (0 = the frame size), pixels per frame, frames (--max_frames);
//  * any RPC: a message over --max_message_bytes (RESOURCE_EXHAUSTED, gRPC's own message).
// Load limits (concurrent renders, queued calls, deadlines) are in service_rpc_test.cc, API
// keys in auth_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

using Stub = v1::Retargeter::Stub;

class ValidationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new std::string(MakeTestModelFile()); }
  void SetUp() override {
    auto options = TestServerOptions(*model_);
    options.limits.max_frames = 500;
    options.max_message_bytes = 256 << 10;
    server_ = std::make_unique<TestServer>(options);
    stub_ = server_->stub();
    // "existing": a usable actor without limb lengths (as an older server stored it);
    // "old-model": one made by another model.
    auto& store = server_->server().store();
    ASSERT_TRUE(store
                    .Put(StoredProfile("existing", server_->server().engine().model_version()),
                         false, nullptr)
                    .ok());
    ASSERT_TRUE(store.Put(StoredProfile("old-model", "some-other-model"), false, nullptr).ok());
  }

  template <typename Request>
  using Edit = std::function<void(Request*)>;

  // Sends `req` changed by `edit` with the unary RPC `method`; returns the status.
  template <typename Request, typename Response>
  grpc::Status Send(grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
                    Request req, const Edit<Request>& edit) {
    edit(&req);
    return Call(stub_.get(), method, req);
  }

  // Each sends its RPC's base request (valid) changed by `edit` and returns the status.
  grpc::Status Retarget(const Edit<v1::RetargetRequest>& edit) {
    v1::RetargetRequest req;
    *req.mutable_source() = MakeSequence(Figure::kDancer, 32);
    *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 32);
    return Send(&Stub::Retarget, req, edit);
  }
  grpc::Status Source(const Edit<v1::KeypointSequence>& edit) {
    return Retarget([&](auto* r) { edit(r->mutable_source()); });
  }
  grpc::Status Encode(const Edit<v1::EncodeRequest>& edit) {
    v1::EncodeRequest req;
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 32);
    return Send(&Stub::Encode, req, edit);
  }
  grpc::Status Decode(const Edit<v1::DecodeRequest>& edit) {
    v1::DecodeRequest req;
    *req.mutable_codes() = ZeroCodes();
    return Send(&Stub::Decode, req, edit);
  }
  grpc::Status Codes(const Edit<v1::Codes>& edit) {
    return Decode([&](auto* r) { edit(r->mutable_codes()); });
  }
  grpc::Status RenderView(const Edit<v1::RenderViewRequest>& edit) {
    v1::RenderViewRequest req;
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 8);
    req.set_width(64);
    req.set_height(48);
    edit(&req);
    return RenderAll(stub_.get(), req, nullptr);
  }
  grpc::Status CreateActor(const Edit<v1::CreateActorRequest>& edit) {
    v1::CreateActorRequest req;
    req.set_actor_id("new-actor");
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 32);
    return Send(&Stub::CreateActor, req, edit);
  }
  grpc::Status GetActor(const std::string& id) {
    v1::GetActorRequest req;
    req.set_actor_id(id);
    return Call(stub_.get(), &Stub::GetActor, req);
  }
  grpc::Status DeleteActor(const std::string& id) {
    v1::DeleteActorRequest req;
    req.set_actor_id(id);
    return Call(stub_.get(), &Stub::DeleteActor, req);
  }
  grpc::Status ListActors(const Edit<v1::ListActorsRequest>& edit) {
    return Send(&Stub::ListActors, v1::ListActorsRequest(), edit);
  }

  static std::string* model_;
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
};
std::string* ValidationTest::model_ = nullptr;

// One rule: `call` sends a request breaking it; the answer must have `code` and a message that
// starts with "`field`: " and contains `fix`.
struct Rule {
  const char* name;
  std::function<grpc::Status()> call;
  grpc::StatusCode code;
  const char* field;
  const char* fix;
};

constexpr auto kInvalid = grpc::INVALID_ARGUMENT;

TEST_F(ValidationTest, BaseRequestsAreAccepted) {
  EXPECT_TRUE(Retarget([](auto*) {}).ok());
  EXPECT_TRUE(Retarget([](auto* r) { r->set_actor_id("existing"); }).ok());
  EXPECT_TRUE(Retarget([](auto* r) { r->set_method(v1::RETARGET_METHOD_LIFTED_LIMBS); }).ok());
  EXPECT_TRUE(Encode([](auto*) {}).ok());
  EXPECT_TRUE(Decode([](auto*) {}).ok());
  EXPECT_TRUE(RenderView([](auto*) {}).ok());
  EXPECT_TRUE(GetActor("existing").ok());
  EXPECT_TRUE(ListActors([](auto*) {}).ok());
  EXPECT_TRUE(CreateActor([](auto*) {}).ok());
  EXPECT_TRUE(DeleteActor("new-actor").ok());
}

TEST_F(ValidationTest, EveryRuleNamesTheFieldAndTheFix) {
  const auto base64 = [](const std::string& raw) { return absl::WebSafeBase64Escape(raw); };
  const std::vector<Rule> rules = {
      // ---- keypoint sequences (Retarget's source unless said otherwise) ----
      {"layout unspecified",
       [&] { return Source([](auto* s) { s->set_layout(v1::JOINT_LAYOUT_UNSPECIFIED); }); },
       kInvalid, "source.layout", "use JOINT_LAYOUT_TRANSMOMO15, JOINT_LAYOUT_BODY25"},
      {"layout out of range",
       [&] { return Source([](auto* s) { s->set_layout(static_cast<v1::JointLayout>(99)); }); },
       kInvalid, "source.layout", "use JOINT_LAYOUT_TRANSMOMO15"},
      {"joint count of the layout", [&] { return Source([](auto* s) { s->set_joints(17); }); },
       kInvalid, "source.joints", "layout JOINT_LAYOUT_TRANSMOMO15 has 15 joints, got 17"},
      {"BODY_25 data with 15 joints",
       [&] { return Source([](auto* s) { s->set_layout(v1::JOINT_LAYOUT_BODY25); }); }, kInvalid,
       "source.joints", "has 25 joints"},
      {"zero frames",
       [&] {
         return Source([](auto* s) {
           s->set_frames(0);
           s->clear_data();
         });
       },
       kInvalid, "source.frames", "must be >= 1, got 0"},
      {"negative frames", [&] { return Source([](auto* s) { s->set_frames(-5); }); }, kInvalid,
       "source.frames", "must be >= 1"},
      {"more frames than --max_frames", [&] { return Source([](auto* s) { s->set_frames(501); }); },
       kInvalid, "source.frames", "limit of 500 (--max_frames); split the clip"},
      {"data size", [&] { return Source([](auto* s) { s->mutable_data()->RemoveLast(); }); },
       kInvalid, "source.data", "expected frames x joints x 3 = 32 x 15 x 3 = 1440 floats"},
      {"frame width 0", [&] { return Source([](auto* s) { s->set_width(0); }); }, kInvalid,
       "source.width", "must be in [1, 100000] pixels"},
      {"frame width over the limit", [&] { return Source([](auto* s) { s->set_width(100001); }); },
       kInvalid, "source.width", "must be in [1, 100000] pixels"},
      {"frame height negative", [&] { return Source([](auto* s) { s->set_height(-480); }); },
       kInvalid, "source.height", "must be in [1, 100000] pixels"},
      {"fps 0", [&] { return Source([](auto* s) { s->set_fps(0); }); }, kInvalid, "source.fps",
       "must be finite and > 0"},
      {"fps negative", [&] { return Source([](auto* s) { s->set_fps(-30); }); }, kInvalid,
       "source.fps", "must be finite and > 0"},
      {"fps NaN", [&] { return Source([](auto* s) { s->set_fps(std::nan("")); }); }, kInvalid,
       "source.fps", "must be finite and > 0"},
      {"fps infinite", [&] { return Source([](auto* s) { s->set_fps(kInf); }); }, kInvalid,
       "source.fps", "must be finite and > 0"},
      {"x NaN", [&] { return Source([](auto* s) { s->set_data(3 * 20, kNaN); }); }, kInvalid,
       "source.data", "x is NaN; send finite numbers"},
      {"y infinite", [&] { return Source([](auto* s) { s->set_data(3 * 5 + 1, -kInf); }); },
       kInvalid, "source.data", "y is infinite; send finite numbers"},
      {"confidence NaN", [&] { return Source([](auto* s) { s->set_data(2, kNaN); }); }, kInvalid,
       "source.data", "confidence is NaN; send finite numbers"},
      {"x far outside the frame",
       [&] { return Source([](auto* s) { s->set_data(3 * 16, 1e7f); }); }, kInvalid, "source.data",
       "frame 1 joint 1 x = 1e+07 is outside +-6400 pixels"},
      {"y far outside the frame",
       [&] { return Source([](auto* s) { s->set_data(3 * 16 + 1, -5000.f); }); }, kInvalid,
       "source.data", "is outside +-4800 pixels (10 x the frame height)"},
      {"confidence > 1", [&] { return Source([](auto* s) { s->set_data(2, 1.5f); }); }, kInvalid,
       "source.data", "confidence 1.5 is outside [0, 1]"},
      {"confidence < 0", [&] { return Source([](auto* s) { s->set_data(5, -0.1f); }); }, kInvalid,
       "source.data", "is outside [0, 1]"},
      {"a joint missing in every frame",
       [&] {
         return Source([](auto* s) {
           for (int f = 0; f < s->frames(); ++f) s->set_data((f * 15 + 4) * 3 + 2, 0.f);
         });
       },
       kInvalid, "source", "joint RWrist is missing in every frame"},
      {"every keypoint at one point",
       [&] {
         return Source([](auto* s) {
           for (int i = 0; i < s->frames() * 15; ++i) {
             s->set_data(3 * i, 320.f);
             s->set_data(3 * i + 1, 240.f);
           }
         });
       },
       kInvalid, "source", "the body is 0 tall in the sequence's units"},
      {"no frame shows the torso",
       [&] {
         return Source([](auto* s) {
           for (int f = 0; f < s->frames(); ++f) s->set_data((f * 15 + 2) * 3 + 2, 0.f);
         });
       },
       kInvalid, "source", "frames show both shoulders and both hips"},
      {"target sequence",
       [&] { return Retarget([](auto* r) { r->mutable_target_sequence()->set_width(0); }); },
       kInvalid, "target_sequence.width", "must be in [1, 100000] pixels"},
      {"Encode sequence",
       [&] { return Encode([](auto* r) { r->mutable_sequence()->set_fps(0); }); }, kInvalid,
       "sequence.fps", "must be finite and > 0"},
      {"CreateActor sequence",
       [&] { return CreateActor([](auto* r) { r->mutable_sequence()->set_joints(25); }); },
       kInvalid, "sequence.joints", "has 15 joints"},
      // ---- Retarget, Encode, CreateActor fields ----
      {"Retarget without source", [&] { return Retarget([](auto* r) { r->clear_source(); }); },
       kInvalid, "source", "required"},
      {"Retarget without target", [&] { return Retarget([](auto* r) { r->clear_target(); }); },
       kInvalid, "target", "set actor_id, target_sequence or target_file"},
      {"Encode without sequence", [&] { return Encode([](auto* r) { r->clear_sequence(); }); },
       kInvalid, "sequence", "required"},
      {"CreateActor without sequence",
       [&] { return CreateActor([](auto* r) { r->clear_sequence(); }); }, kInvalid, "sequence",
       "required"},
      {"view unknown",
       [&] { return Retarget([](auto* r) { r->set_view(static_cast<v1::ViewMode>(7)); }); },
       kInvalid, "view", "use VIEW_MODE_TARGET, VIEW_MODE_SOURCE or VIEW_MODE_YAW"},
      {"yaw without VIEW_MODE_YAW", [&] { return Retarget([](auto* r) { r->set_yaw(0.5); }); },
       kInvalid, "yaw", "only used with view = VIEW_MODE_YAW"},
      {"yaw NaN",
       [&] {
         return Retarget([](auto* r) {
           r->set_view(v1::VIEW_MODE_YAW);
           r->set_yaw(std::nan(""));
         });
       },
       kInvalid, "yaw", "must be finite (radians)"},
      {"yaw infinite",
       [&] {
         return Retarget([](auto* r) {
           r->set_view(v1::VIEW_MODE_YAW);
           r->set_yaw(-kInf);
         });
       },
       kInvalid, "yaw", "must be finite (radians)"},
      {"method unknown",
       [&] { return Retarget([](auto* r) { r->set_method(static_cast<v1::RetargetMethod>(9)); }); },
       kInvalid, "method", "RETARGET_METHOD_DECODER or RETARGET_METHOD_LIFTED_LIMBS"},
      {"lifted limbs with the target's view",
       [&] {
         return Retarget([](auto* r) {
           r->set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
           r->set_view(v1::VIEW_MODE_TARGET);
         });
       },
       kInvalid, "view",
       "keeps the source's view (got VIEW_MODE_TARGET); use VIEW_MODE_SOURCE or leave view unset"},
      {"lifted limbs with VIEW_MODE_YAW",
       [&] {
         return Retarget([](auto* r) {
           r->set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
           r->set_view(v1::VIEW_MODE_YAW);
           r->set_yaw(0.5);
         });
       },
       kInvalid, "view", "keeps the source's view (got VIEW_MODE_YAW); use VIEW_MODE_SOURCE"},
      {"lifted limbs with a yaw",
       [&] {
         return Retarget([](auto* r) {
           r->set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
           r->set_yaw(0.5);
         });
       },
       kInvalid, "yaw", "keeps the source's view, so yaw must be 0 (got 0.5)"},
      {"lifted limbs onto an actor without limb lengths",
       [&] {
         return Retarget([](auto* r) {
           r->set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
           r->set_actor_id("existing");
         });
       },
       grpc::FAILED_PRECONDITION, "actor_id",
       "actor \"existing\" was created by an older server without limb lengths; create it again "
       "(CreateActor with overwrite)"},
      {"smoothing negative", [&] { return Retarget([](auto* r) { r->set_smoothing_sigma(-1); }); },
       kInvalid, "smoothing_sigma", "must be in [0, 10] frames"},
      {"smoothing over the limit",
       [&] { return Retarget([](auto* r) { r->set_smoothing_sigma(10.5); }); }, kInvalid,
       "smoothing_sigma", "must be in [0, 10] frames"},
      {"smoothing NaN",
       [&] { return Encode([](auto* r) { r->set_smoothing_sigma(std::nan("")); }); }, kInvalid,
       "smoothing_sigma", "must be in [0, 10] frames"},
      {"robust smoothing with a sigma",
       [&] {
         return Retarget([](auto* r) {
           r->set_smoothing(v1::SMOOTHING_ROBUST);
           r->set_smoothing_sigma(2);
         });
       },
       kInvalid, "smoothing_sigma", "must be 0 with SMOOTHING_ROBUST"},
      {"smoothing off with a sigma",
       [&] {
         return Encode([](auto* r) {
           r->set_smoothing(v1::SMOOTHING_OFF);
           r->set_smoothing_sigma(1);
         });
       },
       kInvalid, "smoothing_sigma", "must be 0 with SMOOTHING_OFF"},
      {"Gaussian smoothing without a sigma",
       [&] { return CreateActor([](auto* r) { r->set_smoothing(v1::SMOOTHING_GAUSSIAN); }); },
       kInvalid, "smoothing_sigma", "SMOOTHING_GAUSSIAN needs a sigma in (0, 10] frames"},
      {"smoothing out of range",
       [&] { return Retarget([](auto* r) { r->set_smoothing(static_cast<v1::Smoothing>(9)); }); },
       kInvalid, "smoothing",
       "unknown value 9; use SMOOTHING_ROBUST, SMOOTHING_OFF or SMOOTHING_GAUSSIAN"},
      {"render sequence smoothing",
       [&] {
         return RenderView([](auto* r) {
           r->set_smoothing(v1::SMOOTHING_OFF);
           r->set_smoothing_sigma(3);
         });
       },
       kInvalid, "smoothing_sigma", "must be 0 with SMOOTHING_OFF"},
      {"a source mostly missing",
       [&] {
         return Source([](auto* s) {
           // Nine of the 13 detected joints lost in 28 of the 32 frames: 39 % detected.
           for (int f = 4; f < 32; ++f) {
             for (int j : {0, 3, 4, 6, 7, 10, 11, 13, 14}) s->set_data((f * 15 + j) * 3 + 2, 0);
           }
         });
       },
       kInvalid, "source", "only 39 % of the keypoints were detected"},
      // ---- actor ids ----
      {"actor id empty", [&] { return GetActor(""); }, kInvalid, "actor_id",
       "must not be empty (1-128 characters of [A-Za-z0-9._-])"},
      {"actor id too long", [&] { return GetActor(std::string(129, 'a')); }, kInvalid, "actor_id",
       "129 characters, at most 128"},
      {"actor id ../x", [&] { return Retarget([](auto* r) { r->set_actor_id("../x"); }); },
       kInvalid, "actor_id", "must not start with '.'"},
      {"actor id starting with '.'",
       [&] { return CreateActor([](auto* r) { r->set_actor_id(".hidden"); }); }, kInvalid,
       "actor_id", "must not start with '.'"},
      {"actor id with '/'", [&] { return DeleteActor("tenant/x"); }, kInvalid, "actor_id",
       "character 6 is not one of [A-Za-z0-9._-]"},
      {"actor id with NUL", [&] { return GetActor(std::string("a\0b", 3)); }, kInvalid, "actor_id",
       "character 1 is not one of [A-Za-z0-9._-]"},
      {"actor id with a space", [&] { return DeleteActor("a b"); }, kInvalid, "actor_id",
       "character 1 is not one of [A-Za-z0-9._-]"},
      {"actor id not ASCII",
       [&] { return CreateActor([](auto* r) { r->set_actor_id("caf\xc3\xa9"); }); }, kInvalid,
       "actor_id", "character 3 is not one of [A-Za-z0-9._-]"},
      {"RenderView retarget actor id",
       [&] {
         return RenderView([](auto* r) {
           *r->mutable_retarget()->mutable_source() = MakeSequence(Figure::kDancer, 8);
           r->mutable_retarget()->set_actor_id("");
         });
       },
       kInvalid, "retarget.actor_id", "must not be empty"},
      // The stores' messages: the id, quoted (what to do is the code's meaning).
      {"actor unknown", [&] { return GetActor("no-such-actor"); }, grpc::NOT_FOUND, "actor_id",
       "no actor \"no-such-actor\""},
      {"actor exists, no overwrite",
       [&] { return CreateActor([](auto* r) { r->set_actor_id("existing"); }); },
       grpc::ALREADY_EXISTS, "actor_id", "already exists (set overwrite to replace it)"},
      {"actor made by another model",
       [&] { return Retarget([](auto* r) { r->set_actor_id("old-model"); }); },
       grpc::FAILED_PRECONDITION, "actor_id", "re-create it with CreateActor (overwrite = true)"},
      // ---- ListActors ----
      {"page size negative", [&] { return ListActors([](auto* r) { r->set_page_size(-1); }); },
       kInvalid, "page_size", "must be in [0, 1000], got -1"},
      {"page size over the limit",
       [&] { return ListActors([](auto* r) { r->set_page_size(1001); }); }, kInvalid, "page_size",
       "must be in [0, 1000]"},
      {"page token not base64",
       [&] { return ListActors([](auto* r) { r->set_page_token("!*"); }); }, kInvalid, "page_token",
       "pass the previous response's next_page_token unchanged"},
      {"page token without its prefix",
       [&] { return ListActors([&](auto* r) { r->set_page_token(base64("before:existing")); }); },
       kInvalid, "page_token", "or leave it empty for the first page"},
      {"page token with a bad id",
       [&] { return ListActors([&](auto* r) { r->set_page_token(base64("after:../x")); }); },
       kInvalid, "page_token", "pass the previous response's next_page_token unchanged"},
      // ---- Decode ----
      {"codes required", [&] { return Decode([](auto* r) { r->clear_codes(); }); }, kInvalid,
       "codes", "required"},
      {"motion required", [&] { return Codes([](auto* c) { c->clear_motion(); }); }, kInvalid,
       "codes.motion", "required"},
      {"motion length < 3",
       [&] { return Codes([](auto* c) { c->mutable_motion()->set_length(2); }); }, kInvalid,
       "codes.motion.length", "must be >= 3 (24 frames), got 2"},
      {"motion length over --max_frames",
       [&] { return Codes([](auto* c) { c->mutable_motion()->set_length(67); }); }, kInvalid,
       "codes.motion.length", "limit of 500 frames (--max_frames)"},
      {"motion frames 0",
       [&] { return Codes([](auto* c) { c->mutable_motion()->set_frames(0); }); }, kInvalid,
       "codes.motion.frames", "must be in [1, min(8 x length, 500)], got 0"},
      {"motion frames over 8 x length",
       [&] { return Codes([](auto* c) { c->mutable_motion()->set_frames(25); }); }, kInvalid,
       "codes.motion.frames", "must be in [1, min(8 x length, 500)]"},
      {"motion value count",
       [&] { return Codes([](auto* c) { c->mutable_motion()->add_values(0); }); }, kInvalid,
       "codes.motion.values", "expected 384 floats, got 385"},
      {"motion value NaN",
       [&] { return Codes([](auto* c) { c->mutable_motion()->set_values(5, kNaN); }); }, kInvalid,
       "codes.motion.values", "value 5 is NaN; codes must be finite"},
      {"motion value magnitude",
       [&] { return Codes([](auto* c) { c->mutable_motion()->set_values(0, -2e4f); }); }, kInvalid,
       "codes.motion.values", "is outside [-10000, 10000]"},
      {"body count", [&] { return Codes([](auto* c) { c->mutable_body()->RemoveLast(); }); },
       kInvalid, "codes.body", "expected 256 floats, got 255"},
      {"body infinite", [&] { return Codes([](auto* c) { c->set_body(3, kInf); }); }, kInvalid,
       "codes.body", "value 3 is infinite; codes must be finite"},
      {"body magnitude", [&] { return Codes([](auto* c) { c->set_body(3, 1e5f); }); }, kInvalid,
       "codes.body", "value 3 = 100000 is outside [-10000, 10000]"},
      {"view count", [&] { return Codes([](auto* c) { c->add_view(0); }); }, kInvalid, "codes.view",
       "expected 8 floats, got 9"},
      {"view magnitude", [&] { return Codes([](auto* c) { c->set_view(7, 1e4f + 1); }); }, kInvalid,
       "codes.view", "is outside [-10000, 10000]"},
      {"codes frame width", [&] { return Codes([](auto* c) { c->set_width(0); }); }, kInvalid,
       "codes.width", "must be in [1, 100000] pixels"},
      {"codes fps", [&] { return Codes([](auto* c) { c->set_fps(std::nan("")); }); }, kInvalid,
       "codes.fps", "must be finite and > 0"},
      {"placement scale 0",
       [&] { return Codes([](auto* c) { c->mutable_placement()->set_scale(0); }); }, kInvalid,
       "codes.placement.scale", "must be in (0, 1e+06] pixels"},
      {"placement scale negative",
       [&] { return Codes([](auto* c) { c->mutable_placement()->set_scale(-1); }); }, kInvalid,
       "codes.placement.scale", "must be in (0, 1e+06] pixels"},
      {"placement scale huge",
       [&] { return Codes([](auto* c) { c->mutable_placement()->set_scale(2e6f); }); }, kInvalid,
       "codes.placement.scale", "must be in (0, 1e+06] pixels"},
      {"placement scale NaN",
       [&] { return Codes([](auto* c) { c->mutable_placement()->set_scale(kNaN); }); }, kInvalid,
       "codes.placement.scale", "must be in (0, 1e+06] pixels"},
      {"placement start far out",
       [&] { return Codes([](auto* c) { c->mutable_placement()->set_start_x(1e7f); }); }, kInvalid,
       "codes.placement.start_x", "must be finite and within +-6400 pixels"},
      {"placement start NaN",
       [&] { return Codes([](auto* c) { c->mutable_placement()->set_start_y(kNaN); }); }, kInvalid,
       "codes.placement.start_y", "must be finite and within +-4800 pixels"},
      {"Decode yaw", [&] { return Decode([](auto* r) { r->set_yaw(kInf); }); }, kInvalid, "yaw",
       "must be finite (radians)"},
      {"motion weight > 1", [&] { return Decode([](auto* r) { r->set_motion_weight(1.5); }); },
       kInvalid, "motion_weight", "must be in [0, 1], got 1.5"},
      {"body weight < 0", [&] { return Decode([](auto* r) { r->set_body_weight(-0.1); }); },
       kInvalid, "body_weight", "must be in [0, 1]"},
      {"view weight NaN", [&] { return Decode([](auto* r) { r->set_view_weight(std::nan("")); }); },
       kInvalid, "view_weight", "must be in [0, 1]"},
      {"weight without its part", [&] { return Decode([](auto* r) { r->set_view_weight(0.5); }); },
       kInvalid, "view_weight", "set blend_with.view or leave view_weight at 0"},
      {"blend motion length mismatch",
       [&] {
         return Decode([](auto* r) {
           auto* m = r->mutable_blend_with()->mutable_motion();
           m->set_frames(32);
           m->set_length(4);
           m->mutable_values()->Resize(4 * 128, 0.f);
           r->set_motion_weight(0.5);
         });
       },
       kInvalid, "blend_with.motion.length", "must equal codes.motion.length (3), got 4"},
      {"blend motion invalid",
       [&] {
         return Decode([](auto* r) {
           *r->mutable_blend_with()->mutable_motion() = ZeroCodes().motion();
           r->mutable_blend_with()->mutable_motion()->set_frames(0);
         });
       },
       kInvalid, "blend_with.motion.frames", "must be in [1, min(8 x length, 500)]"},
      {"blend body NaN",
       [&] {
         return Decode([](auto* r) {
           r->mutable_blend_with()->mutable_body()->Resize(256, 0.f);
           r->mutable_blend_with()->set_body(1, kNaN);
           r->set_body_weight(0.5);
         });
       },
       kInvalid, "blend_with.body", "value 1 is NaN; codes must be finite"},
      {"blend view count",
       [&] { return Decode([](auto* r) { r->mutable_blend_with()->add_view(1); }); }, kInvalid,
       "blend_with.view", "expected 8 floats, got 1"},
      // ---- RenderView ----
      {"render input unset", [&] { return RenderView([](auto* r) { r->clear_input(); }); },
       kInvalid, "input", "set sequence, sequence_file or retarget"},
      {"render format unknown",
       [&] { return RenderView([](auto* r) { r->set_format(static_cast<v1::LabelFormat>(9)); }); },
       kInvalid, "format",
       "use LABEL_FORMAT_EDN, LABEL_FORMAT_CLASS_INDEX or LABEL_FORMAT_OPENPOSE"},
      {"render yaw NaN",
       [&] {
         return RenderView([](auto* r) {
           r->add_yaws(0);
           r->add_yaws(std::nan(""));
         });
       },
       kInvalid, "yaws[1]", "must be finite (radians)"},
      {"more yaws than frames",
       [&] {
         return RenderView([](auto* r) {
           for (int i = 0; i < 9; ++i) r->add_yaws(0.1 * i);
         });
       },
       kInvalid, "yaws", "9 yaws for 8 frames (at most one per frame)"},
      {"render width below the minimum",
       [&] { return RenderView([](auto* r) { r->set_width(8); }); }, kInvalid, "width",
       "8 pixels is outside [16, 4096]"},
      {"render height over the maximum",
       [&] { return RenderView([](auto* r) { r->set_height(4097); }); }, kInvalid, "height",
       "4097 pixels is outside [16, 4096]"},
      {"render size 0 = a frame over the maximum",
       [&] {
         return RenderView([](auto* r) {
           r->set_width(0);
           r->mutable_sequence()->set_width(5000);
         });
       },
       kInvalid, "width", "0 means the frame size, 5000 pixels is outside [16, 4096]"},
      {"render pixels per frame",
       [&] {
         return RenderView([](auto* r) {
           r->set_width(4096);
           r->set_height(4096);
         });
       },
       kInvalid, "width", "pixels per frame is more than the server's limit of 8388608"},
      {"render frames over --max_frames",
       [&] { return RenderView([](auto* r) { r->mutable_sequence()->set_frames(501); }); },
       kInvalid, "sequence.frames", "limit of 500 (--max_frames)"},
      {"render sequence",
       [&] { return RenderView([](auto* r) { r->mutable_sequence()->set_data(0, kNaN); }); },
       kInvalid, "sequence.data", "send finite numbers"},
      {"render retarget",
       [&] {
         return RenderView([](auto* r) {
           *r->mutable_retarget()->mutable_source() = MakeSequence(Figure::kDancer, 8);
           r->mutable_retarget()->mutable_source()->set_fps(-1);
           r->mutable_retarget()->set_actor_id("existing");
         });
       },
       kInvalid, "retarget.source.fps", "must be finite and > 0"},
      {"render retarget method",
       [&] {
         return RenderView([](auto* r) {
           *r->mutable_retarget()->mutable_source() = MakeSequence(Figure::kDancer, 8);
           r->mutable_retarget()->set_actor_id("existing");
           r->mutable_retarget()->set_method(static_cast<v1::RetargetMethod>(-1));
         });
       },
       kInvalid, "retarget.method", "RETARGET_METHOD_DECODER or RETARGET_METHOD_LIFTED_LIMBS"},
      {"render retarget smoothing",
       [&] {
         return RenderView([](auto* r) {
           *r->mutable_retarget()->mutable_source() = MakeSequence(Figure::kDancer, 8);
           r->mutable_retarget()->set_actor_id("existing");
           r->mutable_retarget()->set_smoothing_sigma(11);
         });
       },
       kInvalid, "retarget.smoothing_sigma", "must be in [0, 10] frames"},
  };
  for (const Rule& rule : rules) {
    const grpc::Status s = rule.call();
    const std::string& msg = s.error_message();
    EXPECT_EQ(s.error_code(), rule.code) << rule.name << ": " << msg;
    EXPECT_TRUE(absl::StartsWith(msg, std::string(rule.field) + ": "))
        << rule.name << ": the message must start with \"" << rule.field << ": \": " << msg;
    EXPECT_NE(msg.find(rule.fix), std::string::npos)
        << rule.name << ": the message must say \"" << rule.fix << "\": " << msg;
  }
}

TEST_F(ValidationTest, NaNMessageSaysWhere) {
  const grpc::Status s = Source([](auto* seq) { seq->set_data((3 * 15 + 7) * 3, std::nanf("")); });
  EXPECT_EQ(s.error_message(),
            "source.data: frame 3 joint 7 x is NaN; send finite numbers (a point the detector "
            "missed as x = y = confidence = 0)");
}

// Message size: gRPC refuses the message before the service sees it, with its own text.
TEST_F(ValidationTest, OversizedMessageIsResourceExhausted) {
  // 480 frames x 15 joints x 3 floats = 86 KB packed; 4 of them exceed the 256 KB limit.
  const grpc::Status s = Retarget([](auto* req) {
    *req->mutable_source() = MakeSequence(Figure::kDancer, 480);
    *req->mutable_target_sequence() = MakeSequence(Figure::kWalker, 480);
    const google::protobuf::RepeatedField<float> copy = req->source().data();
    for (int i = 0; i < 2; ++i) req->mutable_source()->mutable_data()->MergeFrom(copy);
    ASSERT_GT(req->ByteSizeLong(), 256u << 10);
  });
  EXPECT_EQ(s.error_code(), grpc::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("larger than max"), std::string::npos) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
