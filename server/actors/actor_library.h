// The actor RPCs' logic on plain C++ types, without gRPC or protobuf: actor profiles in the
// caller's namespace (tenant) of a ProfileStore, for CreateActor, GetActor, ListActors,
// DeleteActor and the actor targets of Retarget and RenderView.
//
// Namespaces: a tenant's actor "ID" is stored under "TENANT/ID" (store/actor_id.h); the tenant
// "" (no authentication) stores ids as they are and never sees namespaced ones. No operation
// reaches another namespace, and no message names one: a store's message about "TENANT/ID"
// reads "ID", so another tenant's actor is NOT_FOUND exactly like an id that never existed.
// Every error names the request field it concerns ("actor_id: ...").
#ifndef TRANSMOMO_SERVER_ACTORS_ACTOR_LIBRARY_H_
#define TRANSMOMO_SERVER_ACTORS_ACTOR_LIBRARY_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/store/profile_store.h"
#include "server/types/actor_profile.h"
#include "server/types/clip.h"

namespace transmomo::server {

// `s` with its message prefixed by the field it concerns, keeping its code and payloads.
absl::Status WithField(const absl::Status& s, absl::string_view field);

// DATA_LOSS naming the actor (and `field`) when a stored profile's codes, lift geometry,
// placement or frame cannot be used as they are (a damaged store).
absl::Status CheckStoredProfile(const ActorProfile& p, absl::string_view field);

class ActorLibrary {
 public:
  // Makes a profile's codes again from the cleaned clip it was made from, with this server's
  // model, as CreateActor makes them (handlers/actor_encoding.h), within the deadline and
  // cancellation of the call that needs it.
  using Reencoder = std::function<absl::StatusOr<Codes>(const PreparedClip& clip)>;

  // `store` must outlive the library. `model_version`: the codes this server can use.
  // Page sizes of List: 0 asks for `default_page_size`, at most `max_page_size`.
  ActorLibrary(ProfileStore* store, std::string model_version, int default_page_size,
               int max_page_size);

  // Stores the profile of actor `id` made from `codes` (an Encode of CodeSet::kProfile of a
  // `frames`-frame clip), replacing an existing one only with `overwrite`
  // (*replaced says which). `keypoints`: that clip's cleaned keypoints, packed
  // (store/keypoint_pack.h), kept so that another model version can make the profile again.
  // Returns it under the caller's id.
  absl::StatusOr<ActorProfile> Create(const std::string& tenant, const std::string& id,
                                      const Codes& codes, int64_t frames, bool overwrite,
                                      bool* replaced, std::string keypoints = {});
  // The stored profile as it is (any model version), under the caller's id.
  absl::StatusOr<ActorProfile> Get(const std::string& tenant, const std::string& id) const;
  // The profile of a retarget target (`field` names it in errors). A profile made by another
  // model version, or without the lifted methods' limb lengths and lift geometry, is made
  // again from its stored keypoints with `reencode` (logged, counted in reencoded()) and
  // stored so, over the very profile it was made from (ProfileStore::Replace: one re-created
  // or deleted meanwhile stays as it is; a failed store is logged; the call is served).
  // FAILED_PRECONDITION when another model version made it and it cannot be made again (no
  // keypoints: stored by an older server; no `reencode`); DATA_LOSS when it is damaged; the
  // Reencoder's errors (its deadline, its cancellation) naming the field and the actor.
  absl::StatusOr<ActorProfile> LoadUsable(const std::string& tenant, const std::string& id,
                                          const std::string& field,
                                          const Reencoder& reencode = {}) const;
  absl::Status Delete(const std::string& tenant, const std::string& id);

  struct Page {
    std::vector<ActorProfile> actors;  // in id order, under the caller's ids
    std::string next_page_token;       // "" after the last page
  };
  // One page of the tenant's actors, after the one `page_token` names ("" = from the first).
  absl::StatusOr<Page> List(const std::string& tenant, int page_size,
                            const std::string& page_token) const;

  const std::string& model_version() const { return model_version_; }
  // Profiles LoadUsable has made again since the library was made.
  int64_t reencoded() const { return reencoded_.load(); }

 private:
  // Up to `size` profiles after the actor id `after`; *more tells whether another page follows.
  absl::StatusOr<std::vector<ActorProfile>> ListAfter(const std::string& tenant,
                                                      const std::string& after, int size,
                                                      bool* more) const;

  // `p` (stored as `store_id`, the caller's `id`) made again with `reencode` and stored; errors
  // name `field` and `id`.
  absl::StatusOr<ActorProfile> Reencode(ActorProfile p, const std::string& store_id,
                                        const std::string& id, const std::string& field,
                                        const Reencoder& reencode) const;

  ProfileStore* store_;
  const std::string model_version_;
  const int default_page_size_, max_page_size_;
  mutable std::atomic<int64_t> reencoded_{0};
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_ACTORS_ACTOR_LIBRARY_H_
