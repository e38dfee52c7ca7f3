// Profile stores (memory, SQLite, Redis, LRU cache) against the same contract; the Redis store
// across replicas, outages and damaged values; the cache's bounded staleness; the stored profile
// (StoredProfile bytes) and the older releases' formats (an SQLite database and Redis JSON values
// of the last release, testdata/release_stores/, read back whole); actor id rules. The Redis
// tests run a throw-away redis-server and skip without one.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "server/store/actor_id.h"
#include "server/store/keypoint_pack.h"
#include "server/store/legacy_json_profile.h"
#include "server/store/profile_codec.h"
#include "server/store/profile_store.h"
#include "tests/server/redis_test_server.h"
#include "tests/server/release_profiles.h"
#include "tests/server/sqlite_edit.h"
#include "tests/server/test_model.h"
#include "transmomo/store/v1/stored_profile.pb.h"

namespace transmomo::server {
namespace {

ActorProfile Profile(const std::string& id, float v) {
  ActorProfile p;
  p.id = id;
  p.codes.body.assign(256, v);
  p.codes.view.assign(8, -v);
  p.codes.placement = {300.5f, 12.25f, -3.f};
  p.codes.width = 1280, p.codes.height = 720, p.codes.fps = 29.97, p.frames = 77;
  p.created_unix_ms = 1700000000123;
  p.model_version = "m1";
  // Packed keypoints are opaque bytes to a store: every byte value must come back.
  for (int i = 0; i < 300; ++i) p.keypoints.push_back(static_cast<char>((i * 37 + 11) & 0xff));
  return p;
}

constexpr char kNoRedis[] =
    "redis-server is not installed (scripts/ci/install-deps.sh installs it; CI runs these tests)";

bool HaveRedis() { return !testing::RedisTestServer::FindBinary().empty(); }

// The Redis store of a test server on this machine (default key prefix).
RedisStoreOptions LocalRedis(int port, absl::Duration timeout = absl::Seconds(1)) {
  RedisStoreOptions o;
  o.host = "127.0.0.1";
  o.port = port;
  o.timeout = timeout;
  return o;
}

std::string RedisSpec(int port) { return absl::StrCat("redis:127.0.0.1:", port); }

class StoreContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string spec = GetParam();
    if (spec == "sqlite") spec = "sqlite:" + testing::MakeTempDir("store") + "/p.db";
    if (spec == "redis") {
      if (!HaveRedis()) GTEST_SKIP() << kNoRedis;
      auto r = testing::RedisTestServer::Start();
      ASSERT_TRUE(r.ok()) << r.status();
      redis_ = *std::move(r);
      spec = RedisSpec(redis_->port());
    }
    auto s = OpenProfileStore(spec, /*cache_capacity=*/2);
    ASSERT_TRUE(s.ok()) << s.status();
    store_ = *std::move(s);
  }
  std::unique_ptr<testing::RedisTestServer> redis_;
  std::unique_ptr<ProfileStore> store_;
};

