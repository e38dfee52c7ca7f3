// Packing of a profile's cleaned keypoints; see keypoint_pack.h.
#include "server/store/keypoint_pack.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "server/types/clip.h"

namespace transmomo::server {
namespace {

constexpr char kMagic[] = "TMK1";
constexpr size_t kHeaderBytes = 4 + 4 + 4 * 4;
constexpr double kSteps = 65535;

void PutU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutF32(float f, std::string* out) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(v, out);
}
uint32_t GetU32(const unsigned char* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
float GetF32(const unsigned char* p) {
  const uint32_t v = GetU32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

}  // namespace

absl::StatusOr<std::string> PackKeypoints(const std::vector<float>& xy, int64_t frames) {
  if (frames < 1 || frames > UINT32_MAX / (kJoints * 2) ||
      xy.size() != static_cast<size_t>(frames) * kJoints * 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("keypoints to pack: ", xy.size(), " values for ", frames, " frames"));
  }
  float lo[2] = {xy[0], xy[1]}, hi[2] = {xy[0], xy[1]};
  for (size_t i = 0; i < xy.size(); ++i) {
    if (!std::isfinite(xy[i])) {
      return absl::InvalidArgumentError("keypoints to pack: a value is not finite");
    }
    lo[i % 2] = std::min(lo[i % 2], xy[i]);
    hi[i % 2] = std::max(hi[i % 2], xy[i]);
  }
  std::string out(kMagic, 4);
  PutU32(static_cast<uint32_t>(frames), &out);
  for (int a = 0; a < 2; ++a) PutF32(lo[a], &out), PutF32(hi[a], &out);
  out.reserve(kHeaderBytes + 2 * xy.size());
  for (size_t i = 0; i < xy.size(); ++i) {
    const double range = static_cast<double>(hi[i % 2]) - lo[i % 2];
    const double q = range > 0 ? std::round((xy[i] - lo[i % 2]) / range * kSteps) : 0;
    const auto v = static_cast<uint16_t>(std::clamp(q, 0.0, kSteps));
    out.push_back(static_cast<char>(v & 0xff));
    out.push_back(static_cast<char>(v >> 8));
  }
  return out;
}

absl::StatusOr<std::vector<float>> UnpackKeypoints(absl::string_view packed, int64_t* frames) {
  const auto* p = reinterpret_cast<const unsigned char*>(packed.data());
  if (packed.size() < kHeaderBytes || std::memcmp(p, kMagic, 4) != 0) {
    return absl::DataLossError("stored keypoints: not a keypoint pack");
  }
  const uint32_t n = GetU32(p + 4);
  const size_t values = static_cast<size_t>(n) * kJoints * 2;
  if (n < 1 || packed.size() != kHeaderBytes + 2 * values) {
    return absl::DataLossError(
        absl::StrCat("stored keypoints: ", packed.size(), " bytes for ", n, " frames"));
  }
  float lo[2], hi[2];
  for (int a = 0; a < 2; ++a) lo[a] = GetF32(p + 8 + 8 * a), hi[a] = GetF32(p + 12 + 8 * a);
  for (int a = 0; a < 2; ++a) {
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || hi[a] < lo[a]) {
      return absl::DataLossError("stored keypoints: a range that is not finite");
    }
  }
  std::vector<float> xy(values);
  const unsigned char* q = p + kHeaderBytes;
  for (size_t i = 0; i < values; ++i) {
    const int v = q[2 * i] | (q[2 * i + 1] << 8);
    const double range = static_cast<double>(hi[i % 2]) - lo[i % 2];
    xy[i] = static_cast<float>(lo[i % 2] + v / kSteps * range);
  }
  *frames = n;
  return xy;
}

}  // namespace transmomo::server
