// Profile stores (memory, SQLite, LRU cache) against the same contract, and actor id rules.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <random>
#include <thread>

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

// Writers (overwriting Puts, Deletes) and readers (Gets that fill the cache) race on the same
// ids; once the writers are done the cache must agree with the database: a Delete or an
// overwrite is never undone by a cache fill that read the row before it.
TEST(StoreTest, CacheAgreesWithTheDatabaseAfterConcurrentWrites) {
  const std::string path = testing::MakeTempDir("race") + "/p.db";
  auto cached = OpenProfileStore("sqlite:" + path, /*cache_capacity=*/8);
  ASSERT_TRUE(cached.ok()) << cached.status();
  auto direct = OpenSqliteProfileStore(path);  // the same file without a cache
  ASSERT_TRUE(direct.ok()) << direct.status();
  const std::vector<std::string> ids = {"a", "b", "c"};
  for (int round = 0; round < 40; ++round) {
    std::atomic<bool> writing{true};
    std::vector<std::thread> threads;
    for (int w = 0; w < 2; ++w) {
      threads.emplace_back([&, w] {
        std::mt19937 rng(round * 7 + w);
        for (int i = 0; i < 12; ++i) {
          const std::string& id = ids[rng() % ids.size()];
          if (rng() % 2 == 0) {
            (void)(*cached)->Put(Profile(id, static_cast<float>(rng() % 1000)), true, nullptr);
          } else {
            (void)(*cached)->Delete(id);
          }
        }
      });
    }
    std::vector<std::thread> readers;
    for (int r = 0; r < 3; ++r) {
      readers.emplace_back([&, r] {
        size_t k = r;
        while (writing.load()) (void)(*cached)->Get(ids[k++ % ids.size()]);
      });
    }
    for (auto& t : threads) t.join();
    writing = false;
    for (auto& t : readers) t.join();
    for (const auto& id : ids) {
      auto want = (*direct)->Get(id);
      auto got = (*cached)->Get(id);
      ASSERT_EQ(got.status().code(), want.status().code()) << "round " << round << " id " << id;
      if (want.ok()) {
        ASSERT_EQ(*got, *want) << "round " << round << " id " << id;
      }
    }
  }
}

// Rows damaged behind the store's back (wrong BLOB sizes, wrong types) are DATA_LOSS naming
// the actor, never a crash or a profile with the wrong number of codes.
TEST(StoreTest, CorruptRowsAreDataLoss) {
  const std::string path = testing::MakeTempDir("corrupt") + "/p.db";
  auto store = OpenSqliteProfileStore(path);
  ASSERT_TRUE(store.ok()) << store.status();
  for (const char* id : {"short-body", "odd-view", "text-body", "fine"}) {
    ASSERT_TRUE((*store)->Put(Profile(id, 1), false, nullptr).ok());
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  for (const char* sql : {"UPDATE actor_profiles SET body = zeroblob(12) WHERE id = 'short-body'",
                          "UPDATE actor_profiles SET view = x'0102030405' WHERE id = 'odd-view'",
                          "UPDATE actor_profiles SET body = 'not a blob' WHERE id = 'text-body'"}) {
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  }
  sqlite3_close(db);
  for (const char* id : {"short-body", "odd-view", "text-body"}) {
    auto p = (*store)->Get(id);
    EXPECT_EQ(p.status().code(), absl::StatusCode::kDataLoss) << id << ": " << p.status();
    EXPECT_NE(p.status().message().find(id), absl::string_view::npos) << p.status();
  }
  EXPECT_TRUE((*store)->Get("fine").ok());
  EXPECT_EQ((*store)->List("", 10).status().code(), absl::StatusCode::kDataLoss);
  // Profiles of the wrong shape are refused on the way in.
  ActorProfile bad = Profile("bad", 1);
  bad.body.resize(3);
  EXPECT_EQ((*store)->Put(bad, false, nullptr).code(), absl::StatusCode::kInvalidArgument);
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