TEST_P(StoreContractTest, PutGetListDelete) {
  bool replaced = true;
  ASSERT_TRUE(store_->Put(Profile("b", 1), false, &replaced).ok());
  EXPECT_FALSE(replaced);
  ASSERT_TRUE(store_->Put(Profile("a", 2), false, nullptr).ok());
  ASSERT_TRUE(store_->Put(Profile("c", 3), false, nullptr).ok());
  EXPECT_EQ(store_->Put(Profile("a", 9), false, nullptr).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(store_->Get("a")->codes.body[0], 2);  // unchanged by the refused write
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

// A write made from a profile read earlier (a re-encode for a new model) lands only over that
// very profile: not over one re-created meanwhile, and it never brings back a deleted one.
TEST_P(StoreContractTest, ReplaceWritesOnlyOverTheVersionItRead) {
  ASSERT_TRUE(store_->Put(Profile("a", 1), false, nullptr).ok());
  const StoredVersion read{"m1", 1700000000123};
  ActorProfile reencoded = Profile("a", 2);
  reencoded.model_version = "m2";
  ASSERT_TRUE(store_->Replace(reencoded, read).ok());
  EXPECT_EQ(*store_->Get("a"), reencoded);

  // Re-created by its owner since it was read (another creation time): refused, kept.
  ActorProfile recreated = Profile("a", 3);
  recreated.created_unix_ms += 5000;
  ASSERT_TRUE(store_->Put(recreated, true, nullptr).ok());
  const absl::Status late = store_->Replace(reencoded, {"m2", 1700000000123});
  EXPECT_EQ(late.code(), absl::StatusCode::kAborted) << late;
  EXPECT_EQ(*store_->Get("a"), recreated);
  // The creation time read, but another model version than the stored one (m1): refused too.
  EXPECT_EQ(store_->Replace(reencoded, {"m2", recreated.created_unix_ms}).code(),
            absl::StatusCode::kAborted);
  EXPECT_EQ(*store_->Get("a"), recreated);

  // Deleted since it was read: refused, and still gone (also from List).
  ASSERT_TRUE(store_->Delete("a").ok());
  EXPECT_EQ(store_->Replace(reencoded, {"m1", recreated.created_unix_ms}).code(),
            absl::StatusCode::kAborted);
  EXPECT_EQ(store_->Get("a").status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store_->List("", 10)->empty());
}

TEST_P(StoreContractTest, ListWalksIdsInByteOrder) {
  const std::vector<std::string> ids = {"b", "a-1", "a", "B", "a.", "0", "a_"};
  for (const auto& id : ids) ASSERT_TRUE(store_->Put(Profile(id, 1), false, nullptr).ok()) << id;
  std::vector<std::string> want = ids;
  std::sort(want.begin(), want.end());  // std::string compares bytes
  std::vector<std::string> got;
  std::string after;
  for (int page = 0; page < 10; ++page) {
    auto rows = store_->List(after, 2);
    ASSERT_TRUE(rows.ok()) << rows.status();
    if (rows->empty()) break;
    for (const auto& p : *rows) got.push_back(p.id);
    after = rows->back().id;
  }
  EXPECT_EQ(got, want);
  EXPECT_TRUE(store_->List("", 0)->empty());
  EXPECT_TRUE(store_->List(want.back(), 5)->empty());
}

TEST_P(StoreContractTest, CodesComeBackBitForBit) {
  ActorProfile p = Profile("bits", 1);
  const std::vector<float> awkward = {
      0.1f, -0.0f, 1e-40f /* subnormal */, FLT_MAX, -FLT_MIN, 1.f / 3.f, 16777217.f};
  for (size_t i = 0; i < awkward.size(); ++i) p.codes.body[i] = awkward[i];
  p.codes.view[7] = 0.2f;
  p.codes.placement = {0.1f, -1e-30f, 123456.789f};
  p.codes.fps = 1.0 / 3.0;
  p.frames = std::numeric_limits<int64_t>::max();
  p.created_unix_ms = -1;
  ASSERT_TRUE(store_->Put(p, false, nullptr).ok());
  auto got = store_->List("", 1);  // past any cache
  ASSERT_TRUE(got.ok()) << got.status();
  ASSERT_EQ(got->size(), 1u);
  const ActorProfile& q = (*got)[0];
  EXPECT_EQ(q, p);
  ASSERT_EQ(q.codes.body.size(), p.codes.body.size());
  EXPECT_EQ(
      std::memcmp(q.codes.body.data(), p.codes.body.data(), p.codes.body.size() * sizeof(float)),
      0);
  EXPECT_TRUE(std::signbit(q.codes.body[1]));  // -0 stays -0
}

// Limb lengths come back bit for bit, and a profile without them comes back without them.
TEST_P(StoreContractTest, LimbLengthsComeBackBitForBitOrNotAtAll) {
  ActorProfile with = Profile("with", 1);
  with.codes.limb_lengths = {0.1f, 0.2f, 1e-40f, 1.f / 3.f, -0.0f, 0.25f, 0.5f, FLT_MAX};
  with.codes.lift.lengths = {0.11f, 0.21f, 0.31f, 0.41f, 0.51f, 0.61f, 0.71f, 0.81f};
  with.codes.lift.depth_lengths = {0.12f, 0.22f, 0.32f, 0.42f, 0.52f, 0.62f, 0.72f, 0.82f};
  with.codes.lift.facing = -2.75f;
  const ActorProfile without = Profile("without", 2);
  ASSERT_TRUE(store_->Put(with, false, nullptr).ok());
  ASSERT_TRUE(store_->Put(without, false, nullptr).ok());
  auto rows = store_->List("", 10);  // past any cache
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0], with);
  ASSERT_EQ((*rows)[0].codes.limb_lengths.size(), 8u);
  EXPECT_EQ(
      std::memcmp((*rows)[0].codes.limb_lengths.data(), with.codes.limb_lengths.data(), 8 * 4), 0);
  EXPECT_TRUE(std::signbit((*rows)[0].codes.limb_lengths[4]));
  EXPECT_EQ((*rows)[1], without);
  EXPECT_TRUE((*rows)[1].codes.limb_lengths.empty());
  // Overwritten without them: gone (not left from the previous value).
  ActorProfile replaced = Profile("with", 3);
  ASSERT_TRUE(store_->Put(replaced, true, nullptr).ok());
  EXPECT_TRUE(store_->Get("with")->codes.limb_lengths.empty());
  EXPECT_TRUE(store_->Get("with")->codes.lift.empty());
  EXPECT_TRUE(store_->List("", 1)->at(0).codes.limb_lengths.empty());
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(Stores, StoreContractTest, ::testing::Values("memory", "sqlite", "redis"),
                         ParamName);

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

// A database made before the limb_lengths column: it opens (the column is added), its
// profiles load without limb lengths, new ones keep theirs, and it reopens the same.
TEST(StoreTest, SqliteFromBeforeLimbLengthsOpensAndKeepsItsProfiles) {
  const std::string path = testing::MakeTempDir("old-sqlite") + "/p.db";
  const ActorProfile old_profile = [] {
    ActorProfile p = Profile("old", 1.5f);
    p.keypoints.clear();  // a row from before that column too
    return p;
  }();
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db,
                           "CREATE TABLE actor_profiles ("
                           " id TEXT PRIMARY KEY NOT NULL,"
                           " body BLOB NOT NULL, view BLOB NOT NULL,"
                           " scale REAL NOT NULL, start_x REAL NOT NULL, start_y REAL NOT NULL,"
                           " width INTEGER NOT NULL, height INTEGER NOT NULL, fps REAL NOT NULL,"
                           " frames INTEGER NOT NULL, created_unix_ms INTEGER NOT NULL,"
                           " model_version TEXT NOT NULL)",
                           nullptr, nullptr, nullptr),
              SQLITE_OK)
        << sqlite3_errmsg(db);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db,
                                 "INSERT INTO actor_profiles VALUES "
                                 "(?, ?, ?, 300.5, 12.25, -3, 1280, 720, 29.97, 77, "
                                 "1700000000123, 'm1')",
                                 -1, &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(st, 1, "old", -1, SQLITE_STATIC);
    sqlite3_bind_blob(st, 2, old_profile.codes.body.data(), 256 * 4, SQLITE_STATIC);
    sqlite3_bind_blob(st, 3, old_profile.codes.view.data(), 8 * 4, SQLITE_STATIC);
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE) << sqlite3_errmsg(db);
    sqlite3_finalize(st);
    sqlite3_close(db);
  }
  ActorProfile fresh = Profile("fresh", 2);
  fresh.codes.limb_lengths.assign(8, 0.125f);
  for (int open = 0; open < 2; ++open) {
    auto store = OpenSqliteProfileStore(path);
    ASSERT_TRUE(store.ok()) << store.status();
    auto p = (*store)->Get("old");
    ASSERT_TRUE(p.ok()) << p.status();
    EXPECT_EQ(*p, old_profile);
    EXPECT_TRUE(p->codes.limb_lengths.empty());
    if (open == 0) {
      ASSERT_TRUE((*store)->Put(fresh, false, nullptr).ok());
    }
    auto q = (*store)->Get("fresh");
    ASSERT_TRUE(q.ok()) << q.status();
    EXPECT_EQ(*q, fresh);
  }
}

