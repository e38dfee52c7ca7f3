// formats::KeypointClip <-> v1::KeypointSequence; see keypoint_clip_wire.h.
#include "proto/wire/keypoint_clip_wire.h"

namespace transmomo {
namespace {

// formats/keypoint_layouts.h's layouts <-> the wire enum.
struct LayoutEntry {
  formats::KeypointLayout layout;
  v1::JointLayout wire;
};
constexpr LayoutEntry kLayouts[] = {
    {formats::KeypointLayout::kTransmomo15, v1::JOINT_LAYOUT_TRANSMOMO15},
    {formats::KeypointLayout::kBody25, v1::JOINT_LAYOUT_BODY25},
    {formats::KeypointLayout::kCoco17, v1::JOINT_LAYOUT_COCO17},
    {formats::KeypointLayout::kBody25B, v1::JOINT_LAYOUT_BODY25B},
    {formats::KeypointLayout::kCoco18, v1::JOINT_LAYOUT_COCO18},
    {formats::KeypointLayout::kMediaPipe33, v1::JOINT_LAYOUT_MEDIAPIPE33},
};

}  // namespace

std::optional<formats::KeypointLayout> LayoutFromWire(v1::JointLayout layout) {
  for (const auto& e : kLayouts) {
    if (e.wire == layout) return e.layout;
  }
  return std::nullopt;
}

void ClipToProto(const formats::KeypointClip& clip, v1::KeypointSequence* out) {
  v1::JointLayout wire = v1::JOINT_LAYOUT_UNSPECIFIED;
  for (const auto& e : kLayouts) {
    if (e.layout == clip.layout) wire = e.wire;
  }
  out->set_layout(wire);
  out->set_frames(static_cast<int32_t>(clip.frames));
  out->set_joints(formats::JointCount(clip.layout));
  out->mutable_data()->Assign(clip.data.begin(), clip.data.end());
  out->set_width(clip.width);
  out->set_height(clip.height);
  out->set_fps(clip.fps);
  out->mutable_hand_left()->Assign(clip.hand_left.begin(), clip.hand_left.end());
  out->mutable_hand_right()->Assign(clip.hand_right.begin(), clip.hand_right.end());
  out->mutable_face()->Assign(clip.face.begin(), clip.face.end());
}

formats::KeypointClip KeypointClipFromProto(const v1::KeypointSequence& seq) {
  formats::KeypointClip c;
  c.layout = LayoutFromWire(seq.layout()).value_or(formats::KeypointLayout::kTransmomo15);
  c.width = seq.width();
  c.height = seq.height();
  c.fps = seq.fps();
  c.frames = seq.frames();
  c.data.assign(seq.data().begin(), seq.data().end());
  c.hand_left.assign(seq.hand_left().begin(), seq.hand_left().end());
  c.hand_right.assign(seq.hand_right().begin(), seq.hand_right().end());
  c.face.assign(seq.face().begin(), seq.face().end());
  if (seq.frames() > 0 && !c.face.empty()) {
    c.face_points = static_cast<int>(c.face.size() / (static_cast<size_t>(seq.frames()) * 3));
  }
  return c;
}

}  // namespace transmomo
