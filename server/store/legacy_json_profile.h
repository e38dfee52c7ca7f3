// The actor profile values that Redis stores held before the serialized profile
// (profile_codec.h): a JSON object that says what it is and in which format version,
//   {"format": "transmomo.actor_profile", "version": 1, "id": "bob",
//    "body_f32le": "<base64>", "view_f32le": "<base64>",
//    "placement": {"scale": 300.5, "start_x": 12.25, "start_y": -3},
//    "width": 1280, "height": 720, "fps": 29.97, "frames": 77,
//    "created_unix_ms": 1700000000123, "model_version": "m1",
//    "limb_lengths_f32le": "<base64>", "lift": {...}, "keypoints_b64": "<base64>",
//    "hand_size": 41.5}
// with the codes as float32 little-endian bytes in base64. "limb_lengths_f32le", "lift",
// "keypoints_b64" and "hand_size" may be absent (a profile without them). Read only: the Redis
// store reads such values where it finds them and writes every profile as StoredProfile bytes.
#ifndef TRANSMOMO_SERVER_STORE_LEGACY_JSON_PROFILE_H_
#define TRANSMOMO_SERVER_STORE_LEGACY_JSON_PROFILE_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/types/actor_profile.h"

namespace transmomo::server {

// The profile such a value holds for `id`. DATA_LOSS naming `id` for anything else: not JSON,
// another format or version, a missing or mistyped field, codes or limb lengths of the wrong
// size, another id.
absl::StatusOr<ActorProfile> DecodeLegacyJsonProfile(absl::string_view id, absl::string_view bytes);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_LEGACY_JSON_PROFILE_H_
