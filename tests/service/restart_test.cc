// Durable profiles: actors created on a server with an SQLite store are all back, with the
// same codes, after the server is stopped and a new one is started on the same file. (A
// restart with another model: model_upgrade_test.cc.)
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/service/test_clips.h"
#include "tests/service/test_model.h"
#include "tests/service/test_server.h"

namespace transmomo::testing {
namespace {

std::vector<v1::ActorProfile> ListAll(v1::Retargeter::Stub* stub) {
  std::vector<v1::ActorProfile> out;
  std::string token;
  do {
    v1::ListActorsRequest req;
    req.set_page_size(2);
    req.set_page_token(token);
    v1::ListActorsResponse resp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    EXPECT_TRUE(stub->ListActors(&ctx, req, &resp).ok());
    out.insert(out.end(), resp.actors().begin(), resp.actors().end());
    token = resp.next_page_token();
  } while (!token.empty());
  return out;
}

TEST(RestartTest, ProfilesSurviveARestart) {
  const std::string model = MakeTestModelFile();
  const std::string db = MakeTempDir("restart") + "/profiles.db";
  auto options = TestServerOptions(model);
  options.store = "sqlite:" + db;

  std::vector<v1::ActorProfile> before;
  {
    TestServer server(options);
    auto stub = server.stub();
    for (const char* id : {"alice", "bob", "carol.2", "dave_x"}) {
      v1::CreateActorRequest req;
      req.set_actor_id(id);
      *req.mutable_sequence() = MakeSequence(id[0] == 'b' ? Figure::kDancer : Figure::kWalker, 40);
      v1::CreateActorResponse resp;
      grpc::ClientContext ctx;
      SetDeadline(&ctx);
      ASSERT_TRUE(stub->CreateActor(&ctx, req, &resp).ok());
    }
    v1::DeleteActorRequest del;
    del.set_actor_id("dave_x");
    v1::DeleteActorResponse dresp;
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    ASSERT_TRUE(stub->DeleteActor(&ctx, del, &dresp).ok());
    before = ListAll(stub.get());
    server.Stop();
  }
  ASSERT_EQ(before.size(), 3u);
  ASSERT_TRUE(std::filesystem::exists(db));

  TestServer restarted(options);
  auto stub = restarted.stub();
  const auto after = ListAll(stub.get());
  ASSERT_EQ(after.size(), before.size());
  for (size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].SerializeAsString(), before[i].SerializeAsString()) << after[i].actor_id();
  }
  // And they are usable: a retarget onto a restored actor works.
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 24);
  req.set_actor_id("carol.2");
  v1::RetargetResponse resp;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  auto s = stub->Retarget(&ctx, req, &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
