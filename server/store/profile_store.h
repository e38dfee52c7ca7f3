// The actor profile store interface, and OpenProfileStore for a `--store` spec:
// "memory" (in-process, lost at exit), "sqlite:PATH" (durable, embedded) or
// "redis:HOST:PORT[/PREFIX]" (durable, shared by many server replicas), the durable ones with an
// LRU cache in front (with a bounded staleness for Redis, see NewCachedProfileStore).
// Every store keeps a profile as the same bytes, one StoredProfile message (profile_codec.h).
// Implementations are thread-safe; every write is atomic.
#ifndef TRANSMOMO_SERVER_STORE_PROFILE_STORE_H_
#define TRANSMOMO_SERVER_STORE_PROFILE_STORE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "server/types/actor_profile.h"

namespace transmomo::server {

// What an LRU cache in front of a store did since it was made (for monitoring).
struct ProfileCacheStats {
  int64_t hits = 0;       // Gets served from the cache
  int64_t misses = 0;     // Gets that read the backing store (an expired entry is a miss)
  int64_t evictions = 0;  // entries dropped to stay within the capacity
};

// The stored profile a conditional write (ProfileStore::Replace) expects to find under its id.
struct StoredVersion {
  std::string model_version;
  int64_t created_unix_ms = 0;
};

class ProfileStore {
 public:
  virtual ~ProfileStore() = default;

  // NOT_FOUND for an unknown id.
  virtual absl::StatusOr<ActorProfile> Get(absl::string_view id) = 0;
  // Stores the profile under profile.id. ALREADY_EXISTS if the id exists and !overwrite.
  // *replaced (optional) tells whether an existing profile was overwritten.
  virtual absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) = 0;
  // Stores `profile` over the one under profile.id only while that one is still `expected` (the
  // same model version and creation time), atomically against every other write (from any
  // replica): ABORTED, with nothing written, when the profile was re-created or deleted since it
  // was read. For writes made from a profile read earlier, such as a re-encode for a new model.
  virtual absl::Status Replace(const ActorProfile& profile, const StoredVersion& expected) = 0;
  // NOT_FOUND for an unknown id.
  virtual absl::Status Delete(absl::string_view id) = 0;
  // Up to `limit` profiles with ids strictly after `after_id` (byte order), ascending.
  virtual absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) = 0;
  // For logs: "memory", "sqlite:PATH", "redis:HOST:PORT/PREFIX".
  virtual std::string Describe() const = 0;
  // The cache's figures for a cached store (NewCachedProfileStore); nullopt without a cache.
  virtual std::optional<ProfileCacheStats> cache_stats() const { return std::nullopt; }
};

std::unique_ptr<ProfileStore> NewMemoryProfileStore();
// Opens (creating if needed) an SQLite database file; one of an older release has its profiles
// moved into the current table first (sqlite_profile_store.cc), and DATA_LOSS naming the actor,
// with the file unchanged, when one of them is damaged.
absl::StatusOr<std::unique_ptr<ProfileStore>> OpenSqliteProfileStore(const std::string& path);

// A Redis server holding the profiles of every replica that names it.
//
// Keys: PREFIX:profile:ID holds one profile, a hash of its StoredProfile bytes (profile_codec.h)
// beside the model version and creation time Replace checks (or, written by an older release,
// the JSON string of legacy_json_profile.h, read as it is), and the sorted set
// PREFIX:ids every id (all scores 0, so List walks it in byte order). Put and Delete are each one
// Lua script, so the value and its index entry change together and a refused overwrite is
// refused even against another replica writing at the same moment.
//
// Failures: Redis down, unreachable or not answering within `timeout` gives UNAVAILABLE naming
// the address (a write that timed out may still be applied once Redis answers again); the next
// call connects anew, so the store recovers by itself when Redis is back. A value that cannot be
// read as a profile gives DATA_LOSS naming the id. Standalone Redis only (no Cluster, no AUTH).
struct RedisStoreOptions {
  std::string host;
  int port = 6379;
  std::string prefix = "transmomo";
  absl::Duration timeout = absl::Seconds(2);  // connecting, and each command's send and reply
  size_t max_idle_connections = 4;            // kept open between calls (more may be in use)
};
// "redis:HOST:PORT", "redis://HOST:PORT", either optionally followed by "/PREFIX" (default
// "transmomo"); an IPv6 HOST goes in brackets: "redis:[::1]:6379". INVALID_ARGUMENT otherwise.
absl::StatusOr<RedisStoreOptions> ParseRedisSpec(absl::string_view spec);
// Connects and PINGs once: UNAVAILABLE (naming the address) if Redis does not answer, so a
// server never starts against a Redis it cannot reach.
absl::StatusOr<std::unique_ptr<ProfileStore>> OpenRedisProfileStore(
    const RedisStoreOptions& options);

// An LRU cache of `capacity` profiles in front of `backing` (writes go through, then update it;
// List always asks `backing`). Each entry is served for at most `ttl` after it was read from (or
// written to) `backing`, measured with `clock`; then it is read again.
//
// The staleness bound: when the backing store is shared (Redis and several replicas), a profile
// deleted or replaced through another replica is not served by this one more than `ttl` after
// the change (before that, this replica may still serve its cached copy). Writes through this
// store are seen by its own reads at once. With ttl = absl::InfiniteDuration() entries stay until
// evicted: right only when no one else writes to `backing` (one server on an SQLite file).
std::unique_ptr<ProfileStore> NewCachedProfileStore(std::unique_ptr<ProfileStore> backing,
                                                    size_t capacity, absl::Duration ttl,
                                                    std::function<absl::Time()> clock = absl::Now);

// The cache TTL that OpenProfileStore gives a Redis store unless told otherwise.
inline constexpr absl::Duration kDefaultRedisCacheTtl = absl::Milliseconds(2000);

// "memory" | "sqlite:PATH" | "redis:HOST:PORT[/PREFIX]" (see ParseRedisSpec). The durable stores
// get an LRU cache of `cache_capacity` profiles whose entries live `cache_ttl`; unset, that is
// forever for SQLite and kDefaultRedisCacheTtl for Redis. A capacity or TTL of 0: no cache.
absl::StatusOr<std::unique_ptr<ProfileStore>> OpenProfileStore(
    absl::string_view spec, size_t cache_capacity = 256,
    std::optional<absl::Duration> cache_ttl = std::nullopt);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_PROFILE_STORE_H_
