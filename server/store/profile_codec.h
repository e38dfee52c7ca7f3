// An actor profile as bytes: the one serialized form that every profile store keeps, a
// transmomo.store.v1.StoredProfile (proto/transmomo/store/v1/stored_profile.proto) in proto3
// binary. Codes and lengths are float32 and come back bit for bit.
#ifndef TRANSMOMO_SERVER_STORE_PROFILE_CODEC_H_
#define TRANSMOMO_SERVER_STORE_PROFILE_CODEC_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/types/actor_profile.h"

namespace transmomo::server {

// OK for a profile a store may hold; INVALID_ARGUMENT naming the actor and what is wrong for
// any other: codes of the wrong size, limb lengths neither absent nor 8 finite values, lift
// geometry neither absent nor 8 + 8 finite values, a non-finite placement or fps, a negative or
// non-finite hand size.
absl::Status CheckStorable(const ActorProfile& profile);

// The stored bytes of `profile`; CheckStorable's errors.
absl::StatusOr<std::string> EncodeProfile(const ActorProfile& profile);

// The profile stored under `id`. DATA_LOSS naming `id` for anything else: bytes that are not a
// StoredProfile, another id, codes, limb lengths or lift geometry of the wrong size, a negative
// hand size.
absl::StatusOr<ActorProfile> DecodeProfile(absl::string_view id, absl::string_view bytes);

// The DATA_LOSS status of a damaged stored profile: "the stored profile of actor "ID" is corrupt:
// WHAT".
absl::Status CorruptProfile(absl::string_view id, absl::string_view what);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_PROFILE_CODEC_H_
