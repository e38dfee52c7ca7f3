// Whole-body parts <-> the wire API; see parts_conversion.h.
#include "server/api/parts_conversion.h"

#include <string>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/api/point_checks.h"

namespace transmomo::server {
namespace {

using formats::kFacePoints;
using formats::kFacePointsWithPupils;
using formats::kHandPoints;

// One optional part array: empty, or frames x points x 3 checked values.
absl::StatusOr<std::vector<float>> PartArray(const google::protobuf::RepeatedField<float>& values,
                                             int64_t frames, int points, const double bound[2],
                                             const std::string& field,
                                             const RequestLimits& limits) {
  if (values.empty()) return std::vector<float>{};
  if (auto s = CheckPoints(values.data(), frames, points, bound, field, "point", limits); !s.ok()) {
    return s;
  }
  return std::vector<float>(values.begin(), values.end());
}

}  // namespace

absl::StatusOr<formats::BodyParts> PartsFromProto(const v1::KeypointSequence& seq,
                                                  formats::KeypointLayout layout,
                                                  absl::string_view field,
                                                  const RequestLimits& limits) {
  const int64_t frames = seq.frames();
  formats::BodyParts parts = formats::PartsOfBody(layout, frames, seq.data().data());
  const double bound[2] = {limits.max_coordinate_factor * seq.width(),
                           limits.max_coordinate_factor * seq.height()};
  const int64_t hand_values = frames * kHandPoints * 3;
  for (auto [values, name, out] :
       {std::tuple{&seq.hand_left(), "hand_left", &parts.hand_left},
        std::tuple{&seq.hand_right(), "hand_right", &parts.hand_right}}) {
    const std::string path = absl::StrCat(field, ".", name);
    if (!values->empty() && values->size() != hand_values) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": expected frames x 21 x 3 = ", frames, " x 21 x 3 = ", hand_values,
                       " floats (OpenPose's 21 hand points per frame), got ", values->size()));
    }
    auto checked = PartArray(*values, frames, kHandPoints, bound, path, limits);
    if (!checked.ok()) return checked.status();
    *out = *std::move(checked);
  }
  if (!seq.face().empty()) {
    const std::string path = absl::StrCat(field, ".face");
    int points = 0;
    for (int n : {kFacePoints, kFacePointsWithPupils}) {
      if (seq.face_size() == frames * n * 3) points = n;
    }
    if (points == 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ": expected frames x 68 x 3 = ", frames * kFacePoints * 3,
          " floats (68 face landmarks) or frames x 70 x 3 = ", frames * kFacePointsWithPupils * 3,
          " (OpenPose's 70, with the pupils), got ", seq.face_size()));
    }
    auto checked = PartArray(seq.face(), frames, points, bound, path, limits);
    if (!checked.ok()) return checked.status();
    parts.face = *std::move(checked);
    parts.face_points = points;
  }
  return parts;
}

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
