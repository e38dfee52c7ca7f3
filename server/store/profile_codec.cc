// Actor profiles as StoredProfile bytes; see profile_codec.h.
#include "server/store/profile_codec.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "server/types/clip.h"
#include "transmomo/store/v1/stored_profile.pb.h"

namespace transmomo::server {
namespace {

using store::v1::StoredProfile;

absl::Status Refused(const ActorProfile& p, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("profile of actor \"", p.id, "\": ", what));
}

template <typename Repeated>
std::vector<float> ToVector(const Repeated& values) {
  return std::vector<float>(values.begin(), values.end());
}

}  // namespace

absl::Status CorruptProfile(absl::string_view id, absl::string_view what) {
  return absl::DataLossError(
      absl::StrCat("the stored profile of actor \"", id, "\" is corrupt: ", what));
}

absl::Status CheckStorable(const ActorProfile& p) {
  if (p.codes.body.size() != kBodyChannels || p.codes.view.size() != kViewChannels) {
    return Refused(
        p, absl::StrCat("body and view must have ", kBodyChannels, " and ", kViewChannels,
                        " floats, got ", p.codes.body.size(), " and ", p.codes.view.size()));
  }
  if (!std::isfinite(p.codes.placement.scale) || !std::isfinite(p.codes.placement.start_x) ||
      !std::isfinite(p.codes.placement.start_y) || !std::isfinite(p.codes.fps)) {
    return Refused(p, "placement and fps must be finite");
  }
  if (!p.codes.limb_lengths.empty() && p.codes.limb_lengths.size() != kLimbGroups) {
    return Refused(p, absl::StrCat("limb_lengths must have ", kLimbGroups, " floats or none, got ",
                                   p.codes.limb_lengths.size()));
  }
  if (!AllFinite(p.codes.limb_lengths)) return Refused(p, "limb_lengths must be finite");
  if (const std::string problem = LiftGeometryProblem(p.codes.lift); !problem.empty()) {
    return Refused(p, problem);
  }
  if (!(std::isfinite(p.codes.hand_size) && p.codes.hand_size >= 0)) {
    return Refused(p, "hand_size must be finite and >= 0");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> EncodeProfile(const ActorProfile& p) {
  if (absl::Status s = CheckStorable(p); !s.ok()) return s;
  StoredProfile m;
  m.set_id(p.id);
  m.mutable_body()->Add(p.codes.body.begin(), p.codes.body.end());
  m.mutable_view()->Add(p.codes.view.begin(), p.codes.view.end());
  m.mutable_placement()->set_scale(p.codes.placement.scale);
  m.mutable_placement()->set_start_x(p.codes.placement.start_x);
  m.mutable_placement()->set_start_y(p.codes.placement.start_y);
  m.set_width(p.codes.width);
  m.set_height(p.codes.height);
  m.set_fps(p.codes.fps);
  m.set_frames(p.frames);
  m.set_created_unix_ms(p.created_unix_ms);
  m.set_model_version(p.model_version);
  m.mutable_limb_lengths()->Add(p.codes.limb_lengths.begin(), p.codes.limb_lengths.end());
  if (!p.codes.lift.empty()) {
    m.mutable_lift()->mutable_lengths()->Add(p.codes.lift.lengths.begin(),
                                             p.codes.lift.lengths.end());
    m.mutable_lift()->mutable_depth_lengths()->Add(p.codes.lift.depth_lengths.begin(),
                                                   p.codes.lift.depth_lengths.end());
    m.mutable_lift()->set_facing(p.codes.lift.facing);
  }
  m.set_keypoints(p.keypoints);
  m.set_hand_size(p.codes.hand_size);
  std::string bytes;
  if (!m.SerializeToString(&bytes)) return Refused(p, "it cannot be serialized");
  return bytes;
}

absl::StatusOr<ActorProfile> DecodeProfile(absl::string_view id, absl::string_view bytes) {
  StoredProfile m;
  if (bytes.empty() || !m.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return CorruptProfile(id, absl::StrCat("its ", bytes.size(),
                                           " bytes are not a transmomo.store.v1.StoredProfile"));
  }
  if (m.id() != id)
    return CorruptProfile(id, absl::StrCat("it holds the profile of \"", m.id(), "\""));
  if (m.body_size() != kBodyChannels || m.view_size() != kViewChannels) {
    return CorruptProfile(
        id, absl::StrCat("it has ", m.body_size(), " body and ", m.view_size(),
                         " view floats, expected ", kBodyChannels, " and ", kViewChannels));
  }
  if (m.limb_lengths_size() != 0 && m.limb_lengths_size() != kLimbGroups) {
    return CorruptProfile(id, absl::StrCat("it has ", m.limb_lengths_size(),
                                           " limb lengths, expected ", kLimbGroups, " or none"));
  }
  if (m.hand_size() < 0 || !std::isfinite(m.hand_size())) {
    return CorruptProfile(id, "its hand size is not a non-negative number");
  }
  ActorProfile p;
  p.id = m.id();
  p.codes.body = ToVector(m.body());
  p.codes.view = ToVector(m.view());
  p.codes.placement.scale = m.placement().scale();
  p.codes.placement.start_x = m.placement().start_x();
  p.codes.placement.start_y = m.placement().start_y();
  p.codes.width = m.width();
  p.codes.height = m.height();
  p.codes.fps = m.fps();
  p.frames = m.frames();
  p.created_unix_ms = m.created_unix_ms();
  p.model_version = m.model_version();
  p.codes.limb_lengths = ToVector(m.limb_lengths());
  if (m.has_lift()) {
    p.codes.lift.lengths = ToVector(m.lift().lengths());
    p.codes.lift.depth_lengths = ToVector(m.lift().depth_lengths());
    p.codes.lift.facing = m.lift().facing();
    if (const std::string problem = LiftGeometryProblem(p.codes.lift); !problem.empty()) {
      return CorruptProfile(id, problem);
    }
  }
  p.keypoints = m.keypoints();
  p.codes.hand_size = m.hand_size();
  return p;
}

}  // namespace transmomo::server
