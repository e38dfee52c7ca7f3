// Body parts beside our 15 joints; see body_parts.h.
#include "formats/body_parts.h"

#include <array>

namespace transmomo::formats {
namespace {

constexpr int kNone = -1;

// Source joint of each head point and foot point per layout (body_parts.h's table).
struct PartSources {
  std::array<int, kHeadPoints> head;
  std::array<int, kFootPoints> feet;
};

PartSources SourcesOf(KeypointLayout layout) {
  const std::array<int, kHeadPoints> no_head = {kNone, kNone, kNone, kNone};
  const std::array<int, kFootPoints> no_feet = {kNone, kNone, kNone, kNone, kNone, kNone};
  switch (layout) {
    case KeypointLayout::kBody25:
      return {{15, 16, 17, 18}, {19, 20, 21, 22, 23, 24}};
    case KeypointLayout::kBody25B:
      return {{2, 1, 4, 3}, {19, 20, 21, 22, 23, 24}};
    case KeypointLayout::kCoco18:
      return {{14, 15, 16, 17}, no_feet};
    case KeypointLayout::kCoco17:
      return {{2, 1, 4, 3}, no_feet};
    case KeypointLayout::kMediaPipe33:
      return {{5, 2, 8, 7}, {31, kNone, 29, 32, kNone, 30}};
    case KeypointLayout::kTransmomo15:
      break;
  }
  return {no_head, no_feet};
}

// Copies the `sources` joints of every frame into [frames, N, 3]; empty when no source exists.
template <size_t N>
std::vector<float> Gather(const std::array<int, N>& sources, int joints, int64_t frames,
                          const float* data) {
  bool any = false;
  for (int s : sources) any = any || s != kNone;
  if (!any) return {};
  std::vector<float> out(static_cast<size_t>(frames) * N * 3, 0.0f);
  for (int64_t t = 0; t < frames; ++t) {
    for (size_t i = 0; i < N; ++i) {
      if (sources[i] == kNone) continue;
      const float* p = data + (t * joints + sources[i]) * 3;
      if (IsMissing(p[0], p[1], p[2])) continue;
      float* q = out.data() + (t * N + i) * 3;
      q[0] = p[0], q[1] = p[1], q[2] = p[2];
    }
  }
  return out;
}

bool AnyFound(const std::vector<float>& points) {
  for (size_t i = 0; i + 2 < points.size(); i += 3) {
    if (!IsMissing(points[i], points[i + 1], points[i + 2])) return true;
  }
  return false;
}

}  // namespace

bool BodyParts::empty() const {
  return !AnyFound(head) && !AnyFound(feet) && !AnyFound(hand_left) && !AnyFound(hand_right) &&
         !AnyFound(face);
}

BodyParts PartsOfBody(KeypointLayout layout, int64_t frames, const float* data) {
  const PartSources sources = SourcesOf(layout);
  const int joints = JointCount(layout);
  BodyParts parts;
  parts.frames = frames;
  parts.head = Gather(sources.head, joints, frames, data);
  parts.feet = Gather(sources.feet, joints, frames, data);
  return parts;
}

std::vector<float> AssembleBody25(int64_t frames, const float* ours, const BodyParts& parts) {
  std::vector<float> out(static_cast<size_t>(frames) * kBody25Joints * 3, 0.0f);
  for (int64_t t = 0; t < frames; ++t) {
    float* row = out.data() + t * kBody25Joints * 3;
    for (int k = 0; k < kOurJoints * 3; ++k) row[k] = ours[t * kOurJoints * 3 + k];
    if (!parts.head.empty()) {
      for (int k = 0; k < kHeadPoints * 3; ++k) {
        row[kOurJoints * 3 + k] = parts.head[t * kHeadPoints * 3 + k];
      }
    }
    if (!parts.feet.empty()) {
      for (int k = 0; k < kFootPoints * 3; ++k) {
        row[(kOurJoints + kHeadPoints) * 3 + k] = parts.feet[t * kFootPoints * 3 + k];
      }
    }
  }
  return out;
}

std::vector<float> ToBody25(KeypointLayout layout, int64_t frames, const float* data) {
  const std::vector<float> ours = ToTransmomo15(layout, frames, data);
  return AssembleBody25(frames, ours.data(), PartsOfBody(layout, frames, data));
}

std::vector<float> Body25ToCoco18(int64_t frames, const float* body25) {
  std::vector<float> out(static_cast<size_t>(frames) * kCoco18Joints * 3);
  for (int64_t t = 0; t < frames; ++t) {
    for (int i = 0; i < kCoco18Joints; ++i) {
      for (int c = 0; c < 3; ++c) {
        out[(t * kCoco18Joints + i) * 3 + c] =
            body25[(t * kBody25Joints + kCoco18FromBody25[i]) * 3 + c];
      }
    }
  }
  return out;
}

}  // namespace transmomo::formats