// Writers (overwriting Puts, Deletes) and readers (Gets that fill the cache) race on the same
// ids; once the writers are done the cache must agree with the database: a Delete or an
// overwrite is never undone by a cache fill that read the row before it. (The cache never
// expires here, so only the ordering of fills against writes keeps it right.)
class CacheRaceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CacheRaceTest, CacheAgreesWithTheDatabaseAfterConcurrentWrites) {
  std::unique_ptr<testing::RedisTestServer> redis;
  std::string spec;
  absl::StatusOr<std::unique_ptr<ProfileStore>> direct;  // the same data without a cache
  if (GetParam() == "sqlite") {
    const std::string path = testing::MakeTempDir("race") + "/p.db";
    spec = "sqlite:" + path;
    direct = OpenSqliteProfileStore(path);
  } else {
    if (!HaveRedis()) GTEST_SKIP() << kNoRedis;
    auto r = testing::RedisTestServer::Start();
    ASSERT_TRUE(r.ok()) << r.status();
    redis = *std::move(r);
    spec = RedisSpec(redis->port());
    direct = OpenRedisProfileStore(LocalRedis(redis->port()));
  }
  ASSERT_TRUE(direct.ok()) << direct.status();
  auto cached = OpenProfileStore(spec, /*cache_capacity=*/8, absl::InfiniteDuration());
  ASSERT_TRUE(cached.ok()) << cached.status();
  const std::vector<std::string> ids = {"a", "b", "c"};
  const int rounds = GetParam() == "redis" ? 12 : 40;  // a Redis round trip per call: slower
  for (int round = 0; round < rounds; ++round) {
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

INSTANTIATE_TEST_SUITE_P(Stores, CacheRaceTest, ::testing::Values("sqlite", "redis"), ParamName);

// Rows damaged behind the store's back (bytes that are not a StoredProfile, a text value, the
// profile of another actor) are DATA_LOSS naming the actor, never a crash or a profile with the
// wrong number of codes.
TEST(StoreTest, CorruptRowsAreDataLoss) {
  const std::string path = testing::MakeTempDir("corrupt") + "/p.db";
  auto store = OpenSqliteProfileStore(path);
  ASSERT_TRUE(store.ok()) << store.status();
  for (const char* id : {"zeros", "truncated", "text", "other-id", "fine"}) {
    ASSERT_TRUE((*store)->Put(Profile(id, 1), false, nullptr).ok());
  }
  for (const char* sql :
       {"UPDATE stored_profiles SET profile = zeroblob(12) WHERE id = 'zeros'",
        "UPDATE stored_profiles SET profile = substr(profile, 1, 500) WHERE id = 'truncated'",
        "UPDATE stored_profiles SET profile = 'not a blob' WHERE id = 'text'",
        "UPDATE stored_profiles SET profile = (SELECT profile FROM stored_profiles WHERE id = "
        "'fine') WHERE id = 'other-id'"}) {
    ASSERT_TRUE(testing::ExecSql(path, sql).ok()) << sql;
  }
  for (const char* id : {"zeros", "truncated", "text", "other-id"}) {
    auto p = (*store)->Get(id);
    EXPECT_EQ(p.status().code(), absl::StatusCode::kDataLoss) << id << ": " << p.status();
    EXPECT_NE(p.status().message().find(absl::StrCat("\"", id, "\"")), absl::string_view::npos)
        << p.status();
  }
  EXPECT_TRUE((*store)->Get("fine").ok());
  EXPECT_EQ((*store)->List("", 10).status().code(), absl::StatusCode::kDataLoss);
  // Profiles of the wrong shape are refused on the way in.
  ActorProfile bad = Profile("bad", 1);
  bad.codes.body.resize(3);
  EXPECT_EQ((*store)->Put(bad, false, nullptr).code(), absl::StatusCode::kInvalidArgument);
  bad = Profile("bad", 1);
  bad.codes.limb_lengths.assign(7, 1.f);
  EXPECT_EQ((*store)->Put(bad, false, nullptr).code(), absl::StatusCode::kInvalidArgument);
}

TEST(StoreTest, BadSpecs) {
  EXPECT_EQ(OpenProfileStore("redis://x").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenProfileStore("sqlite:").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenProfileStore("postgres:x").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(OpenProfileStore("sqlite:/no/such/dir/p.db").ok());
}

TEST(StoreTest, SqliteCacheNeverExpiresUnlessToldAndTtlZeroMeansNoCache) {
  const std::string spec = "sqlite:" + testing::MakeTempDir("ttl") + "/p.db";
  auto kept = OpenProfileStore(spec);
  ASSERT_TRUE(kept.ok()) << kept.status();
  EXPECT_TRUE(absl::StrContains((*kept)->Describe(), "LRU cache of 256")) << (*kept)->Describe();
  EXPECT_FALSE(absl::StrContains((*kept)->Describe(), "at most")) << (*kept)->Describe();
  auto bounded = OpenProfileStore(spec, 256, absl::Milliseconds(1500));
  ASSERT_TRUE(bounded.ok());
  EXPECT_TRUE(absl::StrContains((*bounded)->Describe(), "at most 1.5s")) << (*bounded)->Describe();
  auto none = OpenProfileStore(spec, 256, absl::ZeroDuration());
  ASSERT_TRUE(none.ok());
  EXPECT_EQ((*none)->Describe(), spec);
}

TEST(RedisSpecTest, Parses) {
  auto a = ParseRedisSpec("redis:cache.internal:6379");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->host, "cache.internal");
  EXPECT_EQ(a->port, 6379);
  EXPECT_EQ(a->prefix, "transmomo");
  EXPECT_EQ(a->timeout, absl::Seconds(2));
  auto b = ParseRedisSpec("redis://10.0.0.7:7000/team-a:v1");
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(b->host, "10.0.0.7");
  EXPECT_EQ(b->port, 7000);
  EXPECT_EQ(b->prefix, "team-a:v1");
  auto c = ParseRedisSpec("redis:[::1]:1");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->host, "::1");
  EXPECT_EQ(c->port, 1);
}

TEST(RedisSpecTest, RefusesMalformedSpecs) {
  for (const char* bad :
       {"redis:", "redis:host", "redis://host:", "redis:host:0", "redis:host:65536",
        "redis:host:12x", "redis:host:+1", "redis::6379", "redis:host:6379/", "redis:h:1/a b",
        "redis://user:pw@host:6379", "redis:::1:6379", "redis:[::1]6379"}) {
    auto s = ParseRedisSpec(bad);
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_TRUE(absl::StartsWith(s.status().message(), "--store: ")) << s.status();
    EXPECT_EQ(OpenProfileStore(bad).status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
  EXPECT_EQ(ParseRedisSpec("sqlite:x").status().code(), absl::StatusCode::kInvalidArgument);
}

// A fake clock for the cache: tests move it by hand.
struct FakeClock {
  absl::Time now = absl::FromUnixSeconds(1700000000);
  std::function<absl::Time()> Fn() {
    return [this] { return now; };
  }
};

// The cache in front of a store that someone else also writes to (here: straight into the
// memory store behind it).
TEST(CachedStoreTest, EntriesAreServedForAtMostTtlAfterTheyWereCached) {
  auto memory = NewMemoryProfileStore();
  ProfileStore* behind = memory.get();
  FakeClock clock;
  const absl::Duration ttl = absl::Seconds(2);
  auto cached = NewCachedProfileStore(std::move(memory), 8, ttl, clock.Fn());
  ASSERT_TRUE(cached->Put(Profile("a", 1), false, nullptr).ok());  // cached at t0
  ASSERT_TRUE(behind->Put(Profile("a", 2), true, nullptr).ok());   // changed elsewhere
  clock.now += ttl - absl::Milliseconds(1);
  EXPECT_EQ(cached->Get("a")->codes.body[0], 1);  // still the cached copy
  clock.now += absl::Milliseconds(1);
  EXPECT_EQ(cached->Get("a")->codes.body[0], 2);  // ttl after caching: read again (and cached)
  ASSERT_TRUE(behind->Delete("a").ok());
  clock.now += ttl - absl::Milliseconds(1);
  EXPECT_TRUE(cached->Get("a").ok());
  clock.now += absl::Milliseconds(1);
  EXPECT_EQ(cached->Get("a").status().code(), absl::StatusCode::kNotFound);
  // Its own writes are seen at once, whatever the clock says.
  ASSERT_TRUE(cached->Put(Profile("b", 3), false, nullptr).ok());
  ASSERT_TRUE(cached->Put(Profile("b", 4), true, nullptr).ok());
  EXPECT_EQ(cached->Get("b")->codes.body[0], 4);
  ASSERT_TRUE(cached->Delete("b").ok());
  EXPECT_EQ(cached->Get("b").status().code(), absl::StatusCode::kNotFound);
  // ALREADY_EXISTS means someone re-created the id: the cached copy is dropped.
  ASSERT_TRUE(cached->Put(Profile("c", 5), false, nullptr).ok());
  ASSERT_TRUE(behind->Put(Profile("c", 6), true, nullptr).ok());
  EXPECT_EQ(cached->Put(Profile("c", 7), false, nullptr).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(cached->Get("c")->codes.body[0], 6);
}

TEST(CachedStoreTest, InfiniteTtlKeepsEntriesUntilEvicted) {
  auto memory = NewMemoryProfileStore();
  ProfileStore* behind = memory.get();
  FakeClock clock;
  auto cached = NewCachedProfileStore(std::move(memory), 2, absl::InfiniteDuration(), clock.Fn());
  ASSERT_TRUE(cached->Put(Profile("a", 1), false, nullptr).ok());
  ASSERT_TRUE(behind->Put(Profile("a", 2), true, nullptr).ok());
  clock.now += absl::Hours(24 * 365);
  EXPECT_EQ(cached->Get("a")->codes.body[0], 1);
  for (const char* id : {"x", "y"}) ASSERT_TRUE(cached->Put(Profile(id, 0), false, nullptr).ok());
  EXPECT_EQ(cached->Get("a")->codes.body[0], 2);  // evicted (capacity 2), so read again
}

TEST(ProfileStoreCodecTest, RoundTripsAsAStoredProfile) {
  ActorProfile p = Profile("tenant/bob", 0.25f);
  p.codes.limb_lengths = {0.05f, 0.1f, 0.15f, 0.14f, 0.3f, 0.06f, 0.25f, 1e-40f};
  p.codes.lift.lengths.assign(8, 0.125f);
  p.codes.lift.depth_lengths.assign(8, -0.0f);
  p.codes.lift.facing = 1.5f;
  p.codes.hand_size = 12.5f;
  p.model_version = "\xff\xfe any bytes";
  auto bytes = EncodeProfile(p);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  auto back = DecodeProfile("tenant/bob", *bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, p);
  EXPECT_EQ(back->codes.limb_lengths[7], 1e-40f);
  EXPECT_TRUE(std::signbit(back->codes.lift.depth_lengths[3]));
  // Without the optional parts they come back absent.
  auto plain = DecodeProfile("bob", *EncodeProfile(Profile("bob", 0.25f)));
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_EQ(*plain, Profile("bob", 0.25f));
  EXPECT_TRUE(plain->codes.limb_lengths.empty());
  EXPECT_TRUE(plain->codes.lift.empty());
}

TEST(ProfileStoreCodecTest, RefusesProfilesNoStoreShouldHold) {
  ActorProfile short_body = Profile("a", 1);
  short_body.codes.body.resize(255);
  EXPECT_EQ(EncodeProfile(short_body).status().code(), absl::StatusCode::kInvalidArgument);
  ActorProfile nan_fps = Profile("a", 1);
  nan_fps.codes.fps = std::nan("");
  EXPECT_EQ(EncodeProfile(nan_fps).status().code(), absl::StatusCode::kInvalidArgument);
  ActorProfile short_limbs = Profile("a", 1);
  short_limbs.codes.limb_lengths.assign(3, 1.f);
  EXPECT_EQ(EncodeProfile(short_limbs).status().code(), absl::StatusCode::kInvalidArgument);
  ActorProfile short_lift = Profile("a", 1);
  short_lift.codes.lift.lengths.assign(8, 1.f);
  short_lift.codes.lift.depth_lengths.assign(3, 1.f);
  auto refused = EncodeProfile(short_lift);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(
      refused.status().message(),
      "profile of actor \"a\": its lift lengths have 8 and 3 values, expected 8 each or none");
  ActorProfile nan_facing = Profile("a", 1);
  nan_facing.codes.lift.lengths.assign(8, 1.f);
  nan_facing.codes.lift.depth_lengths.assign(8, 1.f);
  nan_facing.codes.lift.facing = std::nanf("");
  EXPECT_EQ(EncodeProfile(nan_facing).status().message(),
            "profile of actor \"a\": its lift geometry is not finite");
  ActorProfile nan_limbs = Profile("a", 1);
  nan_limbs.codes.limb_lengths.assign(8, 1.f);
  nan_limbs.codes.limb_lengths[5] = std::nanf("");
  EXPECT_EQ(EncodeProfile(nan_limbs).status().code(), absl::StatusCode::kInvalidArgument);
  ActorProfile negative_hands = Profile("a", 1);
  negative_hands.codes.hand_size = -1;
  EXPECT_EQ(EncodeProfile(negative_hands).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ProfileStoreCodecTest, DamagedBytesAreDataLossNamingTheActor) {
  const std::string good = *EncodeProfile(Profile("bob", 1));
  // Messages EncodeProfile never writes, made field by field.
  auto edited = [&](auto edit) {
    store::v1::StoredProfile m;
    EXPECT_TRUE(m.ParseFromString(good));
    edit(&m);
    return m.SerializeAsString();
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty", ""},
      {"garbage", "not a profile {"},
      {"truncated", good.substr(0, good.size() / 2)},
      {"other id", *EncodeProfile(Profile("alice", 1))},
      {"legacy JSON", R"({"format": "transmomo.actor_profile", "version": 1, "id": "bob"})"},
      {"short body", edited([](auto* m) { m->mutable_body()->RemoveLast(); })},
      {"long view", edited([](auto* m) { m->add_view(1); })},
      {"seven limb lengths", edited([](auto* m) { m->mutable_limb_lengths()->Resize(7, 0.5f); })},
      {"half a lift", edited([](auto* m) { m->mutable_lift()->add_lengths(1); })},
      {"negative hands", edited([](auto* m) { m->set_hand_size(-2); })},
  };
  for (const auto& [name, bytes] : cases) {
    auto p = DecodeProfile("bob", bytes);
    EXPECT_EQ(p.status().code(), absl::StatusCode::kDataLoss) << name << ": " << p.status();
    EXPECT_TRUE(absl::StrContains(p.status().message(), "\"bob\"")) << name << ": " << p.status();
  }
}

// A Redis value exactly as servers wrote it before limb lengths (typed out): it loads, with no
// limb lengths.
std::string LegacyJsonOfBob() {
  const std::string body = absl::Base64Escape(std::string(256 * 4, '\0'));
  const std::string view = absl::Base64Escape(std::string(8 * 4, '\0'));
  return absl::StrCat(
      R"({"format": "transmomo.actor_profile", "version": 1, "id": "bob", "body_f32le": ")", body,
      R"(", "view_f32le": ")", view,
      R"(", "placement": {"scale": 300.5, "start_x": 12.25, "start_y": -3}, "width": 1280, )"
      R"("height": 720, "fps": 29.97, "frames": 77, "created_unix_ms": 1700000000123, )"
      R"("model_version": "m1"})");
}

TEST(LegacyJsonProfileTest, ValuesWithoutLimbLengthsLoad) {
  auto p = DecodeLegacyJsonProfile("bob", LegacyJsonOfBob());
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_TRUE(p->codes.limb_lengths.empty());
  EXPECT_TRUE(p->keypoints.empty());  // nor keypoints to be made again from
  EXPECT_EQ(p->codes.body, std::vector<float>(256, 0.f));
  EXPECT_EQ(p->codes.placement.scale, 300.5f);
  EXPECT_EQ(p->frames, 77);
  EXPECT_EQ(p->model_version, "m1");
}

TEST(LegacyJsonProfileTest, DamagedValuesAreDataLossNamingTheActor) {
  const std::string good = LegacyJsonOfBob();
  auto with = [&](const char* field, nlohmann::json value) {
    auto j = nlohmann::json::parse(good);
    j[field] = std::move(value);
    return j.dump();
  };
  auto without = [&](const char* field) {
    auto j = nlohmann::json::parse(good);
    j.erase(field);
    return j.dump();
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"garbage", "not a profile {"},
      {"not an object", "[1, 2]"},
      {"empty", ""},
      {"other format", with("format", "something.else")},
      {"newer version", with("version", 2)},
      {"other id", with("id", "alice")},
      {"short body", with("body_f32le", "AAAAAAAAAAAAAAAA")},  // 12 bytes: 3 floats
      {"odd view", with("view_f32le", "AQIDBAU=")},            // 5 bytes
      {"bad base64", with("body_f32le", "%%%")},
      {"body is numbers", with("body_f32le", nlohmann::json::array({1, 2}))},
      {"width is text", with("width", "1280")},
      {"width too big", with("width", 1LL << 40)},
      {"frames too big", with("frames", std::numeric_limits<uint64_t>::max())},
      {"fps missing", without("fps")},
      {"placement missing", without("placement")},
      {"placement is a number", with("placement", 3)},
      {"model_version missing", without("model_version")},
      {"short limb lengths", with("limb_lengths_f32le", "AAAAAAAAAAAAAAAA")},  // 3 floats
      {"limb lengths are numbers", with("limb_lengths_f32le", nlohmann::json::array({1, 2}))},
      {"limb lengths null", with("limb_lengths_f32le", nullptr)},
  };
  for (const auto& [name, bytes] : cases) {
    auto p = DecodeLegacyJsonProfile("bob", bytes);
    EXPECT_EQ(p.status().code(), absl::StatusCode::kDataLoss) << name << ": " << p.status();
    EXPECT_TRUE(absl::StrContains(p.status().message(), "\"bob\"")) << name << ": " << p.status();
  }
}

// ---- What the last release wrote: testdata/release_stores/ --------------------------------

std::string FixturePath(const std::string& name) {
  return std::string(TRANSMOMO_RELEASE_STORES_DIR) + "/" + name;
}

std::string ReadFixture(const std::string& name) {
  std::ifstream in(FixturePath(name), std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The profiles the fixtures hold (release_profiles.h), with the packed keypoints they were
// written with.
std::vector<ActorProfile> ExpectedReleaseProfiles() {
  auto packed = PackKeypoints(testing::ReleaseKeypoints(96), 96);
  EXPECT_TRUE(packed.ok()) << packed.status();
  return testing::ReleaseProfiles(packed.ok() ? *packed : "");
}

void ExpectSameProfiles(const std::vector<ActorProfile>& got,
                        const std::vector<ActorProfile>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i], want[i]) << want[i].id;
    ASSERT_EQ(got[i].codes.body.size(), want[i].codes.body.size());
    EXPECT_EQ(std::memcmp(got[i].codes.body.data(), want[i].codes.body.data(),
                          want[i].codes.body.size() * 4),
              0);
  }
}

// The last release's database opens: every profile comes back whole (every field, bit for bit),
// its table is moved into the current one, and the file reopens and takes writes as any other.
TEST(ReleaseStoresTest, SqliteDatabaseOfTheLastReleaseReadsBackWhole) {
  const std::string path = testing::MakeTempDir("release-sqlite") + "/profiles.db";
  std::filesystem::copy_file(FixturePath("profiles.db"), path);
  const std::vector<ActorProfile> want = ExpectedReleaseProfiles();
  ASSERT_FALSE(want[0].keypoints.empty());
  for (int open = 0; open < 2; ++open) {
    auto store = OpenSqliteProfileStore(path);
    ASSERT_TRUE(store.ok()) << store.status();
    auto listed = (*store)->List("", 10);
    ASSERT_TRUE(listed.ok()) << listed.status();
    ExpectSameProfiles(*listed, want);
    for (const ActorProfile& p : want) EXPECT_EQ(*(*store)->Get(p.id), p);
    if (open == 0) {
      // A conditional replace checks the version the moved row kept.
      ActorProfile newer = want[1];
      newer.model_version = "next";
      EXPECT_TRUE((*store)->Replace(newer, {want[1].model_version, want[1].created_unix_ms}).ok());
      EXPECT_EQ((*store)->Replace(newer, {want[1].model_version, want[1].created_unix_ms}).code(),
                absl::StatusCode::kAborted);
      ASSERT_TRUE((*store)->Replace(want[1], {"next", want[1].created_unix_ms}).ok());
    }
  }
  EXPECT_EQ(*testing::QueryColumn(path, "SELECT name FROM sqlite_master WHERE type = 'table'"),
            std::vector<std::string>{"stored_profiles"});
}

// A damaged row of an older table: the database does not open, the error names the actor and
// says nothing was changed, and the older table is still there whole.
TEST(ReleaseStoresTest, ADamagedRowOfTheLastReleaseStopsTheMoveAndChangesNothing) {
  const std::string path = testing::MakeTempDir("release-damaged") + "/profiles.db";
  std::filesystem::copy_file(FixturePath("profiles.db"), path);
  ASSERT_TRUE(
      testing::ExecSql(path, "UPDATE actor_profiles SET view = x'0102' WHERE id = 'old-timer'")
          .ok());
  auto store = OpenSqliteProfileStore(path);
  ASSERT_EQ(store.status().code(), absl::StatusCode::kDataLoss) << store.status();
  EXPECT_TRUE(absl::StrContains(store.status().message(), "\"old-timer\"")) << store.status();
  EXPECT_TRUE(absl::StrContains(store.status().message(), "the database is unchanged"))
      << store.status();
  EXPECT_EQ(*testing::QueryColumn(path, "SELECT count(*) FROM actor_profiles"),
            std::vector<std::string>{"2"});
}

// The Redis store against a throw-away redis-server (skipped without one).
class RedisStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveRedis()) GTEST_SKIP() << kNoRedis;
    auto r = testing::RedisTestServer::Start();
    ASSERT_TRUE(r.ok()) << r.status();
    redis_ = *std::move(r);
  }
  // A "replica": its own store instance (connection pool) on the same Redis.
  std::unique_ptr<ProfileStore> Replica(absl::Duration timeout = absl::Seconds(1)) {
    auto s = OpenRedisProfileStore(LocalRedis(redis_->port(), timeout));
    EXPECT_TRUE(s.ok()) << s.status();
    return s.ok() ? *std::move(s) : nullptr;
  }
  std::string Address() const { return absl::StrCat("127.0.0.1:", redis_->port()); }
  std::vector<std::string> Redis(const std::vector<std::string>& args) {
    auto r = redis_->Command(args);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.ok() ? *r : std::vector<std::string>{};
  }

  std::unique_ptr<testing::RedisTestServer> redis_;
};

