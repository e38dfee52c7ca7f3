// Durable profiles: actors created on a server with an SQLite store are all back, with the
// same codes, after the server is stopped and a new one is started on the same file. (A
// restart with another model: model_upgrade_test.cc.)
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

using Stub = v1::Retargeter::Stub;

std::vector<v1::ActorProfile> ListAll(Stub* stub) {
  std::vector<v1::ActorProfile> out;
  for (const auto& page : ListActorPages(stub, 2)) {
    out.insert(out.end(), page.actors().begin(), page.actors().end());
  }
  return out;
}

// Retarget of a 24-frame dancer onto the actor `actor_id`.
grpc::Status RetargetOnto(Stub* stub, const std::string& actor_id) {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 24);
  req.set_actor_id(actor_id);
  return Call(stub, &Stub::Retarget, req);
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
      ASSERT_TRUE(CreateActor(stub.get(), id,
                              MakeSequence(id[0] == 'b' ? Figure::kDancer : Figure::kWalker, 40))
                      .ok());
    }
    v1::DeleteActorRequest del;
    del.set_actor_id("dave_x");
    ASSERT_TRUE(Call(stub.get(), &Stub::DeleteActor, del).ok());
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
  auto s = RetargetOnto(stub.get(), "carol.2");
  EXPECT_TRUE(s.ok()) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
