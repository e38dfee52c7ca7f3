// NumPy .npy encoding; see npy_writer.h.
#include "formats/npy_writer.h"

#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "formats/file_io.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {

std::string EncodeNpyFloat32(const std::vector<int64_t>& shape, const std::vector<float>& values) {
  std::string dims = absl::StrJoin(shape, ", ");
  if (shape.size() == 1) dims += ",";
  std::string header =
      absl::StrCat("{'descr': '<f4', 'fortran_order': False, 'shape': (", dims, "), }");
  // Magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  out += header;
  out.reserve(out.size() + 4 * values.size());
  for (float v : values) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int b = 0; b < 4; ++b) out += static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

absl::Status WriteNpy(const KeypointClip& clip, const std::string& path) {
  const int joints = JointCount(clip.layout);
  if (clip.frames < 0 || clip.data.size() != static_cast<size_t>(clip.frames) * joints * 3) {
    return absl::InvalidArgumentError(absl::StrCat("clip data holds ", clip.data.size(),
                                                   " numbers, not ", clip.frames, " frames of ",
                                                   joints, " joints"));
  }
  const std::vector<float> ours = ToTransmomo15(clip.layout, clip.frames, clip.data.data());
  const int64_t frames = clip.frames;
  std::vector<float> values(static_cast<size_t>(kOurJoints) * 2 * frames, 0.f);
  for (int64_t t = 0; t < frames; ++t) {
    for (int j = 0; j < kOurJoints; ++j) {
      const float* p = &ours[(t * kOurJoints + j) * 3];
      if (IsMissing(p[0], p[1], p[2])) continue;
      values[(j * 2 + 0) * frames + t] = p[0];
      values[(j * 2 + 1) * frames + t] = p[1];
    }
  }
  return WriteFileAtomically(path, EncodeNpyFloat32({kOurJoints, 2, frames}, values));
}

}  // namespace transmomo::formats
