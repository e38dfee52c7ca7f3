// A result's whole body on the wire; see parts_conversion.h.
#include "server/api/parts_conversion.h"

#include <vector>

namespace transmomo::server {
void WholeBodyToProto(int64_t frames, const std::vector<float>& joints2d,
                      const formats::BodyParts& parts, int width, int height, double fps,
                      v1::KeypointSequence* out) {
  std::vector<float> ours(static_cast<size_t>(frames) * formats::kOurJoints * 3);
  for (int64_t i = 0; i < frames * formats::kOurJoints; ++i) {
    ours[3 * i] = joints2d[2 * i];
    ours[3 * i + 1] = joints2d[2 * i + 1];
    ours[3 * i + 2] = 1;
  }
  const std::vector<float> body = formats::AssembleBody25(frames, ours.data(), parts);
  out->set_layout(v1::JOINT_LAYOUT_BODY25);
  out->set_frames(static_cast<int32_t>(frames));
  out->set_joints(formats::kBody25Joints);
  out->mutable_data()->Assign(body.begin(), body.end());
  out->set_width(width);
  out->set_height(height);
  out->set_fps(fps);
  out->mutable_hand_left()->Assign(parts.hand_left.begin(), parts.hand_left.end());
  out->mutable_hand_right()->Assign(parts.hand_right.begin(), parts.hand_right.end());
  out->mutable_face()->Assign(parts.face.begin(), parts.face.end());
}

}  // namespace transmomo::server
