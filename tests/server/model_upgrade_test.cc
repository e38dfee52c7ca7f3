// Model upgrades keep every actor profile: profiles created by a server with model A, in an
// SQLite file and in Redis, all serve retargets on a server restarted with model B. Each is
// made again from its stored keypoints on first use (counted, once), stored for model B
// (GetActor shows it), and gives the retarget a fresh profile would give. A profile stored
// without keypoints (by an older server) is still refused with FAILED_PRECONDITION until it is
// re-created.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "server/store/keypoint_pack.h"
#include "tests/server/redis_test_server.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

const std::vector<std::string> kActors = {"alice", "bob", "carol"};

v1::KeypointSequence ActorClip(const std::string& id) {
  return MakeSequence(id.rfind("bob", 0) == 0 ? Figure::kDancer : Figure::kWalker, 40);
}

using Stub = v1::Retargeter::Stub;

grpc::Status Create(TestServer& server, const std::string& id, bool overwrite = false) {
  return CreateActor(server.stub().get(), id, ActorClip(id), overwrite);
}

grpc::Status Retarget(TestServer& server, const v1::RetargetRequest& req,
                      v1::RetargetResponse* resp) {
  return Call(server.stub().get(), &Stub::Retarget, req, resp);
}

v1::RetargetRequest OntoActor(const std::string& id) {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 24);
  req.set_actor_id(id);
  return req;
}

std::string ModelOf(TestServer& server, const std::string& id) {
  v1::GetActorRequest req;
  req.set_actor_id(id);
  v1::GetActorResponse resp;
  if (!Call(server.stub().get(), &Stub::GetActor, req, &resp).ok()) return "(none)";
  return resp.profile().model_version();
}

// Creates kActors with model A on `store`, restarts with model B, and checks every profile
// serves as described at the top.
void ExpectProfilesSurviveAModelUpgrade(const std::string& store) {
  const std::string model_a = MakeTestModelFile("model-A", 1);
  const std::string model_b = MakeTestModelFile("model-B", 2);
  auto options = TestServerOptions(model_a);
  options.store = store;
  {
    TestServer a(options);
    for (const std::string& id : kActors) ASSERT_TRUE(Create(a, id).ok()) << id;
    EXPECT_EQ(ModelOf(a, "alice"), "model-A");
  }
  options.model_path = model_b;
  TestServer b(options);
  for (const std::string& id : kActors) {
    EXPECT_EQ(ModelOf(b, id), "model-A") << id;  // untouched until used
    v1::RetargetResponse upgraded;
    const grpc::Status s = Retarget(b, OntoActor(id), &upgraded);
    ASSERT_TRUE(s.ok()) << id << ": " << s.error_message();
    EXPECT_EQ(upgraded.joints2d().frames(), 24);
    EXPECT_EQ(ModelOf(b, id), "model-B") << id;
    // What a profile created on model B gives, to the keypoints' packing precision.
    ASSERT_TRUE(Create(b, id + "-fresh").ok());
    v1::RetargetResponse fresh;
    ASSERT_TRUE(Retarget(b, OntoActor(id + "-fresh"), &fresh).ok());
    ASSERT_EQ(fresh.joints2d().data_size(), upgraded.joints2d().data_size());
    float worst = 0;
    for (int i = 0; i < fresh.joints2d().data_size(); ++i) {
      worst = std::max(worst, std::abs(fresh.joints2d().data(i) - upgraded.joints2d().data(i)));
    }
    EXPECT_LT(worst, 0.5f) << id << ": pixels apart from a fresh profile";
  }
  EXPECT_EQ(b.server().service().profiles_reencoded(), static_cast<int64_t>(kActors.size()));
  // Made again once: the next retargets use the stored model-B profile.
  v1::RetargetResponse again;
  ASSERT_TRUE(Retarget(b, OntoActor("alice"), &again).ok());
  EXPECT_EQ(b.server().service().profiles_reencoded(), static_cast<int64_t>(kActors.size()));
}

TEST(ModelUpgradeTest, SqliteProfilesSurviveAModelUpgrade) {
  ExpectProfilesSurviveAModelUpgrade("sqlite:" + MakeTempDir("model-upgrade") + "/profiles.db");
}

TEST(ModelUpgradeTest, RedisProfilesSurviveAModelUpgrade) {
  if (RedisTestServer::FindBinary().empty()) GTEST_SKIP() << "no redis-server installed";
  auto redis = RedisTestServer::Start();
  ASSERT_TRUE(redis.ok()) << redis.status();
  ExpectProfilesSurviveAModelUpgrade("redis:127.0.0.1:" + std::to_string((*redis)->port()));
}

TEST(ModelUpgradeTest, AProfileWithoutKeypointsIsRefusedUntilRecreated) {
  const std::string db = MakeTempDir("model-upgrade-old") + "/profiles.db";
  auto options = TestServerOptions(MakeTestModelFile("model-A", 1));
  options.store = "sqlite:" + db;
  {
    TestServer a(options);
    ASSERT_TRUE(Create(a, "alice").ok());
    // As an older server stored it: no keypoints.
    auto p = a.server().store().Get("alice");
    ASSERT_TRUE(p.ok()) << p.status();
    EXPECT_FALSE(p->keypoints.empty());
    p->keypoints.clear();
    ASSERT_TRUE(a.server().store().Put(*p, /*overwrite=*/true, nullptr).ok());
  }
  options.model_path = MakeTestModelFile("model-B", 2);
  TestServer b(options);
  v1::RetargetResponse resp;
  const grpc::Status s = Retarget(b, OntoActor("alice"), &resp);
  EXPECT_EQ(s.error_code(), grpc::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("model-A"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("keeps no keypoints"), std::string::npos) << s.error_message();
  EXPECT_EQ(b.server().service().profiles_reencoded(), 0);
  // Overwriting re-creates it with the current model.
  ASSERT_TRUE(Create(b, "alice", /*overwrite=*/true).ok());
  EXPECT_EQ(ModelOf(b, "alice"), "model-B");
  EXPECT_TRUE(Retarget(b, OntoActor("alice"), &resp).ok());
}

TEST(KeypointPackTest, RoundTripsWithinHalfAStepAndRefusesDamage) {
  std::vector<float> xy(3 * 15 * 2);
  for (size_t i = 0; i < xy.size(); ++i) xy[i] = (i % 2 ? 100.f : 1800.f) * (i % 7) / 6 + 0.3f;
  auto packed = server::PackKeypoints(xy, 3);
  ASSERT_TRUE(packed.ok()) << packed.status();
  EXPECT_EQ(packed->size(), 24 + 2 * xy.size());  // 2 bytes a coordinate
  int64_t frames = 0;
  auto back = server::UnpackKeypoints(*packed, &frames);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(frames, 3);
  for (size_t i = 0; i < xy.size(); ++i) {
    EXPECT_NEAR((*back)[i], xy[i], 1800.f / 65535) << i;
  }
  EXPECT_FALSE(server::PackKeypoints(xy, 4).ok());  // the wrong size
  xy[5] = std::nanf("");
  EXPECT_FALSE(server::PackKeypoints(xy, 3).ok());
  std::string cut = packed->substr(0, packed->size() - 1);
  EXPECT_EQ(server::UnpackKeypoints(cut, &frames).status().code(), absl::StatusCode::kDataLoss);
  std::string other = *packed;
  other[0] = 'X';
  EXPECT_EQ(server::UnpackKeypoints(other, &frames).status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace transmomo::testing
