// Joint layout conversion; see joint_layouts.h.
#include "server/joint_layouts.h"

#include <algorithm>
#include <array>

#include "server/clip.h"

namespace transmomo::server {
namespace {

// For each of our joints: the COCO-17 index, or (a, b) for a midpoint.
struct Source {
  int a, b;  // b < 0: a single joint
};
constexpr std::array<Source, kJoints> kFromCoco = {{
    {0, -1},   // Nose
    {5, 6},    // Neck = mid(l_shoulder, r_shoulder)
    {6, -1},   // RShoulder
    {8, -1},   // RElbow
    {10, -1},  // RWrist
    {5, -1},   // LShoulder
    {7, -1},   // LElbow
    {9, -1},   // LWrist
    {11, 12},  // MidHip = mid(l_hip, r_hip)
    {12, -1},  // RHip
    {14, -1},  // RKnee
    {16, -1},  // RAnkle
    {11, -1},  // LHip
    {13, -1},  // LKnee
    {15, -1},  // LAnkle
}};

}  // namespace

int JointCount(Layout layout) {
  switch (layout) {
    case Layout::kTransmomo15:
      return 15;
    case Layout::kBody25:
      return 25;
    case Layout::kCoco17:
      return 17;
  }
  return 0;
}

const char* LayoutName(Layout layout) {
  switch (layout) {
    case Layout::kTransmomo15:
      return "JOINT_LAYOUT_TRANSMOMO15";
    case Layout::kBody25:
      return "JOINT_LAYOUT_BODY25";
    case Layout::kCoco17:
      return "JOINT_LAYOUT_COCO17";
  }
  return "?";
}

void ConvertToOurJoints(Layout layout, int64_t frames, const float* data, std::vector<float>* xy,
                        std::vector<float>* confidence) {
  const int n = JointCount(layout);
  xy->assign(frames * kJoints * 2, 0.f);
  confidence->assign(frames * kJoints, 0.f);
  for (int64_t f = 0; f < frames; ++f) {
    const float* in = data + f * n * 3;
    for (int j = 0; j < kJoints; ++j) {
      float x, y, c;
      if (layout == Layout::kCoco17) {
        const Source s = kFromCoco[j];
        const float* p = in + s.a * 3;
        if (s.b < 0) {
          x = p[0], y = p[1], c = p[2];
        } else {
          const float* q = in + s.b * 3;
          x = 0.5f * (p[0] + q[0]), y = 0.5f * (p[1] + q[1]), c = std::min(p[2], q[2]);
        }
      } else {  // BODY_25 and ours share the first 15 joints
        const float* p = in + j * 3;
        x = p[0], y = p[1], c = p[2];
      }
      (*xy)[(f * kJoints + j) * 2] = x;
      (*xy)[(f * kJoints + j) * 2 + 1] = y;
      (*confidence)[f * kJoints + j] = c;
    }
  }
}

}  // namespace transmomo::server
