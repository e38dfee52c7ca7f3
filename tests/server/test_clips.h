// Keypoint sequences for the service tests, as wire messages: procedural figures
// (model/synthetic_motion.h) projected orthographically into a 640x480 frame, ~300 px tall;
// and valid codes to decode.
#ifndef TRANSMOMO_TESTS_SERVER_TEST_CLIPS_H_
#define TRANSMOMO_TESTS_SERVER_TEST_CLIPS_H_

#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::testing {

enum class Figure { kWalker, kDancer };

// TRANSMOMO15 layout, confidence 0.9, 30 fps.
v1::KeypointSequence MakeSequence(Figure figure, int frames);
// The same motion in BODY_25 (the extra joints missing) or COCO-17 layout.
v1::KeypointSequence MakeBody25Sequence(Figure figure, int frames);
v1::KeypointSequence MakeCoco17Sequence(Figure figure, int frames);

// Valid codes of 24 frames (motion length 3): zeros in a 640x480 frame at 30 fps, placed with
// scale 300 at (320, 300).
v1::Codes ZeroCodes();

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_TEST_CLIPS_H_
