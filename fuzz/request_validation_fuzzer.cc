// libFuzzer target "request_validation": the server's request checks that need no model, on any
// request of the transmomo.v1.Retargeter API.
//
// Input: either a first line naming the message ("RetargetRequest", "EncodeRequest",
// "DecodeRequest", "RenderViewRequest", "CreateActorRequest", "GetActorRequest",
// "ListActorsRequest", "DeleteActorRequest", "RetargetSceneRequest") followed by the message in
// protobuf text format (how the seeds in tests/fuzz/regressions/request_validation/ are
// written), or a first byte below 0x20 whose value modulo 9 picks the message in that order,
// followed by its binary wire encoding (what the server receives).
//
// Every field goes through the conversion / validation function the service calls on it
// (server/api/proto_conversion.h, file_conversion.h for the keypoint files,
// server/store/actor_id.h, a scene's casting server/handlers/scene_casting.h), with the server's
// default limits and with tight ones. The RPC-level checks written inline in
// server/api/retargeter_service.cc (view mode, yaw without VIEW_MODE_YAW, render sizes and
// pixels, yaws per frame, page size and page token, a retarget method) are in an anonymous
// namespace or need the model: they are tested by tests/server/validation_test.cc and
// scene_test.cc, not here.
//
// Invariants checked (a failure aborts): every error is INVALID_ARGUMENT and its message starts
// with the field's path; an accepted sequence gives a clip of the promised sizes with finite
// pixels within the coordinate bound and confidences in [0, 1]; accepted codes have the right
// sizes and finite values within the magnitude limit; an accepted actor id obeys the id rules
// (re-checked here independently) and its store id stays within the tenant's namespace; an
// accepted scene's cast gives each of its people (each an accepted clip) at most one existing
// target, only to people seen in enough frames, within the people limit, and leaves out only
// people the source shows.
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <string>
#include <string_view>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "formats/keypoint_clip.h"
#include "formats/keypoint_layouts.h"
#include "fuzz/fuzz_support.h"
#include "server/api/clip_checks.h"
#include "server/api/file_conversion.h"
#include "server/api/proto_conversion.h"
#include "server/handlers/scene_casting.h"
#include "server/store/actor_id.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::fuzz {
namespace {

namespace v1 = ::transmomo::v1;
using server::RequestLimits;

// Text-format syntax errors are an expected refusal: no log line per input.
class SilentErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
};

RequestLimits TightLimits() {
  RequestLimits l;
  l.max_frames = 16;
  l.max_smoothing_sigma = 2;
  l.max_frame_size = 64;
  l.max_coordinate_factor = 1.5;
  l.max_code_magnitude = 3;
  l.max_placement_scale = 100;
  l.max_scene_people = 1;
  return l;
}

// OK, or INVALID_ARGUMENT naming `field` first ("field: ..." or "field.sub: ...").
void CheckRefusal(const absl::Status& s, absl::string_view field) {
  if (s.ok()) return;
  FUZZ_CHECK(s.code() == absl::StatusCode::kInvalidArgument, s.ToString());
  const absl::string_view msg = s.message();
  FUZZ_CHECK(absl::StartsWith(msg, absl::StrCat(field, ": ")) ||
                 absl::StartsWith(msg, absl::StrCat(field, ".")),
             absl::StrCat("message does not start with \"", field, "\": ", msg));
}

// What an accepted clip must be: within the limits, its shapes valid, our 15 joints of it (what
// the engine cleans) finite and within the coordinate bound.
void CheckAcceptedClip(const formats::KeypointClip* clip, const RequestLimits& limits) {
  FUZZ_CHECK(clip->frames >= 1 && clip->frames <= limits.max_frames, "frames");
  FUZZ_CHECK(clip->width >= 1 && clip->width <= limits.max_frame_size, "width");
  FUZZ_CHECK(clip->height >= 1 && clip->height <= limits.max_frame_size, "height");
  FUZZ_CHECK(clip->fps > 0 && std::isfinite(clip->fps), "fps");
  FUZZ_CHECK(formats::ValidateClip(*clip).ok(), "the clip's shapes");
  // What the engine cleans: our 15 joints of the clip's layout (joints or midpoints of joints:
  // still within the bound).
  const std::vector<float> ours =
      formats::ToTransmomo15(clip->layout, clip->frames, clip->data.data());
  const size_t points = static_cast<size_t>(clip->frames) * server::kJoints;
  FUZZ_CHECK(ours.size() == 3 * points, "our joints' size");
  for (size_t i = 0; i < points; ++i) {
    const float x = ours[3 * i], y = ours[3 * i + 1], c = ours[3 * i + 2];
    FUZZ_CHECK(std::isfinite(x) && std::isfinite(y), absl::StrCat("point ", i, " not finite"));
    FUZZ_CHECK(std::abs(x) <= limits.max_coordinate_factor * clip->width &&
                   std::abs(y) <= limits.max_coordinate_factor * clip->height,
               absl::StrCat("point ", i, " outside the coordinate bound: ", x, ", ", y));
    FUZZ_CHECK(c >= 0 && c <= 1, absl::StrCat("confidence ", i, " = ", c));
  }
}