TEST_F(RedisStoreTest, ReplicasSeeEachOthersWrites) {
  auto one = Replica(), two = Replica();
  ASSERT_TRUE(one && two);
  ASSERT_TRUE(one->Put(Profile("a", 1), false, nullptr).ok());
  auto a = two->Get("a");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(*a, Profile("a", 1));
  EXPECT_EQ(two->Put(Profile("a", 2), false, nullptr).code(), absl::StatusCode::kAlreadyExists);
  bool replaced = false;
  ASSERT_TRUE(two->Put(Profile("a", 3), true, &replaced).ok());
  EXPECT_TRUE(replaced);
  EXPECT_EQ(one->Get("a")->codes.body[0], 3);
  ASSERT_TRUE(two->Put(Profile("b", 4), false, &replaced).ok());
  EXPECT_FALSE(replaced);
  auto rows = one->List("", 10);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[1], Profile("b", 4));
  ASSERT_TRUE(one->Delete("b").ok());
  EXPECT_EQ(two->Get("b").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(two->Delete("b").code(), absl::StatusCode::kNotFound);
  // The data model: one value key per profile and the id index.
  EXPECT_EQ(Redis({"EXISTS", "transmomo:profile:a"}), std::vector<std::string>{"1"});
  EXPECT_EQ(Redis({"ZRANGE", "transmomo:ids", "0", "-1", "WITHSCORES"}),
            (std::vector<std::string>{"a", "0"}));
  EXPECT_EQ(Redis({"EXISTS", "transmomo:profile:b"}), std::vector<std::string>{"0"});
}

