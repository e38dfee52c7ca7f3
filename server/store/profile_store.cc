// OpenProfileStore: a `--store` spec to a store, with the LRU cache and its TTL defaults; see
// profile_store.h.
#include "server/store/profile_store.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace transmomo::server {
namespace {

std::unique_ptr<ProfileStore> WithCache(std::unique_ptr<ProfileStore> store, size_t capacity,
                                        absl::Duration ttl) {
  if (capacity == 0 || ttl <= absl::ZeroDuration()) return store;
  return NewCachedProfileStore(std::move(store), capacity, ttl);
}

}  // namespace

absl::StatusOr<std::unique_ptr<ProfileStore>> OpenProfileStore(
    absl::string_view spec, size_t cache_capacity, std::optional<absl::Duration> cache_ttl) {
  if (spec == "memory") return NewMemoryProfileStore();
  constexpr absl::string_view kSqlite = "sqlite:";
  if (absl::StartsWith(spec, kSqlite) && spec.size() > kSqlite.size()) {
    auto store = OpenSqliteProfileStore(std::string(spec.substr(kSqlite.size())));
    if (!store.ok()) return store.status();
    // One server per file: nothing changes the file behind the cache's back.
    return WithCache(*std::move(store), cache_capacity,
                     cache_ttl.value_or(absl::InfiniteDuration()));
  }
  if (absl::StartsWith(spec, "redis:")) {
    auto options = ParseRedisSpec(spec);
    if (!options.ok()) return options.status();
    auto store = OpenRedisProfileStore(*options);
    if (!store.ok()) return store.status();
    // Other replicas write to the same Redis: cached entries must expire.
    return WithCache(*std::move(store), cache_capacity, cache_ttl.value_or(kDefaultRedisCacheTtl));
  }
  return absl::InvalidArgumentError(
      absl::StrCat("--store: \"", spec,
                   "\" is neither \"memory\", \"sqlite:PATH\" nor \"redis:HOST:PORT[/PREFIX]\""));
}

}  // namespace transmomo::server