// Runs ClipFromProto; true when the sequence is accepted.
bool CheckSequence(const v1::KeypointSequence& seq, absl::string_view field,
                   const RequestLimits& limits) {
  absl::StatusOr<formats::KeypointClip> clip = server::ClipFromProto(seq, field, limits);
  CheckRefusal(clip.status(), field);
  if (!clip.ok()) return false;
  CheckAcceptedClip(&*clip, limits);
  return true;
}

// Runs ClipOrFile; true when accepted, the clip then in *accepted (when given). The file's
// refusals name `file_field`.
bool CheckSequenceOrFile(bool has_sequence, const v1::KeypointSequence& seq, bool has_file,
                         const v1::KeypointFile& file, const std::string& field,
                         const std::string& file_field, const RequestLimits& limits,
                         formats::KeypointClip* accepted = nullptr) {
  absl::StatusOr<formats::KeypointClip> got =
      server::ClipOrFile(has_sequence, seq, has_file, file, field, file_field, limits);
  if (!got.ok()) {
    FUZZ_CHECK(got.status().code() == absl::StatusCode::kInvalidArgument, got.status().ToString());
    const std::string msg(got.status().message());
    FUZZ_CHECK(absl::StartsWith(msg, field) || absl::StartsWith(msg, file_field) ||
                   absl::StartsWith(msg, "set "),
               absl::StrCat("message names no field: ", msg));
    return false;
  }
  CheckAcceptedClip(&*got, limits);
  if (accepted != nullptr) *accepted = *std::move(got);
  return true;
}

bool IsIdChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

bool CheckActorId(const std::string& id, absl::string_view field) {
  const absl::Status s = server::ValidateActorId(id, field);
  CheckRefusal(s, field);
  if (!s.ok()) return false;
  FUZZ_CHECK(!id.empty() && id.size() <= server::kMaxActorIdLength, "id length");
  FUZZ_CHECK(id[0] != '.', "id starts with '.'");
  for (char c : id) FUZZ_CHECK(IsIdChar(c), absl::StrCat("id character ", static_cast<int>(c)));
  const std::string store_id = server::StoreId("tenant", id);
  FUZZ_CHECK(absl::StartsWith(store_id, server::TenantPrefix("tenant")) &&
                 store_id.find('/', 7) == std::string::npos,
             "store id leaves the tenant's namespace");
  FUZZ_CHECK(server::StoreId("", id) == id, "tenant \"\" store id");
  return true;
}

// A request's cleaning (smoothing mode and sigma, CleaningFromProto): refusals name one of
// the two fields; an accepted one has a sigma in range, and a Gaussian exactly when asked for
// (or a positive sigma with the mode unset).
bool CheckCleaning(int mode, double sigma, const std::string& prefix, const RequestLimits& limits) {
  const auto c = server::CleaningFromProto(static_cast<v1::Smoothing>(mode), sigma, prefix, limits);
  if (!c.ok()) {
    const std::string m(c.status().message());
    FUZZ_CHECK(c.status().code() == absl::StatusCode::kInvalidArgument, "cleaning code");
    FUZZ_CHECK(absl::StartsWith(m, prefix + "smoothing"), absl::StrCat("cleaning field: ", m));
    return false;
  }
  FUZZ_CHECK(sigma >= 0 && sigma <= limits.max_smoothing_sigma, "sigma accepted");
  const bool gaussian = mode == v1::SMOOTHING_GAUSSIAN || (mode == 0 && sigma > 0);
  FUZZ_CHECK(gaussian == (c->mode == server::Cleaning::Mode::kGaussian), "cleaning mode");
  FUZZ_CHECK(!gaussian || c->sigma == sigma, "cleaning sigma");
  return true;
}

