// Enum conversions between the API and the handlers; see enum_conversion.h.
#include "server/api/enum_conversion.h"

#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"

namespace transmomo::server {
namespace {

// Each plain value beside its API value; the first row is what an unknown value maps to.
constexpr std::pair<v1::RetargetMethod, RetargetMethod> kMethods[] = {
    {v1::RETARGET_METHOD_DECODER, RetargetMethod::kDecoder},
    {v1::RETARGET_METHOD_LIFTED_LIMBS, RetargetMethod::kLiftedLimbs},
    {v1::RETARGET_METHOD_LIFTED_3D, RetargetMethod::kLifted3d},
};
constexpr std::pair<v1::ViewMode, ViewMode> kViewModes[] = {
    {v1::VIEW_MODE_TARGET, ViewMode::kTarget},
    {v1::VIEW_MODE_SOURCE, ViewMode::kSource},
    {v1::VIEW_MODE_YAW, ViewMode::kYaw},
};

}  // namespace

absl::Status ValidateMethod(v1::RetargetMethod method, const std::string& prefix) {
  if (v1::RetargetMethod_IsValid(method)) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(prefix, "method: unknown value ", method,
                   "; use RETARGET_METHOD_LIFTED_3D, RETARGET_METHOD_DECODER or "
                   "RETARGET_METHOD_LIFTED_LIMBS"));
}

RetargetMethod MethodFromProto(v1::RetargetMethod method) {
  for (const auto& [api, plain] : kMethods) {
    if (api == method) return plain;
  }
  return kMethods[0].second;
}

v1::RetargetMethod MethodToProto(RetargetMethod method) {
  for (const auto& [api, plain] : kMethods) {
    if (plain == method) return api;
  }
  return kMethods[0].first;
}

std::optional<ViewMode> ViewModeFromProto(v1::ViewMode mode) {
  for (const auto& [api, plain] : kViewModes) {
    if (api == mode) return plain;
  }
  return std::nullopt;
}

}  // namespace transmomo::server
