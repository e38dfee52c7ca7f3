// Profile stores (memory, SQLite, LRU cache) against the same contract, and actor id rules.
#include <gtest/gtest.h>

#include "server/actor_id.h"
#include "server/profile_store.h"
#include "tests/service/test_model.h"

namespace transmomo::server {
namespace {

ActorProfile Profile(const std::string& id, float v) {
  ActorProfile p;
  p.id = id;
  p.body.assign(256, v);
  p.view.assign(8, -v);
  p.placement = {300.5f, 12.25f, -3.f};
  p.width = 1280, p.height = 720, p.fps = 29.97, p.frames = 77;
  p.created_unix_ms = 1700000000123;
  p.model_version = "m1";
  return p;
}

class StoreContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string spec = GetParam();
    if (spec == "sqlite") spec = "sqlite:" + testing::MakeTempDir("store") + "/p.db";
    auto s = OpenProfileStore(spec, /*cache_capacity=*/2);
    ASSERT_TRUE(s.ok()) << s.status();
    store_ = *std::move(s);
  }
  std::unique_ptr<ProfileStore> store_;
};

TEST_P(StoreContractTest, PutGetListDelete) {
  bool replaced = true;
  ASSERT_TRUE(store_->Put(Profile("b", 1), false, &replaced).ok());
  EXPECT_FALSE(replaced);
  ASSERT_TRUE(store_->Put(Profile("a", 2), false, nullptr).ok());
  ASSERT_TRUE(store_->Put(Profile("c", 3), false, nullptr).ok());
  EXPECT_EQ(store_->Put(Profile("a", 9), false, nullptr).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(store_->Get("a")->body[0], 2);  // unchanged by the refused write
  ASSERT_TRUE(store_->Put(Profile("a", 4), true, &replaced).ok());
  EXPECT_TRUE(replaced);
  auto a = store_->Get("a");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(*a, Profile("a", 4));
  EXPECT_EQ(store_->Get("zz").status().code(), absl::StatusCode::kNotFound);

  auto page = store_->List("", 2);
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page->size(), 2u);
  EXPECT_EQ((*page)[0].id, "a");
  EXPECT_EQ((*page)[1].id, "b");
  page = store_->List("b", 2);
  ASSERT_EQ(page->size(), 1u);
  EXPECT_EQ((*page)[0].id, "c");

  ASSERT_TRUE(store_->Delete("b").ok());
  EXPECT_EQ(store_->Delete("b").code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Get("b").status().code(), absl::StatusCode::kNotFound);
  // The cache (capacity 2) never serves deleted or stale entries.
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(store_->Get(i % 2 ? "a" : "c").ok());
  EXPECT_EQ(store_->Get("b").status().code(), absl::StatusCode::kNotFound);
}

INSTANTIATE_TEST_SUITE_P(Stores, StoreContractTest, ::testing::Values("memory", "sqlite"));

TEST(StoreTest, SqliteReopensWithTheSameProfiles) {
  const std::string spec = "sqlite:" + testing::MakeTempDir("reopen") + "/p.db";
  {
    auto s = OpenProfileStore(spec);
    ASSERT_TRUE(s.ok());
    ASSERT_TRUE((*s)->Put(Profile("x", 1.5f), false, nullptr).ok());
  }
  auto s = OpenProfileStore(spec);
  ASSERT_TRUE(s.ok());
  auto p = (*s)->Get("x");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(*p, Profile("x", 1.5f));
}

TEST(StoreTest, BadSpecs) {
  EXPECT_EQ(OpenProfileStore("redis://x").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenProfileStore("sqlite:").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(OpenProfileStore("sqlite:/no/such/dir/p.db").ok());
}

TEST(ActorIdTest, Rules) {
  for (const char* ok : {"a", "A.b-c_9", "x.", "0"}) EXPECT_TRUE(ValidateActorId(ok).ok()) << ok;
  EXPECT_TRUE(ValidateActorId(std::string(128, 'z')).ok());
  for (const std::string& bad :
       std::vector<std::string>{"", ".a", "a b", "a/b", "é", std::string(129, 'z')}) {
    auto s = ValidateActorId(bad);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_EQ(s.message().substr(0, 8), "actor_id") << s.message();
  }
}

}  // namespace
}  // namespace transmomo::server