bool CheckYaw(double yaw, absl::string_view field) {
  const absl::Status s = server::ValidateYaw(yaw, field);
  CheckRefusal(s, field);
  FUZZ_CHECK(s.ok() == std::isfinite(yaw), "yaw");
  return s.ok();
}

bool CheckCodesValues(const std::vector<float>& v, size_t expected, const char* what,
                      const RequestLimits& limits) {
  FUZZ_CHECK(v.size() == expected, absl::StrCat(what, " size ", v.size()));
  for (float x : v) {
    // A blend (1 - w) a + w b of two values within the bound stays within it (to rounding).
    FUZZ_CHECK(std::isfinite(x) && std::abs(x) <= limits.max_code_magnitude * (1 + 1e-6),
               absl::StrCat(what, " value ", x));
  }
  return true;
}

bool CheckDecode(const v1::DecodeRequest& req, const RequestLimits& limits) {
  absl::StatusOr<server::DecodeInput> input = server::DecodeInputFromProto(req, limits);
  if (!input.ok()) {
    FUZZ_CHECK(input.status().code() == absl::StatusCode::kInvalidArgument,
               input.status().ToString());
    const absl::string_view msg = input.status().message();
    bool named = false;
    for (const char* field :
         {"codes", "blend_with", "yaw", "motion_weight", "body_weight", "view_weight"}) {
      named = named || absl::StartsWith(msg, field);
    }
    FUZZ_CHECK(named, absl::StrCat("message names no field: ", msg));
    return false;
  }
  // What Decode runs: the codes blended as asked.
  const Codes blended = BlendedCodes(input->codes, input->blend_with, input->weights);
  FUZZ_CHECK(blended.motion.length >= 3, "motion length");
  FUZZ_CHECK(blended.motion.frames >= 1 && blended.motion.frames <= 8 * blended.motion.length &&
                 blended.motion.frames <= limits.max_frames,
             "motion frames");
  CheckCodesValues(blended.motion.values,
                   static_cast<size_t>(blended.motion.length) * server::kMotionChannels, "motion",
                   limits);
  CheckCodesValues(blended.body, server::kBodyChannels, "body", limits);
  CheckCodesValues(blended.view, server::kViewChannels, "view", limits);
  FUZZ_CHECK(blended.placement.scale > 0 && blended.placement.scale <= limits.max_placement_scale,
             "placement scale");
  FUZZ_CHECK(std::isfinite(blended.placement.start_x) && std::isfinite(blended.placement.start_y),
             "placement start");
  FUZZ_CHECK(blended.width >= 1 && blended.height >= 1 && blended.fps > 0, "codes frame");
  FUZZ_CHECK(std::isfinite(req.yaw()), "yaw accepted");
  // The response side of Decode: codes back to the wire.
  v1::Codes back;
  server::CodesToProto(blended, &back);
  FUZZ_CHECK(back.motion().values_size() == static_cast<int>(blended.motion.values.size()),
             "CodesToProto");
  return true;
}

// The target of a RetargetRequest or a SceneTarget (the same three fields): an actor id, an
// inline sequence or a file; false when unset or refused.
template <typename WithTarget>
bool CheckTarget(const WithTarget& t, const std::string& prefix, const RequestLimits& limits) {
  switch (t.target_case()) {
    case WithTarget::kActorId:
      return CheckActorId(t.actor_id(), prefix + "actor_id");
    case WithTarget::kTargetSequence:
      return CheckSequence(t.target_sequence(), prefix + "target_sequence", limits);
    case WithTarget::kTargetFile:
      return CheckSequenceOrFile(false, t.target_sequence(), true, t.target_file(),
                                 prefix + "target_sequence", prefix + "target_file", limits);
    default:
      return false;
  }
}

// The model-free checks of PlanRetarget (RetargetRequest, and RenderView's retarget).
bool CheckRetarget(const v1::RetargetRequest& req, const std::string& prefix,
                   const RequestLimits& limits) {
  bool ok = CheckCleaning(req.smoothing(), req.smoothing_sigma(), prefix, limits);
  ok &= CheckYaw(req.yaw(), prefix + "yaw");
  ok &= CheckSequenceOrFile(req.has_source(), req.source(), req.has_source_file(),
                            req.source_file(), prefix + "source", prefix + "source_file", limits);
  return CheckTarget(req, prefix, limits) && ok;
}

