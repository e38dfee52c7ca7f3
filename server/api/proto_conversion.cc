// Proto <-> plain types with validation; see proto_conversion.h.
#include "server/api/proto_conversion.h"

#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "formats/keypoint_layouts.h"
#include "proto/wire/keypoint_clip_wire.h"
#include "server/api/clip_checks.h"

namespace transmomo::server {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", what));
}

const char* NonFiniteName(float v) { return std::isnan(v) ? "NaN" : "infinite"; }

using formats::KeypointLayout;

absl::StatusOr<KeypointLayout> LayoutFromProto(v1::JointLayout layout, absl::string_view field) {
  if (std::optional<KeypointLayout> ours = LayoutFromWire(layout)) return *ours;
  return Invalid(field, absl::StrCat("unknown layout ", static_cast<int>(layout),
                                     "; use JOINT_LAYOUT_TRANSMOMO15, JOINT_LAYOUT_BODY25, "
                                     "JOINT_LAYOUT_BODY25B, JOINT_LAYOUT_COCO18, "
                                     "JOINT_LAYOUT_COCO17 or JOINT_LAYOUT_MEDIAPIPE33"));
}

absl::Status CheckFloats(const google::protobuf::RepeatedField<float>& v, size_t expected,
                         absl::string_view field, const RequestLimits& limits) {
  if (static_cast<size_t>(v.size()) != expected) {
    return Invalid(field, absl::StrCat("expected ", expected, " floats, got ", v.size()));
  }
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return Invalid(field, absl::StrCat("value ", i, " is ", NonFiniteName(v[i]),
                                         "; codes must be finite (send them as Encode returned "
                                         "them)"));
    }
    if (std::abs(v[i]) > limits.max_code_magnitude) {
      return Invalid(
          field, absl::StrCat("value ", i, " = ", v[i], " is outside [-", limits.max_code_magnitude,
                              ", ", limits.max_code_magnitude, "]"));
    }
  }
  return absl::OkStatus();
}

