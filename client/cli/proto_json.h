// The client's conversions between files and the wire API: clips (formats::KeypointClip) <->
// KeypointSequence,
// codes <-> the "transmomo.codes/1" JSON (docs/api.md), 3D sequences and profiles -> JSON.
#ifndef TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_
#define TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "client/cli/clip_io.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::client {

inline constexpr char kCodesFormat[] = "transmomo.codes/1";

// A clip as the wire's KeypointSequence (its layout, frame, rate, body and whole-body points),
// and back. A sequence of a layout the client does not know (JOINT_LAYOUT_UNSPECIFIED, or a
// value newer than it) comes back as our 15 joints, the layout of every server output.
void ClipToProto(const formats::KeypointClip& clip, v1::KeypointSequence* out);
formats::KeypointClip KeypointClipFromProto(const v1::KeypointSequence& seq);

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
