// The API's enums and the model's plain ones (model/inference.h): transmomo.v1.RetargetMethod <->
// RetargetMethod and transmomo.v1.ViewMode -> ViewMode.
#ifndef TRANSMOMO_SERVER_API_ENUM_CONVERSION_H_
#define TRANSMOMO_SERVER_API_ENUM_CONVERSION_H_

#include <optional>
#include <string>

#include "absl/status/status.h"

#include "model/inference.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

// The method of a plan from a request's (not UNSPECIFIED: the planning resolves that first),
// and the response's method of a plan's.
RetargetMethod MethodFromProto(v1::RetargetMethod method);
v1::RetargetMethod MethodToProto(RetargetMethod method);
// OK for a known method (UNSPECIFIED included), else INVALID_ARGUMENT "<prefix>method: unknown
// value N; use ..." (Retarget's and RetargetScene's `method`).
absl::Status ValidateMethod(v1::RetargetMethod method, const std::string& prefix);
// The view mode of a v1::ViewMode; nullopt for VIEW_MODE_UNSPECIFIED (and an unknown value).
std::optional<ViewMode> ViewModeFromProto(v1::ViewMode mode);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_ENUM_CONVERSION_H_