// The documented bound, both sides of it: a replica's cache may serve a profile that another
// replica replaced or deleted, but never `ttl` or more after the change.
TEST_F(RedisStoreTest, ACachedReplicaServesAnotherOnesChangeForLessThanTheTtl) {
  FakeClock clock;
  const absl::Duration ttl = absl::Seconds(2);
  auto one = NewCachedProfileStore(Replica(), 16, ttl, clock.Fn());
  auto two = NewCachedProfileStore(Replica(), 16, ttl, clock.Fn());
  ASSERT_TRUE(one->Put(Profile("a", 1), false, nullptr).ok());
  EXPECT_EQ(two->Get("a")->codes.body[0], 1);  // two caches it now

  clock.now += absl::Milliseconds(500);
  ASSERT_TRUE(one->Put(Profile("a", 2), true, nullptr).ok());  // the change
  EXPECT_EQ(one->Get("a")->codes.body[0], 2);                  // its own write, at once
  clock.now += ttl - absl::Milliseconds(501);
  EXPECT_EQ(two->Get("a")->codes.body[0], 1);  // stale, within the bound
  clock.now += absl::Milliseconds(1);
  EXPECT_EQ(two->Get("a")->codes.body[0], 2);  // ttl after two cached it (< ttl after the change)

  clock.now += absl::Seconds(10);
  EXPECT_EQ(two->Get("a")->codes.body[0], 2);  // cached again, now
  ASSERT_TRUE(one->Delete("a").ok());          // the change, at the same moment
  EXPECT_EQ(one->Get("a").status().code(), absl::StatusCode::kNotFound);
  clock.now += ttl - absl::Milliseconds(1);
  EXPECT_TRUE(two->Get("a").ok());  // still served: the staleness the bound allows
  auto rows = two->List("", 10);    // List always asks Redis
  ASSERT_TRUE(rows.ok()) << rows.status();
  EXPECT_TRUE(rows->empty());
  clock.now += absl::Milliseconds(1);
  EXPECT_EQ(two->Get("a").status().code(), absl::StatusCode::kNotFound);  // ttl after the delete
}

