// Conversion of detector joint layouts to our 15 joints (the first 15 of OpenPose BODY_25):
// BODY_25 keeps its first 15 joints; COCO-17 is re-ordered and its missing neck and mid-hip are
// the midpoints of the shoulders and of the hips (confidence: the smaller of the two).
// Plain C++.
#ifndef TRANSMOMO_SERVER_JOINT_LAYOUTS_H_
#define TRANSMOMO_SERVER_JOINT_LAYOUTS_H_

#include <cstdint>
#include <vector>

namespace transmomo::server {

enum class Layout { kTransmomo15, kBody25, kCoco17 };

int JointCount(Layout layout);  // 15, 25, 17
const char* LayoutName(Layout layout);

// data: [frames, JointCount(layout), 3] (x, y, confidence), frame-major.
// Writes xy [frames, 15, 2] and confidence [frames, 15].
void ConvertToOurJoints(Layout layout, int64_t frames, const float* data, std::vector<float>* xy,
                        std::vector<float>* confidence);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_JOINT_LAYOUTS_H_
