// Keypoint layouts of common 2D pose detectors and their conversion to our 15 joints.
//
// Our skeleton ("transmomo15") is the first 15 joints of OpenPose BODY_25:
//   0 Nose, 1 Neck, 2 RShoulder, 3 RElbow, 4 RWrist, 5 LShoulder, 6 LElbow, 7 LWrist,
//   8 MidHip, 9 RHip, 10 RKnee, 11 RAnkle, 12 LHip, 13 LKnee, 14 LAnkle.
//
// Source index of each of our joints ("a+b" = midpoint of a and b, derived):
//
//   ours        | body25 | body25b | coco18 | coco17 | mediapipe33
//   ------------+--------+---------+--------+--------+------------
//    0 Nose     |   0    |    0    |   0    |   0    |    0
//    1 Neck     |   1    |   17    |   1    |  5+6   |  11+12
//    2 RShoulder|   2    |    6    |   2    |   6    |   12
//    3 RElbow   |   3    |    8    |   3    |   8    |   14
//    4 RWrist   |   4    |   10    |   4    |  10    |   16
//    5 LShoulder|   5    |    5    |   5    |   5    |   11
//    6 LElbow   |   6    |    7    |   6    |   7    |   13
//    7 LWrist   |   7    |    9    |   7    |   9    |   15
//    8 MidHip   |   8    |  11+12  |  8+11  | 11+12  |  23+24
//    9 RHip     |   9    |   12    |   8    |  12    |   24
//   10 RKnee    |  10    |   14    |   9    |  14    |   26
//   11 RAnkle   |  11    |   16    |  10    |  16    |   28
//   12 LHip     |  12    |   11    |  11    |  11    |   23
//   13 LKnee    |  13    |   13    |  12    |  13    |   25
//   14 LAnkle   |  14    |   15    |  13    |  15    |   27
//
// Source orders: body25b = 0 Nose, 1 LEye, 2 REye, 3 LEar, 4 REar, 5 LShoulder, 6 RShoulder,
// 7 LElbow, 8 RElbow, 9 LWrist, 10 RWrist, 11 LHip, 12 RHip, 13 LKnee, 14 RKnee, 15 LAnkle,
// 16 RAnkle, 17 Neck, 18 HeadTop, 19-24 feet. coco18 (OpenPose COCO model) = 0 Nose, 1 Neck,
// 2-4 right arm, 5-7 left arm, 8 RHip, 9 RKnee, 10 RAnkle, 11 LHip, 12 LKnee, 13 LAnkle, 14 REye,
// 15 LEye, 16 REar, 17 LEar. coco17 = 0 nose, 1-4 eyes and ears, then left/right pairs:
// 5/6 shoulders, 7/8 elbows, 9/10 wrists, 11/12 hips, 13/14 knees, 15/16 ankles. mediapipe33 =
// MediaPipe Pose landmarks (0 nose, 11/12 shoulders, 13/14 elbows, 15/16 wrists, 23/24 hips,
// 25/26 knees, 27/28 ankles, left first; the others are face, hand and foot points).
//
// A point is (x, y, confidence): pixels, x right, y down, confidence in [0, 1].
#ifndef TRANSMOMO_FORMATS_KEYPOINT_LAYOUTS_H_
#define TRANSMOMO_FORMATS_KEYPOINT_LAYOUTS_H_

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace transmomo::formats {

inline constexpr int kOurJoints = 15;

enum class KeypointLayout { kTransmomo15, kBody25, kBody25B, kCoco18, kCoco17, kMediaPipe33 };

// 15, 25, 25, 18, 17, 33.
int JointCount(KeypointLayout layout);

// "transmomo15", "body25", "body25b", "coco18", "coco17", "mediapipe33".
const char* LayoutName(KeypointLayout layout);

// The layout of a LayoutName() spelling, case-insensitive; nullopt for any other name.
std::optional<KeypointLayout> LayoutFromName(std::string_view name);

// A point the detector did not find: confidence < 0.05, exactly (0, 0), or any value not finite
// (NaN, infinity).
bool IsMissing(float x, float y, float confidence);

// data: [frames, JointCount(layout), 3] (x, y, confidence), frame-major, pixels.
// Returns [frames, 15, 3] in our joint order (table above). Missing points come out as
// (0, 0, 0). A derived midpoint is missing when either end is missing; otherwise its
// confidence is the smaller of the two ends'.
std::vector<float> ToTransmomo15(KeypointLayout layout, int64_t frames, const float* data);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_KEYPOINT_LAYOUTS_H_