TEST_F(RedisStoreTest, OpenProfileStoreGivesRedisACacheWithTheDefaultTtl) {
  auto cached = OpenProfileStore(RedisSpec(redis_->port()));
  ASSERT_TRUE(cached.ok()) << cached.status();
  EXPECT_EQ((*cached)->Describe(),
            absl::StrCat("redis:", Address(),
                         "/transmomo (LRU cache of 256 profiles, each served "
                         "for at most 2s)"));
  auto uncached = OpenProfileStore(RedisSpec(redis_->port()), 256, absl::ZeroDuration());
  ASSERT_TRUE(uncached.ok());
  EXPECT_EQ((*uncached)->Describe(), absl::StrCat("redis:", Address(), "/transmomo"));
}

TEST_F(RedisStoreTest, KeyPrefixesSeparateStoresOnOneRedis) {
  auto alpha = OpenProfileStore(absl::StrCat("redis:127.0.0.1:", redis_->port(), "/alpha"));
  auto beta = OpenProfileStore(absl::StrCat("redis://127.0.0.1:", redis_->port(), "/beta"));
  ASSERT_TRUE(alpha.ok() && beta.ok());
  ASSERT_TRUE((*alpha)->Put(Profile("a", 1), false, nullptr).ok());
  EXPECT_EQ((*beta)->Get("a").status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE((*beta)->List("", 10)->empty());
  ASSERT_TRUE((*beta)->Put(Profile("a", 2), false, nullptr).ok());
  EXPECT_EQ((*alpha)->Get("a")->codes.body[0], 1);
  EXPECT_EQ(Redis({"ZRANGE", "alpha:ids", "0", "-1"}), std::vector<std::string>{"a"});
  EXPECT_EQ(Redis({"EXISTS", "beta:profile:a"}), std::vector<std::string>{"1"});
}

// Put with overwrite = false is one atomic check-and-set, and Delete one atomic step, across
// replicas: of many racing creates exactly one wins, of many racing deletes exactly one
// succeeds, and the id index always matches the values.
TEST_F(RedisStoreTest, RacingCreatesAndDeletesThroughTwoReplicasAreAtomic) {
  auto one = Replica(), two = Replica();
  ASSERT_TRUE(one && two);
  constexpr int kIds = 20, kThreads = 6;
  auto id_of = [](int k) { return absl::StrCat("id", k); };
  std::vector<std::atomic<int>> wins(kIds), winner(kIds);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      ProfileStore* store = t % 2 ? one.get() : two.get();
      for (int k = 0; k < kIds; ++k) {
        auto s = store->Put(Profile(id_of(k), static_cast<float>(t)), false, nullptr);
        if (s.ok()) {
          wins[k].fetch_add(1);
          winner[k] = t;
        } else {
          EXPECT_EQ(s.code(), absl::StatusCode::kAlreadyExists) << s;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < kIds; ++k) {
    EXPECT_EQ(wins[k].load(), 1) << id_of(k);
    EXPECT_EQ(one->Get(id_of(k))->codes.body[0], static_cast<float>(winner[k].load())) << id_of(k);
  }
  EXPECT_EQ(Redis({"ZCARD", "transmomo:ids"}), std::vector<std::string>{"20"});
  EXPECT_EQ(Redis({"KEYS", "transmomo:profile:*"}).size(), 20u);

  threads.clear();
  std::vector<std::atomic<int>> deletes(kIds);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      ProfileStore* store = t % 2 ? one.get() : two.get();
      for (int k = 0; k < kIds; ++k) {
        auto s = store->Delete(id_of(k));
        if (s.ok()) {
          deletes[k].fetch_add(1);
        } else {
          EXPECT_EQ(s.code(), absl::StatusCode::kNotFound) << s;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < kIds; ++k) EXPECT_EQ(deletes[k].load(), 1) << id_of(k);
  EXPECT_EQ(Redis({"ZCARD", "transmomo:ids"}), std::vector<std::string>{"0"});
  EXPECT_TRUE(Redis({"KEYS", "transmomo:*"}).empty());
}

// Redis killed: every call is UNAVAILABLE naming the address, promptly; Redis back on the same
// port: the same store instance works again, without being reopened.
TEST_F(RedisStoreTest, UnavailableWhileRedisIsDownThenWorksAgainWithoutReopening) {
  const absl::Duration timeout = absl::Seconds(1);
  auto store = Replica(timeout);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->Put(Profile("a", 1), false, nullptr).ok());
  ASSERT_TRUE(store->Get("a").ok());
  redis_->Kill();
  auto expect_unavailable = [&](const absl::Status& s, const char* op) {
    EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << op << ": " << s;
    EXPECT_TRUE(absl::StrContains(s.message(), Address())) << op << ": " << s;
  };
  for (int round = 0; round < 2; ++round) {
    absl::Time start = absl::Now();
    expect_unavailable(store->Get("a").status(), "get");
    expect_unavailable(store->Put(Profile("b", 2), false, nullptr), "put");
    expect_unavailable(store->List("", 10).status(), "list");
    expect_unavailable(store->Delete("a"), "delete");
    EXPECT_LT(absl::Now() - start, timeout + absl::Milliseconds(500));
  }

  ASSERT_TRUE(redis_->Restart().ok());
  // The new server is empty (no persistence in the test): the old profile is gone.
  EXPECT_EQ(store->Get("a").status().code(), absl::StatusCode::kNotFound);
  ASSERT_TRUE(store->Put(Profile("b", 2), false, nullptr).ok());
  EXPECT_EQ(store->Get("b")->codes.body[0], 2);
  EXPECT_EQ(store->List("", 10)->size(), 1u);

  // Restarted with no call in between: the idle connection to the old server is noticed and
  // dropped, so not even the first call after the restart fails.
  ASSERT_TRUE(redis_->Restart().ok());
  EXPECT_EQ(store->Get("b").status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store->Put(Profile("c", 3), false, nullptr).ok());
}

// A Redis that accepts connections but never answers (stopped): UNAVAILABLE after the timeout,
// not a hang; once it answers again, so does the store.
TEST_F(RedisStoreTest, AHungRedisIsUnavailableAfterTheTimeout) {
  const absl::Duration timeout = absl::Milliseconds(300);
  auto store = Replica(timeout);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->Put(Profile("a", 1), false, nullptr).ok());
  redis_->Pause();
  for (const char* op : {"get", "list"}) {
    const absl::Time start = absl::Now();
    const absl::Status s = op[0] == 'g' ? store->Get("a").status() : store->List("", 5).status();
    const absl::Duration took = absl::Now() - start;
    EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << op << ": " << s;
    EXPECT_TRUE(absl::StrContains(s.message(), Address())) << s;
    EXPECT_TRUE(absl::StrContains(s.message(), "no answer within 300ms")) << s;
    EXPECT_GE(took, timeout - absl::Milliseconds(50)) << op;
    EXPECT_LT(took, timeout + absl::Seconds(1)) << op;
  }
  redis_->Resume();
  auto a = store->Get("a");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(*a, Profile("a", 1));
}

TEST_F(RedisStoreTest, OpeningFailsWhenRedisIsDown) {
  const std::string spec = RedisSpec(redis_->port());
  redis_->Kill();
  const absl::Time start = absl::Now();
  auto store = OpenProfileStore(spec);
  EXPECT_LT(absl::Now() - start, absl::Seconds(3));
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), absl::StatusCode::kUnavailable) << store.status();
  EXPECT_TRUE(absl::StrContains(store.status().message(), Address())) << store.status();
}

