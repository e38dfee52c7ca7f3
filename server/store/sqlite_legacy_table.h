// The table in which SQLite profile stores kept actor profiles before the serialized profile
// (profile_codec.h): actor_profiles, one column per field (codes as float32 BLOBs in host byte
// order; limb_lengths, lift, keypoints and hand_size NULL where a profile had none, and absent
// from databases made before them). The SQLite store moves its rows into its current table when
// it opens such a database.
#ifndef TRANSMOMO_SERVER_STORE_SQLITE_LEGACY_TABLE_H_
#define TRANSMOMO_SERVER_STORE_SQLITE_LEGACY_TABLE_H_

#include <sqlite3.h>

#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "server/types/actor_profile.h"

namespace transmomo::server {

inline constexpr char kLegacyProfileTable[] = "actor_profiles";

// Every profile of the legacy table, in id order; nullopt when `db` has no such table.
// DATA_LOSS naming the actor for a row that is not a profile; INTERNAL for an SQLite error.
absl::StatusOr<std::optional<std::vector<ActorProfile>>> ReadLegacyProfiles(sqlite3* db);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_SQLITE_LEGACY_TABLE_H_
