// Keypoint sequences for the service tests, as wire messages: procedural figures
// (model/synthetic_motion.h) projected orthographically into a 640x480 frame, ~300 px tall.
#ifndef TRANSMOMO_TESTS_SERVICE_TEST_CLIPS_H_
#define TRANSMOMO_TESTS_SERVICE_TEST_CLIPS_H_

#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::testing {

enum class Figure { kWalker, kDancer };

// TRANSMOMO15 layout, confidence 0.9, 30 fps.
v1::KeypointSequence MakeSequence(Figure figure, int frames);
// The same motion in BODY_25 (the extra joints missing) or COCO-17 layout.
v1::KeypointSequence MakeBody25Sequence(Figure figure, int frames);
v1::KeypointSequence MakeCoco17Sequence(Figure figure, int frames);

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVICE_TEST_CLIPS_H_
