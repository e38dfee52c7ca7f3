// The client's conversions between files and the wire API: codes <-> the "transmomo.codes/1"
// JSON (docs/api.md), 3D sequences, profiles and cleanings -> JSON (clips <-> KeypointSequence:
// proto/wire/keypoint_clip_wire.h).
#ifndef TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_
#define TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "client/cli/clip_io.h"
#include "proto/wire/keypoint_clip_wire.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::client {

inline constexpr char kCodesFormat[] = "transmomo.codes/1";

// {"format": "transmomo.codes/1", "motion": {"frames", "length", "values": [[128] x length]},
//  "body": [256], "view": [8], "placement": {"scale", "start_x", "start_y"},
//  "width", "height", "fps"}
nlohmann::json CodesToJson(const v1::Codes& codes);
absl::StatusOr<v1::Codes> CodesFromJson(const nlohmann::json& j, const std::string& origin);

// [[[x, depth, y] x 15] x frames]
nlohmann::json Sequence3dToJson(const v1::Sequence3d& seq);
// A profile without its codes (id, frame, placement, frames, created, model version) but with
// its limb lengths ([] for an actor created before them: re-create it for --method lifted).
nlohmann::json ProfileSummaryJson(const v1::ActorProfile& p);

// What the server's cleaning did: {"smoothing": "robust"|"off"|"gaussian", "smoothing_sigma"
// (gaussian only), "filled_points", "outliers_dropped", "swaps_undone"}.
nlohmann::json CleaningJson(const v1::Cleaning& c);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_
