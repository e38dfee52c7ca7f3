// `transmomo video versus-rule DANCE --target STILL --out FILE`: what a pose-guided video
// pipeline's aligner would make of a dance on the body of one still, beside this service's
// retarget, all drawn OpenPose-style (render/openpose_drawing.h) with hands and face:
//   the still (body) | the dance (motion) | transmomo's retarget | MusePose's rule
// The rule is pose/musepose_rule.h in MusePose's working units (image heights: each clip's
// pixels over its frame height), with MusePose's global offset (the still's neck minus the
// calibration frame's, frame 0), back in the still's pixels. The rule gets the detections as
// they are (a missing point is (0, 0), as MusePose gets DWPose's), the service its cleaning.
#ifndef TRANSMOMO_CLIENT_CLI_STILL_COMPARISON_H_
#define TRANSMOMO_CLIENT_CLI_STILL_COMPARISON_H_

#include <string>

#include "absl/status/status.h"
#include "client/cli/command_support.h"

namespace transmomo::client {

absl::Status VersusRule(const VideoCommand& o, const std::string& dance);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_STILL_COMPARISON_H_
