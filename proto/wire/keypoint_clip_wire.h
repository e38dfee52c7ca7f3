// A clip of formats/ (formats::KeypointClip, pixels, any layout, with its hands and face) as the
// wire's KeypointSequence and back, and the layouts between the two; for the client (files to
// requests) and the server (a request's KeypointFile read as the sequence it holds).
#ifndef TRANSMOMO_PROTO_WIRE_KEYPOINT_CLIP_WIRE_H_
#define TRANSMOMO_PROTO_WIRE_KEYPOINT_CLIP_WIRE_H_

#include <optional>

#include "formats/keypoint_clip.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo {

// The layout of a wire value; nullopt for JOINT_LAYOUT_UNSPECIFIED or an unknown value.
std::optional<formats::KeypointLayout> LayoutFromWire(v1::JointLayout layout);

// The clip's layout, frame, rate, body and whole-body points.
void ClipToProto(const formats::KeypointClip& clip, v1::KeypointSequence* out);
// And back: a sequence of a layout this build does not know (LayoutFromWire's nullopt) comes
// back as our 15 joints, the layout of every server output.
formats::KeypointClip KeypointClipFromProto(const v1::KeypointSequence& seq);

}  // namespace transmomo

#endif  // TRANSMOMO_PROTO_WIRE_KEYPOINT_CLIP_WIRE_H_