// The model-free checks of PlanSceneFields (RetargetSceneRequest, and RenderView's scene): the
// cleaning, every target's field, source_file.person unset, the source read with everyone, and
// the cast of its tracks onto the targets (CastScene).
bool CheckScene(const v1::RetargetSceneRequest& req, const std::string& prefix,
                const RequestLimits& limits) {
  bool ok = CheckCleaning(req.smoothing(), req.smoothing_sigma(), prefix, limits);
  std::vector<std::vector<int>> target_tracks;
  for (int i = 0; i < req.targets_size(); ++i) {
    const v1::SceneTarget& t = req.targets(i);
    const std::string field = absl::StrCat(prefix, "targets[", i, "].");
    ok &= CheckTarget(t, field, limits);
    target_tracks.emplace_back(t.tracks().begin(), t.tracks().end());
  }
  ok &= !(req.has_source_file() && req.source_file().person() != 0);
  formats::KeypointClip source;
  if (req.has_source_file() && !req.has_source()) {
    auto everyone = server::ClipFromFile(req.source_file(), prefix + "source_file", limits,
                                         /*every_person=*/true);
    CheckRefusal(everyone.status(), prefix + "source_file");
    if (!everyone.ok()) return false;
    CheckAcceptedClip(&*everyone, limits);
    source = *std::move(everyone);
  } else if (!CheckSequenceOrFile(req.has_source(), req.source(), req.has_source_file(),
                                  req.source_file(), prefix + "source", prefix + "source_file",
                                  limits, &source)) {
    return false;
  }
  const formats::KeypointClip scene = formats::AsScene(std::move(source));
  FUZZ_CHECK(scene.everyone.size() == scene.people.size(), "a clip per person");
  auto cast = server::CastScene(target_tracks, scene.people, limits.max_scene_people);
  if (!cast.ok()) {
    FUZZ_CHECK(cast.status().code() == absl::StatusCode::kInvalidArgument, "cast code");
    FUZZ_CHECK(absl::StartsWith(cast.status().message(), "targets"),
               absl::StrCat("cast message names no target: ", cast.status().message()));
    return false;
  }
  FUZZ_CHECK(
      !cast->roles.empty() && static_cast<int>(cast->roles.size()) <= limits.max_scene_people,
      "cast size");
  std::vector<int> cast_times(scene.people.size(), 0);
  auto index_of = [&](int track) {
    for (size_t p = 0; p < scene.people.size(); ++p) {
      if (scene.people[p].track == track) return static_cast<int>(p);
    }
    return -1;
  };
  const bool everyone_onto_one = req.targets_size() == 1 && req.targets(0).tracks_size() == 0;
  int cleaned = 0;
  for (const server::SceneRole& role : cast->roles) {
    const int p = index_of(role.track);
    FUZZ_CHECK(p >= 0, absl::StrCat("cast track ", role.track, " does not exist"));
    FUZZ_CHECK(++cast_times[p] == 1, absl::StrCat("track ", role.track, " cast twice"));
    FUZZ_CHECK(scene.people[p].seen_frames >= server::kMinScenePersonFrames, "cast too short");
    FUZZ_CHECK(role.target >= 0 && role.target < req.targets_size(), "cast target");
    // Each cast person's clip is checked as the service checks it before cleaning it.
    const std::string field = absl::StrCat(prefix, req.has_source_file() ? "source_file" : "source",
                                           ": track ", role.track);
    const absl::Status checked = server::CheckClip(scene.everyone[p], field, limits);
    CheckRefusal(checked, field);
    if (checked.ok()) {
      CheckAcceptedClip(&scene.everyone[p], limits);
      ++cleaned;
    } else if (!everyone_onto_one) {
      ok = false;  // with one target for everyone such a person is left out instead
    }
  }
  ok &= cleaned > 0;
  for (const auto& left : cast->left_out) {
    const int p = index_of(left.track);
    FUZZ_CHECK(p >= 0 && cast_times[p] == 0, absl::StrCat("left out track ", left.track));
    FUZZ_CHECK(!left.reason.empty(), "left out without a reason");
  }
  return ok;
}

enum Kind {
  kRetarget,
  kEncode,
  kDecode,
  kRenderView,
  kCreate,
  kGet,
  kList,
  kDelete,
  kScene,
  kKinds
};
constexpr const char* kNames[kKinds] = {
    "RetargetRequest",   "EncodeRequest",      "DecodeRequest",
    "RenderViewRequest", "CreateActorRequest", "GetActorRequest",
    "ListActorsRequest", "DeleteActorRequest", "RetargetSceneRequest"};

