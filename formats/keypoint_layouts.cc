// Layout tables and the conversion to our 15 joints; see keypoint_layouts.h.
#include "formats/keypoint_layouts.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

namespace transmomo::formats {
namespace {

// Where one of our joints comes from: source joint `a`, or the midpoint of `a` and `b`.
struct Source {
  int a;
  int b = -1;
};
using Table = std::array<Source, kOurJoints>;

constexpr Table kIdentity = {
    {{0}, {1}, {2}, {3}, {4}, {5}, {6}, {7}, {8}, {9}, {10}, {11}, {12}, {13}, {14}}};
constexpr Table kBody25B = {
    {{0}, {17}, {6}, {8}, {10}, {5}, {7}, {9}, {11, 12}, {12}, {14}, {16}, {11}, {13}, {15}}};
constexpr Table kCoco18 = {
    {{0}, {1}, {2}, {3}, {4}, {5}, {6}, {7}, {8, 11}, {8}, {9}, {10}, {11}, {12}, {13}}};
constexpr Table kCoco17 = {
    {{0}, {5, 6}, {6}, {8}, {10}, {5}, {7}, {9}, {11, 12}, {12}, {14}, {16}, {11}, {13}, {15}}};
constexpr Table kMediaPipe33 = {{{0},
                                 {11, 12},
                                 {12},
                                 {14},
                                 {16},
                                 {11},
                                 {13},
                                 {15},
                                 {23, 24},
                                 {24},
                                 {26},
                                 {28},
                                 {23},
                                 {25},
                                 {27}}};

// Each layout: its name (as --layout and our JSON spell it), its joint count, and where our
// joints are in it.
struct LayoutInfo {
  KeypointLayout layout;
  const char* name;
  int joints;
  const Table* table;
};
constexpr LayoutInfo kLayouts[] = {
    {KeypointLayout::kTransmomo15, "transmomo15", 15, &kIdentity},
    {KeypointLayout::kBody25, "body25", 25, &kIdentity},
    {KeypointLayout::kBody25B, "body25b", 25, &kBody25B},
    {KeypointLayout::kCoco18, "coco18", 18, &kCoco18},
    {KeypointLayout::kCoco17, "coco17", 17, &kCoco17},
    {KeypointLayout::kMediaPipe33, "mediapipe33", 33, &kMediaPipe33},
};

const LayoutInfo* InfoOf(KeypointLayout layout) {
  for (const LayoutInfo& info : kLayouts) {
    if (info.layout == layout) return &info;
  }
  return nullptr;
}

const Table& TableOf(KeypointLayout layout) {
  const LayoutInfo* info = InfoOf(layout);
  return info != nullptr ? *info->table : kIdentity;
}

bool MissingPoint(const float* p) { return IsMissing(p[0], p[1], p[2]); }

}  // namespace

int JointCount(KeypointLayout layout) {
  const LayoutInfo* info = InfoOf(layout);
  return info != nullptr ? info->joints : 0;
}

const char* LayoutName(KeypointLayout layout) {
  const LayoutInfo* info = InfoOf(layout);
  return info != nullptr ? info->name : "";
}

std::optional<KeypointLayout> LayoutFromName(std::string_view name) {
  for (const LayoutInfo& info : kLayouts) {
    const std::string_view canonical = info.name;
    if (canonical.size() == name.size() &&
        std::equal(name.begin(), name.end(), canonical.begin(), [](char x, char y) {
          return std::tolower(static_cast<unsigned char>(x)) == y;
        })) {
      return info.layout;
    }
  }
  return std::nullopt;
}

bool IsMissing(float x, float y, float confidence) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(confidence)) return true;
  return confidence < 0.05f || (x == 0.f && y == 0.f);
}

std::vector<float> ToTransmomo15(KeypointLayout layout, int64_t frames, const float* data) {
  const Table& table = TableOf(layout);
  const int joints = JointCount(layout);
  std::vector<float> out(static_cast<size_t>(frames) * kOurJoints * 3, 0.f);
  for (int64_t f = 0; f < frames; ++f) {
    const float* in = data + f * joints * 3;
    float* o = out.data() + f * kOurJoints * 3;
    for (int k = 0; k < kOurJoints; ++k, o += 3) {
      const float* a = in + 3 * table[k].a;
      if (MissingPoint(a)) continue;
      if (table[k].b < 0) {
        std::copy(a, a + 3, o);
        continue;
      }
      const float* b = in + 3 * table[k].b;
      if (MissingPoint(b)) continue;
      o[0] = 0.5f * (a[0] + b[0]);
      o[1] = 0.5f * (a[1] + b[1]);
      o[2] = std::min(a[2], b[2]);
    }
  }
  return out;
}

}  // namespace transmomo::formats
