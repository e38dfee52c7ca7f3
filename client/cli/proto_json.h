// The client's conversions between files and the wire API: clips <-> KeypointSequence,
// codes <-> the "transmomo.codes/1" JSON (docs/api.md), 3D sequences and profiles -> JSON.
#ifndef TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_
#define TRANSMOMO_CLIENT_CLI_PROTO_JSON_H_

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "client/cli/clip_io.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::client {

inline constexpr char kCodesFormat[] = "transmomo.codes/1";

// The layout names of our clip files (formats/keypoint_layouts.h: "transmomo15", "body25",
// "body25b", "coco18", "coco17", "mediapipe33") <-> the wire enum:
// JOINT_LAYOUT_UNSPECIFIED for an unknown name, "" for an unknown value.
v1::JointLayout LayoutFromName(const std::string& name);
std::string LayoutName(v1::JointLayout layout);

void ClipToProto(const ClipFile& clip, v1::KeypointSequence* out);
// (Not ClipFromProto: the server has a function of that name for its own types.)
ClipFile ClipFileFromProto(const v1::KeypointSequence& seq);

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
