// The JSON profile values of older Redis stores, read (nlohmann_json); see legacy_json_profile.h.
#include "server/store/legacy_json_profile.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "server/store/profile_codec.h"
#include "server/types/clip.h"

namespace transmomo::server {
namespace {

using Json = nlohmann::ordered_json;

constexpr char kProfileFormat[] = "transmomo.actor_profile";
constexpr int kProfileFormatVersion = 1;

std::vector<float> UnpackFloats(const std::string& bytes) {
  std::vector<float> values(bytes.size() / 4);
  for (size_t i = 0; i < values.size(); ++i) {
    uint32_t bits = 0;
    for (int b = 0; b < 4; ++b) {
      bits |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[4 * i + b])) << (8 * b);
    }
    std::memcpy(&values[i], &bits, sizeof(bits));
  }
  return values;
}

// Typed fields of one stored object; every failure is DATA_LOSS naming the id.
class FieldReader {
 public:
  FieldReader(absl::string_view id, const Json& object) : id_(id), object_(object) {}

  absl::StatusOr<const Json*> Field(const char* name) const {
    auto it = object_.find(name);
    if (it == object_.end())
      return CorruptProfile(id_, absl::StrCat("field \"", name, "\" is missing"));
    return &*it;
  }
  absl::StatusOr<std::string> String(const char* name) const {
    auto f = Field(name);
    if (!f.ok()) return f.status();
    if (!(*f)->is_string()) return Mistyped(name, "a string");
    return (*f)->get<std::string>();
  }
  absl::StatusOr<int64_t> Integer(const char* name, int64_t lo, int64_t hi) const {
    auto f = Field(name);
    if (!f.ok()) return f.status();
    if (!(*f)->is_number_integer()) return Mistyped(name, "an integer");
    if ((*f)->is_number_unsigned() &&
        (*f)->get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      return CorruptProfile(id_, absl::StrCat("field \"", name, "\" is out of range"));
    }
    const int64_t v = (*f)->get<int64_t>();
    if (v < lo || v > hi)
      return CorruptProfile(id_, absl::StrCat("field \"", name, "\" is out of range"));
    return v;
  }
  absl::StatusOr<double> Number(const char* name) const {
    auto f = Field(name);
    if (!f.ok()) return f.status();
    if (!(*f)->is_number()) return Mistyped(name, "a number");
    return (*f)->get<double>();
  }
  // Base64 of exactly `expected` float32 values.
  absl::StatusOr<std::vector<float>> Floats(const char* name, size_t expected) const {
    auto text = String(name);
    if (!text.ok()) return text.status();
    std::string bytes;
    if (!absl::Base64Unescape(*text, &bytes)) {
      return CorruptProfile(id_, absl::StrCat("field \"", name, "\" is not base64"));
    }
    if (bytes.size() != expected * 4) {
      return CorruptProfile(id_, absl::StrCat(name, " has ", bytes.size(), " bytes, expected ",
                                              expected * 4, " (", expected, " floats)"));
    }
    return UnpackFloats(bytes);
  }

 private:
  absl::Status Mistyped(const char* name, const char* want) const {
    return CorruptProfile(id_, absl::StrCat("field \"", name, "\" is not ", want));
  }

  absl::string_view id_;
  const Json& object_;
};

}  // namespace

