// Client-side proto <-> JSON; see proto_json.h.
#include "client/cli/proto_json.h"

#include <vector>

#include "absl/strings/str_cat.h"

namespace transmomo::client {

nlohmann::json CodesToJson(const v1::Codes& codes) {
  nlohmann::json steps = nlohmann::json::array();
  const auto& m = codes.motion();
  for (int l = 0; l < m.length(); ++l) {
    steps.push_back(
        std::vector<float>(m.values().begin() + l * 128, m.values().begin() + (l + 1) * 128));
  }
  return {{"format", kCodesFormat},
          {"motion", {{"frames", m.frames()}, {"length", m.length()}, {"values", steps}}},
          {"body", std::vector<float>(codes.body().begin(), codes.body().end())},
          {"view", std::vector<float>(codes.view().begin(), codes.view().end())},
          {"placement",
           {{"scale", codes.placement().scale()},
            {"start_x", codes.placement().start_x()},
            {"start_y", codes.placement().start_y()}}},
          {"width", codes.width()},
          {"height", codes.height()},
          {"fps", codes.fps()}};
}

absl::StatusOr<v1::Codes> CodesFromJson(const nlohmann::json& j, const std::string& origin) {
  try {
    if (j.value("format", "") != kCodesFormat) {
      return absl::InvalidArgumentError(
          absl::StrCat(origin, ": \"format\" must be \"", kCodesFormat, "\""));
    }
    v1::Codes c;
    const auto& m = j.at("motion");
    c.mutable_motion()->set_frames(m.at("frames").get<int>());
    c.mutable_motion()->set_length(m.at("length").get<int>());
    for (const auto& step : m.at("values")) {
      for (const auto& v : step) c.mutable_motion()->add_values(v.get<float>());
    }
    for (const auto& v : j.at("body")) c.add_body(v.get<float>());
    for (const auto& v : j.at("view")) c.add_view(v.get<float>());
    const auto& p = j.at("placement");
    c.mutable_placement()->set_scale(p.at("scale").get<float>());
    c.mutable_placement()->set_start_x(p.at("start_x").get<float>());
    c.mutable_placement()->set_start_y(p.at("start_y").get<float>());
    c.set_width(j.at("width").get<int>());
    c.set_height(j.at("height").get<int>());
    c.set_fps(j.at("fps").get<double>());
    return c;
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(origin, ": ", e.what()));
  }
}

nlohmann::json Sequence3dToJson(const v1::Sequence3d& seq) {
  nlohmann::json frames = nlohmann::json::array();
  const int j = seq.joints();
  for (int f = 0; f < seq.frames(); ++f) {
    nlohmann::json joints = nlohmann::json::array();
    for (int k = 0; k < j; ++k) {
      const float* p = &seq.data()[(f * j + k) * 3];
      joints.push_back({p[0], p[1], p[2]});
    }
    frames.push_back(std::move(joints));
  }
  return frames;
}

nlohmann::json ProfileSummaryJson(const v1::ActorProfile& p) {
  return {{"actor_id", p.actor_id()},
          {"model_version", p.model_version()},
          {"width", p.width()},
          {"height", p.height()},
          {"fps", p.fps()},
          {"frames", p.frames()},
          {"created_unix_ms", p.created_unix_ms()},
          {"placement",
           {{"scale", p.placement().scale()},
            {"start_x", p.placement().start_x()},
            {"start_y", p.placement().start_y()}}},
          {"limb_lengths", std::vector<float>(p.limb_lengths().begin(), p.limb_lengths().end())}};
}

nlohmann::json CleaningJson(const v1::Cleaning& c) {
  nlohmann::json j;
  switch (c.smoothing()) {
    case v1::SMOOTHING_OFF:
      j["smoothing"] = "off";
      break;
    case v1::SMOOTHING_GAUSSIAN:
      j["smoothing"] = "gaussian";
      j["smoothing_sigma"] = c.smoothing_sigma();
      break;
    default:  // a server older than the field cleaned with fill and optional Gaussian
      j["smoothing"] = c.smoothing() == v1::SMOOTHING_ROBUST ? "robust" : "unreported";
      break;
  }
  j["filled_points"] = c.filled_points();
  j["outliers_dropped"] = c.outliers_dropped();
  j["swaps_undone"] = c.swaps_undone();
  return j;
}

}  // namespace transmomo::client