// A placement in a width x height frame: scale in (0, max_placement_scale], the start within
// max_coordinate_factor frame sizes of the origin.
absl::Status CheckPlacement(const v1::Placement& p, int width, int height, absl::string_view field,
                            const RequestLimits& limits) {
  if (!(p.scale() > 0 && p.scale() <= limits.max_placement_scale)) {
    return Invalid(
        absl::StrCat(field, ".scale"),
        absl::StrCat("must be in (0, ", limits.max_placement_scale, "] pixels, got ", p.scale()));
  }
  for (auto [name, v, size] :
       {std::tuple{"start_x", p.start_x(), width}, std::tuple{"start_y", p.start_y(), height}}) {
    const double bound = limits.max_coordinate_factor * size;
    if (!(std::abs(v) <= bound)) {
      return Invalid(absl::StrCat(field, ".", name),
                     absl::StrCat("must be finite and within +-", bound, " pixels (",
                                  limits.max_coordinate_factor, " x the frame), got ", v));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckWeight(double w, absl::string_view field) {
  if (!(w >= 0 && w <= 1)) return Invalid(field, absl::StrCat("must be in [0, 1], got ", w));
  return absl::OkStatus();
}

absl::Status CheckMotion(const v1::MotionCode& m, absl::string_view field,
                         const RequestLimits& limits) {
  if (m.length() < 3) {
    return Invalid(absl::StrCat(field, ".length"),
                   absl::StrCat("must be >= 3 (24 frames), got ", m.length()));
  }
  if (m.length() > (limits.max_frames + kTemporalDownsampling - 1) / kTemporalDownsampling + 3) {
    return Invalid(absl::StrCat(field, ".length"),
                   absl::StrCat(m.length(), " steps is more than the server's limit of ",
                                limits.max_frames, " frames (--max_frames)"));
  }
  if (m.frames() < 1 || m.frames() > 8 * static_cast<int64_t>(m.length()) ||
      m.frames() > limits.max_frames) {
    return Invalid(
        absl::StrCat(field, ".frames"),
        absl::StrCat("must be in [1, min(8 x length, ", limits.max_frames, ")], got ", m.frames()));
  }
  return CheckFloats(m.values(), static_cast<size_t>(m.length()) * kMotionChannels,
                     absl::StrCat(field, ".values"), limits);
}

// The fields v1::Codes and v1::ActorProfile share: body, view, placement and frame.
template <typename Message>
void SetStructure(const Codes& codes, Message* out) {
  out->mutable_body()->Assign(codes.body.begin(), codes.body.end());
  out->mutable_view()->Assign(codes.view.begin(), codes.view.end());
  out->mutable_placement()->set_scale(codes.placement.scale);
  out->mutable_placement()->set_start_x(codes.placement.start_x);
  out->mutable_placement()->set_start_y(codes.placement.start_y);
  out->set_width(codes.width);
  out->set_height(codes.height);
  out->set_fps(codes.fps);
}

}  // namespace

absl::StatusOr<formats::KeypointClip> ClipFromProto(const v1::KeypointSequence& seq,
                                                    absl::string_view field,
                                                    const RequestLimits& limits) {
  auto layout = LayoutFromProto(seq.layout(), absl::StrCat(field, ".layout"));
  if (!layout.ok()) return layout.status();
  const int joints = formats::JointCount(*layout);
  if (seq.joints() != joints) {
    return Invalid(absl::StrCat(field, ".joints"),
                   absl::StrCat("layout ", v1::JointLayout_Name(seq.layout()), " has ", joints,
                                " joints, got ", seq.joints()));
  }
  if (seq.frames() <= 0 || seq.frames() > limits.max_frames) {
    formats::KeypointClip length_only;
    length_only.frames = seq.frames();
    return CheckClip(length_only, field, limits);  // says what is wrong with the length
  }
  const int64_t expected = static_cast<int64_t>(seq.frames()) * joints * 3;
  if (seq.data_size() != expected) {
    return Invalid(absl::StrCat(field, ".data"),
                   absl::StrCat("expected frames x joints x 3 = ", seq.frames(), " x ", joints,
                                " x 3 = ", expected, " floats, got ", seq.data_size()));
  }
  formats::KeypointClip clip = KeypointClipFromProto(seq);
  if (auto s = CheckClip(clip, field, limits); !s.ok()) return s;
  return clip;
}

absl::Status ValidateSmoothing(double sigma, absl::string_view field, const RequestLimits& limits) {
  if (!(sigma >= 0 && sigma <= limits.max_smoothing_sigma)) {
    return Invalid(field, absl::StrCat("must be in [0, ", limits.max_smoothing_sigma,
                                       "] frames, got ", sigma));
  }
  return absl::OkStatus();
}

absl::StatusOr<Cleaning> CleaningFromProto(v1::Smoothing mode, double sigma,
                                           absl::string_view prefix, const RequestLimits& limits) {
  const std::string sigma_field = absl::StrCat(prefix, "smoothing_sigma");
  if (auto s = ValidateSmoothing(sigma, sigma_field, limits); !s.ok()) return s;
  Cleaning out;
  switch (mode) {
    case v1::SMOOTHING_UNSPECIFIED:
      if (sigma > 0) out.mode = Cleaning::Mode::kGaussian, out.sigma = sigma;
      return out;
    case v1::SMOOTHING_GAUSSIAN:
      if (!(sigma > 0)) {
        return Invalid(sigma_field, absl::StrCat("SMOOTHING_GAUSSIAN needs a sigma in (0, ",
                                                 limits.max_smoothing_sigma, "] frames, got 0"));
      }
      out.mode = Cleaning::Mode::kGaussian, out.sigma = sigma;
      return out;
    case v1::SMOOTHING_ROBUST:
    case v1::SMOOTHING_OFF:
      if (sigma != 0) {
        return Invalid(sigma_field,
                       absl::StrCat("must be 0 with ", v1::Smoothing_Name(mode),
                                    " (it is the strength of SMOOTHING_GAUSSIAN), got ", sigma));
      }
      out.mode = mode == v1::SMOOTHING_OFF ? Cleaning::Mode::kOff : Cleaning::Mode::kRobust;
      return out;
    default:
      return Invalid(absl::StrCat(prefix, "smoothing"),
                     absl::StrCat("unknown value ", static_cast<int>(mode),
                                  "; use SMOOTHING_ROBUST, SMOOTHING_OFF or SMOOTHING_GAUSSIAN"));
  }
}

void CleaningToProto(const CleaningReport& report, v1::Cleaning* out) {
  switch (report.cleaning.mode) {
    case Cleaning::Mode::kRobust:
      out->set_smoothing(v1::SMOOTHING_ROBUST);
      break;
    case Cleaning::Mode::kOff:
      out->set_smoothing(v1::SMOOTHING_OFF);
      break;
    case Cleaning::Mode::kGaussian:
      out->set_smoothing(v1::SMOOTHING_GAUSSIAN);
      out->set_smoothing_sigma(report.cleaning.sigma);
      break;
  }
  out->set_filled_points(static_cast<int32_t>(report.filled_points));
  out->set_outliers_dropped(static_cast<int32_t>(report.outliers_dropped));
  out->set_swaps_undone(static_cast<int32_t>(report.swaps_undone));
}

absl::Status ValidateYaw(double yaw, absl::string_view field) {
  if (!std::isfinite(yaw)) return Invalid(field, "must be finite (radians)");
  return absl::OkStatus();
}

absl::StatusOr<DecodeInput> DecodeInputFromProto(const v1::DecodeRequest& request,
                                                 const RequestLimits& limits) {
  const v1::Codes& a = request.codes();
  if (!request.has_codes()) return Invalid("codes", "required");
  if (!a.has_motion()) return Invalid("codes.motion", "required");
  if (auto s = CheckMotion(a.motion(), "codes.motion", limits); !s.ok()) return s;
  if (auto s = CheckFloats(a.body(), kBodyChannels, "codes.body", limits); !s.ok()) return s;
  if (auto s = CheckFloats(a.view(), kViewChannels, "codes.view", limits); !s.ok()) return s;
  if (auto s = CheckFrame(a.width(), a.height(), a.fps(), "codes", limits); !s.ok()) return s;
  const v1::Placement& p = a.placement();
  if (auto s = CheckPlacement(p, a.width(), a.height(), "codes.placement", limits); !s.ok()) {
    return s;
  }
  if (auto s = ValidateYaw(request.yaw(), "yaw"); !s.ok()) return s;
  if (auto s = CheckWeight(request.motion_weight(), "motion_weight"); !s.ok()) return s;
  if (auto s = CheckWeight(request.body_weight(), "body_weight"); !s.ok()) return s;
  if (auto s = CheckWeight(request.view_weight(), "view_weight"); !s.ok()) return s;

  const v1::Codes& b = request.blend_with();
  const bool blend_motion = request.has_blend_with() && b.has_motion();
  const bool blend_body = b.body_size() > 0, blend_view = b.view_size() > 0;
  // A weight without its part would be silently ignored: refuse it.
  for (auto [name, weight, present] : {std::tuple{"motion", request.motion_weight(), blend_motion},
                                       std::tuple{"body", request.body_weight(), blend_body},
                                       std::tuple{"view", request.view_weight(), blend_view}}) {
    if (weight != 0 && !present) {
      return Invalid(absl::StrCat(name, "_weight"),
                     absl::StrCat(weight, " given but blend_with.", name,
                                  " is absent (nothing to blend with); set blend_with.", name,
                                  " or leave ", name, "_weight at 0"));
    }
  }
  if (blend_motion) {
    if (auto s = CheckMotion(b.motion(), "blend_with.motion", limits); !s.ok()) return s;
    if (b.motion().length() != a.motion().length()) {
      return Invalid("blend_with.motion.length",
                     absl::StrCat("must equal codes.motion.length (", a.motion().length(),
                                  "), got ", b.motion().length()));
    }
  }
  if (blend_body) {
    if (auto s = CheckFloats(b.body(), kBodyChannels, "blend_with.body", limits); !s.ok()) {
      return s;
    }
  }
  if (blend_view) {
    if (auto s = CheckFloats(b.view(), kViewChannels, "blend_with.view", limits); !s.ok()) {
      return s;
    }
  }
  DecodeInput out;
  Codes& codes = out.codes;
  codes.motion.frames = a.motion().frames();
  codes.motion.length = a.motion().length();
  codes.motion.values.assign(a.motion().values().begin(), a.motion().values().end());
  codes.body.assign(a.body().begin(), a.body().end());
  codes.view.assign(a.view().begin(), a.view().end());
  codes.placement = {p.scale(), p.start_x(), p.start_y()};
  codes.width = a.width();
  codes.height = a.height();
  codes.fps = a.fps();
  if (blend_motion) {
    out.blend_with.motion.values.assign(b.motion().values().begin(), b.motion().values().end());
  }
  if (blend_body) out.blend_with.body.assign(b.body().begin(), b.body().end());
  if (blend_view) out.blend_with.view.assign(b.view().begin(), b.view().end());
  out.weights = {request.motion_weight(), request.body_weight(), request.view_weight()};
  return out;
}

void PosesToProto(int64_t frames, const std::vector<float>& xy, int width, int height, double fps,
                  v1::KeypointSequence* out) {
  out->set_layout(v1::JOINT_LAYOUT_TRANSMOMO15);
  out->set_frames(static_cast<int32_t>(frames));
  out->set_joints(kJoints);
  out->set_width(width);
  out->set_height(height);
  out->set_fps(fps);
  auto* data = out->mutable_data();
  data->Resize(static_cast<int>(frames * kJoints * 3), 0.f);
  for (int64_t i = 0; i < frames * kJoints; ++i) {
    data->Set(static_cast<int>(3 * i), xy[2 * i]);
    data->Set(static_cast<int>(3 * i + 1), xy[2 * i + 1]);
    data->Set(static_cast<int>(3 * i + 2), 1.f);
  }
}

void Joints3dToProto(int64_t frames, const std::vector<float>& xyz, v1::Sequence3d* out) {
  out->set_frames(static_cast<int32_t>(frames));
  out->set_joints(kJoints);
  out->mutable_data()->Assign(xyz.begin(), xyz.end());
}

void CodesToProto(const Codes& codes, v1::Codes* out) {
  if (codes.motion.length > 0) {
    auto* m = out->mutable_motion();
    m->set_frames(static_cast<int32_t>(codes.motion.frames));
    m->set_length(static_cast<int32_t>(codes.motion.length));
    m->mutable_values()->Assign(codes.motion.values.begin(), codes.motion.values.end());
  }
  SetStructure(codes, out);
}

void ProfileToProto(const ActorProfile& p, v1::ActorProfile* out) {
  const Codes& c = p.codes;
  out->set_actor_id(p.id);
  SetStructure(c, out);
  out->set_frames(static_cast<int32_t>(p.frames));
  out->set_created_unix_ms(p.created_unix_ms);
  out->set_model_version(p.model_version);
  out->mutable_limb_lengths()->Assign(c.limb_lengths.begin(), c.limb_lengths.end());
  if (!c.lift.empty()) {
    v1::LiftGeometry* lift = out->mutable_lift();
    lift->mutable_lengths()->Assign(c.lift.lengths.begin(), c.lift.lengths.end());
    lift->mutable_depth_lengths()->Assign(c.lift.depth_lengths.begin(), c.lift.depth_lengths.end());
    lift->set_facing(c.lift.facing);
  }
  if (c.hand_size > 0) {
    out->set_hand_size(c.hand_size);
  }
}

}  // namespace transmomo::server
