// The conversion layer between the wire API (transmomo.v1 protos) and the service's plain
// types (server/types/clip.h, server/types/actor_profile.h), with request validation: every error
// is INVALID_ARGUMENT and its message starts with the offending field's path (e.g. "source.data:
// frame 3 joint 7 x is NaN"). No LibTorch here.
#ifndef TRANSMOMO_SERVER_API_PROTO_CONVERSION_H_
#define TRANSMOMO_SERVER_API_PROTO_CONVERSION_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "formats/keypoint_clip.h"
#include "server/types/actor_profile.h"
#include "server/types/clip.h"
#include "server/types/request_limits.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

// A keypoint sequence in any accepted layout as the one pose type, its layout kept: the layout
// and joint count, the frames and the data's size checked here, the rest by CheckClip
// (clip_checks.h: limits, frame, rate, every point's values, the hands and face).
absl::StatusOr<formats::KeypointClip> ClipFromProto(const v1::KeypointSequence& seq,
                                                    absl::string_view field,
                                                    const RequestLimits& limits);

// Smoothing sigma in [0, limits.max_smoothing_sigma] frames.
absl::Status ValidateSmoothing(double sigma, absl::string_view field, const RequestLimits& limits);
// A request's cleaning: its `smoothing` mode and `smoothing_sigma` (fields prefix + "smoothing"
// and prefix + "smoothing_sigma"): UNSPECIFIED is kRobust, or kGaussian when sigma > 0; a sigma
// only with SMOOTHING_GAUSSIAN, which needs one in (0, max]. INVALID_ARGUMENT naming the field.
absl::StatusOr<Cleaning> CleaningFromProto(v1::Smoothing mode, double sigma,
                                           absl::string_view prefix, const RequestLimits& limits);
void CleaningToProto(const CleaningReport& report, v1::Cleaning* out);
// A finite yaw (radians).
absl::Status ValidateYaw(double yaw, absl::string_view field);

// A DecodeRequest's codes, the codes they are blended with (parts left empty where blend_with
// has none) and the weights, validated (shapes, finite values of at most
// limits.max_code_magnitude, placement scale in (0, limits.max_placement_scale], start within
// max_coordinate_factor frame sizes, weights in [0, 1] and only for parts present in
// blend_with).
struct DecodeInput {
  Codes codes;
  Codes blend_with;  // motion, body and view only
  CodeWeights weights;
};
absl::StatusOr<DecodeInput> DecodeInputFromProto(const v1::DecodeRequest& request,
                                                 const RequestLimits& limits);

// Poses [frames, 15, 2] pixels -> a TRANSMOMO15 sequence with confidence 1.
void PosesToProto(int64_t frames, const std::vector<float>& xy, int width, int height, double fps,
                  v1::KeypointSequence* out);
// Joints [frames, 15, 3] -> Sequence3d.
void Joints3dToProto(int64_t frames, const std::vector<float>& xyz, v1::Sequence3d* out);
void CodesToProto(const Codes& codes, v1::Codes* out);
void ProfileToProto(const ActorProfile& profile, v1::ActorProfile* out);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_PROTO_CONVERSION_H_