template <typename Message>
bool Parse(std::string_view payload, bool text, Message* m) {
  if (!text) return m->ParseFromArray(payload.data(), static_cast<int>(payload.size()));
  google::protobuf::TextFormat::Parser parser;
  SilentErrors errors;
  parser.RecordErrorsTo(&errors);
  return parser.ParseFromString(std::string(payload), m);
}

// Parses the payload as request kind `kind` and runs its checks; false when the request is
// refused (or is no such message).
bool Run(Kind kind, std::string_view payload, bool text, const RequestLimits& limits) {
  switch (kind) {
    case kRetarget: {
      v1::RetargetRequest req;
      return Parse(payload, text, &req) && CheckRetarget(req, "", limits);
    }
    case kEncode: {
      v1::EncodeRequest req;
      if (!Parse(payload, text, &req)) return false;
      bool ok = CheckSequenceOrFile(req.has_sequence(), req.sequence(), req.has_sequence_file(),
                                    req.sequence_file(), "sequence", "sequence_file", limits);
      return CheckCleaning(req.smoothing(), req.smoothing_sigma(), "", limits) && ok;
    }
    case kDecode: {
      v1::DecodeRequest req;
      return Parse(payload, text, &req) && CheckDecode(req, limits);
    }
    case kRenderView: {
      v1::RenderViewRequest req;
      if (!Parse(payload, text, &req)) return false;
      bool ok = true;
      for (int i = 0; i < req.yaws_size(); ++i) {
        ok &= CheckYaw(req.yaws(i), absl::StrCat("yaws[", i, "]"));
      }
      if (req.has_sequence() || req.has_sequence_file()) {
        ok &= CheckSequenceOrFile(req.has_sequence(), req.sequence(), req.has_sequence_file(),
                                  req.sequence_file(), "sequence", "sequence_file", limits);
        ok &= CheckCleaning(req.smoothing(), req.smoothing_sigma(), "", limits);
      } else if (req.has_retarget()) {
        ok &= CheckRetarget(req.retarget(), "retarget.", limits);
      } else if (req.has_scene()) {
        ok &= CheckScene(req.scene(), "scene.", limits);
      } else {
        ok = false;
      }
      return ok;
    }
    case kCreate: {
      v1::CreateActorRequest req;
      if (!Parse(payload, text, &req)) return false;
      bool ok = CheckActorId(req.actor_id(), "actor_id");
      ok &= CheckSequenceOrFile(req.has_sequence(), req.sequence(), req.has_sequence_file(),
                                req.sequence_file(), "sequence", "sequence_file", limits);
      return CheckCleaning(req.smoothing(), req.smoothing_sigma(), "", limits) && ok;
    }
    case kGet: {
      v1::GetActorRequest req;
      return Parse(payload, text, &req) && CheckActorId(req.actor_id(), "actor_id");
    }
    case kList: {
      // page_size and page_token are checked inline in the service (see the top comment).
      v1::ListActorsRequest req;
      return Parse(payload, text, &req) && req.page_size() >= 0 &&
             req.page_size() <= limits.max_page_size;
    }
    case kDelete: {
      v1::DeleteActorRequest req;
      return Parse(payload, text, &req) && CheckActorId(req.actor_id(), "actor_id");
    }
    case kScene: {
      v1::RetargetSceneRequest req;
      return Parse(payload, text, &req) && CheckScene(req, "", limits);
    }
    default:
      return false;
  }
}

}  // namespace
}  // namespace transmomo::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace transmomo::fuzz;  // NOLINT(build/namespaces)
  const std::string_view input = AsText(data, size);
  if (input.empty()) {
    SetOutcome(false);
    return 0;
  }
  Kind kind = kKinds;
  std::string_view payload;
  bool text = false;
  if (static_cast<unsigned char>(input[0]) < 0x20) {
    kind = static_cast<Kind>(static_cast<unsigned char>(input[0]) % kKinds);
    payload = input.substr(1);
  } else {
    const size_t eol = input.find('\n');
    const std::string_view name = input.substr(0, eol);
    for (int k = 0; k < kKinds; ++k) {
      if (name == kNames[k]) kind = static_cast<Kind>(k);
    }
    payload = eol == std::string_view::npos ? std::string_view() : input.substr(eol + 1);
    text = true;
  }
  if (kind == kKinds) {
    SetOutcome(false);
    return 0;
  }
  const bool accepted = Run(kind, payload, text, transmomo::server::RequestLimits{});
  Run(kind, payload, text, TightLimits());
  SetOutcome(accepted);
  return 0;
}
