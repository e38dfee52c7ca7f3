// A result's whole body on the wire: our 15 joints and the parts carried onto them
// (formats::BodyParts) as a BODY_25 KeypointSequence with its hands and face. No LibTorch.
#ifndef TRANSMOMO_SERVER_API_PARTS_CONVERSION_H_
#define TRANSMOMO_SERVER_API_PARTS_CONVERSION_H_

#include <cstdint>
#include <vector>

#include "formats/body_parts.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

// The whole body as a BODY_25 sequence: `joints2d` [frames, 15, 2] (confidence 1) then the
// parts' eyes, ears and feet (formats::AssembleBody25), with their hands and face.
void WholeBodyToProto(int64_t frames, const std::vector<float>& joints2d,
                      const formats::BodyParts& parts, int width, int height, double fps,
                      v1::KeypointSequence* out);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_PARTS_CONVERSION_H_
