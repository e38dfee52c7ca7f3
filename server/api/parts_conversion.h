// The whole-body parts of the wire API (KeypointSequence's eyes, ears and feet in `data`, its
// optional hand_left, hand_right and face) to and from formats::BodyParts, with validation:
// every error is INVALID_ARGUMENT and names the field ("source.hand_left: ..."). No LibTorch.
#ifndef TRANSMOMO_SERVER_API_PARTS_CONVERSION_H_
#define TRANSMOMO_SERVER_API_PARTS_CONVERSION_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "formats/body_parts.h"
#include "formats/keypoint_layouts.h"
#include "server/types/request_limits.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

// The parts of `seq`, whose layout, frames, frame size and data ClipFromProto has checked:
// the head and feet that `layout` holds in `data`, and the hands ([T x 21 x 3] each) and face
// ([T x 68 x 3] or [T x 70 x 3]) when sent, each checked for its size and its values as the
// body's are (point_checks.h).
absl::StatusOr<formats::BodyParts> PartsFromProto(const v1::KeypointSequence& seq,
                                                  formats::KeypointLayout layout,
                                                  absl::string_view field,
                                                  const RequestLimits& limits);

// The whole body as a BODY_25 sequence: `joints2d` [frames, 15, 2] (confidence 1) then the
// parts' eyes, ears and feet (formats::AssembleBody25), with their hands and face.
void WholeBodyToProto(int64_t frames, const std::vector<float>& joints2d,
                      const formats::BodyParts& parts, int width, int height, double fps,
                      v1::KeypointSequence* out);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_PARTS_CONVERSION_H_
