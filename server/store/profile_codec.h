// An actor profile as bytes for stores that keep opaque values (Redis): a JSON object that says
// what it is and in which format version,
//   {"format": "transmomo.actor_profile", "version": 1, "id": "bob",
//    "body_f32le": "<base64>", "view_f32le": "<base64>",
//    "placement": {"scale": 300.5, "start_x": 12.25, "start_y": -3},
//    "width": 1280, "height": 720, "fps": 29.97, "frames": 77,
//    "created_unix_ms": 1700000000123, "model_version": "m1",
//    "limb_lengths_f32le": "<base64>", "lift": {...}, "keypoints_b64": "<base64>",
//    "hand_size": 41.5}
// The codes are float32 little-endian bytes in base64, so they come back bit for bit.
// "limb_lengths_f32le" (8 floats) came later, within version 1: it is left out for a profile
// without limb lengths, and a value written before it existed (without it) reads as a profile
// with none; so do "lift" and "keypoints_b64" (the packed cleaned keypoints,
// store/keypoint_pack.h) and "hand_size" (pixels; left out for a detection without hands). Readers
// ignore fields they do not know, so older servers read newer values.
#ifndef TRANSMOMO_SERVER_STORE_PROFILE_CODEC_H_
#define TRANSMOMO_SERVER_STORE_PROFILE_CODEC_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/common/actor_profile.h"

namespace transmomo::server {

inline constexpr char kProfileFormat[] = "transmomo.actor_profile";
inline constexpr int kProfileFormatVersion = 1;

// INVALID_ARGUMENT for a profile no store should hold: codes of the wrong size, limb lengths
// that are neither absent nor 8 finite values, a non-finite placement or fps, text that is not
// UTF-8.
absl::StatusOr<std::string> EncodeProfile(const ActorProfile& profile);

// The profile stored under `id`. DATA_LOSS naming `id` for anything else: not JSON, another
// format or version, a missing or mistyped field, codes or limb lengths of the wrong size,
// another id.
absl::StatusOr<ActorProfile> DecodeProfile(absl::string_view id, absl::string_view bytes);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_PROFILE_CODEC_H_
