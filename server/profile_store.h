// The actor profile store interface, and OpenProfileStore for a `--store` spec:
// "memory" (in-process, lost at exit) or "sqlite:PATH" (durable, embedded), the durable one with
// an LRU cache in front. Implementations are thread-safe; every write is atomic.
#ifndef TRANSMOMO_SERVER_PROFILE_STORE_H_
#define TRANSMOMO_SERVER_PROFILE_STORE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/actor_profile.h"

namespace transmomo::server {

class ProfileStore {
 public:
  virtual ~ProfileStore() = default;

  // NOT_FOUND for an unknown id.
  virtual absl::StatusOr<ActorProfile> Get(absl::string_view id) = 0;
  // Stores the profile under profile.id. ALREADY_EXISTS if the id exists and !overwrite.
  // *replaced (optional) tells whether an existing profile was overwritten.
  virtual absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) = 0;
  // NOT_FOUND for an unknown id.
  virtual absl::Status Delete(absl::string_view id) = 0;
  // Up to `limit` profiles with ids strictly after `after_id` (byte order), ascending.
  virtual absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) = 0;
  // For logs: "memory", "sqlite:PATH".
  virtual std::string Describe() const = 0;
};

std::unique_ptr<ProfileStore> NewMemoryProfileStore();
// Opens (creating if needed) an SQLite database file.
absl::StatusOr<std::unique_ptr<ProfileStore>> OpenSqliteProfileStore(const std::string& path);
// An LRU cache of `capacity` profiles in front of `backing` (writes go through, then update it).
std::unique_ptr<ProfileStore> NewCachedProfileStore(std::unique_ptr<ProfileStore> backing,
                                                    size_t capacity);

// "memory" | "sqlite:PATH"; sqlite stores get an LRU cache of `cache_capacity` profiles.
absl::StatusOr<std::unique_ptr<ProfileStore>> OpenProfileStore(absl::string_view spec,
                                                               size_t cache_capacity = 256);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_PROFILE_STORE_H_