absl::StatusOr<ActorProfile> DecodeLegacyJsonProfile(absl::string_view id,
                                                     absl::string_view bytes) {
  const Json j = Json::parse(bytes.begin(), bytes.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return CorruptProfile(id, "it is not JSON");
  if (!j.is_object()) return CorruptProfile(id, "it is not a JSON object");
  FieldReader r(id, j);
  auto format = r.String("format");
  if (!format.ok()) return format.status();
  if (*format != kProfileFormat) {
    return CorruptProfile(
        id, absl::StrCat("its format is \"", *format, "\", not \"", kProfileFormat, "\""));
  }
  auto version = r.Integer("version", std::numeric_limits<int64_t>::min(),
                           std::numeric_limits<int64_t>::max());
  if (!version.ok()) return version.status();
  if (*version != kProfileFormatVersion) {
    return CorruptProfile(id, absl::StrCat("it has format version ", *version,
                                           "; this server reads ", kProfileFormatVersion));
  }
  ActorProfile p;
  auto stored_id = r.String("id");
  if (!stored_id.ok()) return stored_id.status();
  if (*stored_id != id) {
    return CorruptProfile(id, absl::StrCat("it holds the profile of \"", *stored_id, "\""));
  }
  p.id = *std::move(stored_id);
  auto body = r.Floats("body_f32le", kBodyChannels);
  if (!body.ok()) return body.status();
  p.codes.body = *std::move(body);
  auto view = r.Floats("view_f32le", kViewChannels);
  if (!view.ok()) return view.status();
  p.codes.view = *std::move(view);

  auto placement = r.Field("placement");
  if (!placement.ok()) return placement.status();
  if (!(*placement)->is_object()) return CorruptProfile(id, "field \"placement\" is not an object");
  FieldReader pr(id, **placement);
  auto scale = pr.Number("scale");
  auto start_x = pr.Number("start_x");
  auto start_y = pr.Number("start_y");
  for (const auto* v : {&scale, &start_x, &start_y}) {
    if (!v->ok()) return v->status();
  }
  p.codes.placement.scale = static_cast<float>(*scale);
  p.codes.placement.start_x = static_cast<float>(*start_x);
  p.codes.placement.start_y = static_cast<float>(*start_y);

  constexpr int64_t kIntMin = std::numeric_limits<int>::min();
  constexpr int64_t kIntMax = std::numeric_limits<int>::max();
  constexpr int64_t kI64Min = std::numeric_limits<int64_t>::min();
  constexpr int64_t kI64Max = std::numeric_limits<int64_t>::max();
  auto width = r.Integer("width", kIntMin, kIntMax);
  auto height = r.Integer("height", kIntMin, kIntMax);
  auto frames = r.Integer("frames", kI64Min, kI64Max);
  auto created = r.Integer("created_unix_ms", kI64Min, kI64Max);
  for (const auto* v : {&width, &height, &frames, &created}) {
    if (!v->ok()) return v->status();
  }
  p.codes.width = static_cast<int>(*width);
  p.codes.height = static_cast<int>(*height);
  p.frames = *frames;
  p.created_unix_ms = *created;
  auto fps = r.Number("fps");
  if (!fps.ok()) return fps.status();
  p.codes.fps = *fps;
  auto model_version = r.String("model_version");
  if (!model_version.ok()) return model_version.status();
  p.model_version = *std::move(model_version);
  if (j.contains("limb_lengths_f32le")) {  // absent in values written before it existed
    auto limb_lengths = r.Floats("limb_lengths_f32le", kLimbGroups);
    if (!limb_lengths.ok()) return limb_lengths.status();
    p.codes.limb_lengths = *std::move(limb_lengths);
  }
  if (j.contains("lift")) {  // absent in values written before it existed
    if (!j["lift"].is_object()) return CorruptProfile(id, "\"lift\" is not an object");
    FieldReader lift(id, j["lift"]);
    auto lengths = lift.Floats("lengths_f32le", kLimbGroups);
    if (!lengths.ok()) return lengths.status();
    auto depth_lengths = lift.Floats("depth_lengths_f32le", kLimbGroups);
    if (!depth_lengths.ok()) return depth_lengths.status();
    auto facing = lift.Number("facing");
    if (!facing.ok()) return facing.status();
    p.codes.lift.lengths = *std::move(lengths);
    p.codes.lift.depth_lengths = *std::move(depth_lengths);
    p.codes.lift.facing = static_cast<float>(*facing);
  }
  if (j.contains("keypoints_b64")) {  // absent in values written before it existed
    auto text = r.String("keypoints_b64");
    if (!text.ok()) return text.status();
    if (!absl::Base64Unescape(*text, &p.keypoints)) {
      return CorruptProfile(id, "\"keypoints_b64\" is not base64");
    }
  }
  if (j.contains("hand_size")) {  // absent without hands, and in values written before it
    auto hand = r.Number("hand_size");
    if (!hand.ok()) return hand.status();
    if (!(*hand >= 0)) return CorruptProfile(id, "\"hand_size\" is negative");
    p.codes.hand_size = static_cast<float>(*hand);
  }
  return p;
}

}  // namespace transmomo::server