// Values damaged behind the store's back are DATA_LOSS naming the actor, never a crash or a
// profile with the wrong number of codes.
TEST_F(RedisStoreTest, DamagedValuesAreDataLoss) {
  auto store = Replica();
  ASSERT_TRUE(store);
  for (const char* id : {"garbage", "short-body", "list-value", "other-id", "fine"}) {
    ASSERT_TRUE(store->Put(Profile(id, 1), false, nullptr).ok()) << id;
  }
  Redis({"SET", "transmomo:profile:garbage", "\x01\x02 not a profile"});  // read as older JSON
  Redis({"HSET", "transmomo:profile:short-body", "profile", "\x0a\x0ashort-body\x15"});
  Redis({"DEL", "transmomo:profile:list-value"});
  Redis({"RPUSH", "transmomo:profile:list-value", "x"});
  Redis({"HSET", "transmomo:profile:other-id", "profile", *EncodeProfile(Profile("fine", 1))});
  for (const char* id : {"garbage", "short-body", "list-value", "other-id"}) {
    auto p = store->Get(id);
    EXPECT_EQ(p.status().code(), absl::StatusCode::kDataLoss) << id << ": " << p.status();
    EXPECT_TRUE(absl::StrContains(p.status().message(), absl::StrCat("\"", id, "\"")))
        << p.status();
  }
  EXPECT_TRUE(store->Get("fine").ok());
  auto first = store->List("", 1);  // "fine" sorts first
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ((*first)[0].id, "fine");
  auto rest = store->List("fine", 10);
  EXPECT_EQ(rest.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_TRUE(absl::StrContains(rest.status().message(), "\"garbage\"")) << rest.status();

  // A value deleted by hand but still indexed: Get says NOT_FOUND, List DATA_LOSS, and Delete
  // repairs the index.
  Redis({"DEL", "transmomo:profile:fine"});
  EXPECT_EQ(store->Get("fine").status().code(), absl::StatusCode::kNotFound);
  auto listed = store->List("", 1);
  EXPECT_EQ(listed.status().code(), absl::StatusCode::kDataLoss) << listed.status();
  EXPECT_TRUE(absl::StrContains(listed.status().message(), "\"fine\"")) << listed.status();
  EXPECT_EQ(store->Delete("fine").code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(Redis({"ZSCORE", "transmomo:ids", "fine"}), std::vector<std::string>{"(nil)"});
  // Damaged values can be replaced or deleted like any other.
  EXPECT_TRUE(store->Put(Profile("garbage", 2), true, nullptr).ok());
  EXPECT_EQ(store->Get("garbage")->codes.body[0], 2);
  EXPECT_TRUE(store->Delete("list-value").ok());
}

// The values the last release wrote (JSON strings, testdata/release_stores/) read back whole, a
// conditional replace checks the version they hold, and what replaces them is the current form.
TEST_F(RedisStoreTest, ValuesOfTheLastReleaseReadBackWhole) {
  auto store = Replica();
  ASSERT_TRUE(store);
  const std::vector<ActorProfile> want = ExpectedReleaseProfiles();
  for (const ActorProfile& p : want) {
    std::string file = "redis-" + p.id + ".json";
    std::replace(file.begin(), file.end(), '/', '_');
    const std::string value = ReadFixture(file);
    ASSERT_FALSE(value.empty()) << file;
    // What the last release's Put wrote: the value, and the id in the index.
    Redis({"SET", "transmomo:profile:" + p.id, value});
    Redis({"ZADD", "transmomo:ids", "0", p.id});
  }
  auto listed = store->List("", 10);
  ASSERT_TRUE(listed.ok()) << listed.status();
  ExpectSameProfiles(*listed, want);
  for (const ActorProfile& p : want) EXPECT_EQ(*store->Get(p.id), p);

  const ActorProfile& old = want[1];
  EXPECT_EQ(store->Put(old, /*overwrite=*/false, nullptr).code(), absl::StatusCode::kAlreadyExists);
  ActorProfile newer = old;
  newer.model_version = "next";
  EXPECT_EQ(store->Replace(newer, {"other", old.created_unix_ms}).code(),
            absl::StatusCode::kAborted);
  EXPECT_EQ(store->Replace(newer, {old.model_version, old.created_unix_ms + 1}).code(),
            absl::StatusCode::kAborted);
  ASSERT_TRUE(store->Replace(newer, {old.model_version, old.created_unix_ms}).ok());
  EXPECT_EQ(Redis({"TYPE", "transmomo:profile:" + old.id}), std::vector<std::string>{"hash"});
  EXPECT_EQ(*store->Get(old.id), newer);
  EXPECT_EQ(store->Replace(newer, {old.model_version, old.created_unix_ms}).code(),
            absl::StatusCode::kAborted);
  EXPECT_TRUE(store->Replace(old, {"next", old.created_unix_ms}).ok());
  EXPECT_EQ(*store->Get(old.id), old);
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
