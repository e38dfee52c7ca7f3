// Enum conversions between the API and the handlers; see enum_conversion.h.
#include "server/api/enum_conversion.h"

namespace transmomo::server {

RetargetMethod MethodFromProto(v1::RetargetMethod method) {
  switch (method) {
    case v1::RETARGET_METHOD_LIFTED_LIMBS:
      return RetargetMethod::kLiftedLimbs;
    case v1::RETARGET_METHOD_LIFTED_3D:
      return RetargetMethod::kLifted3d;
    default:
      return RetargetMethod::kDecoder;
  }
}

ViewMode ViewModeFromProto(v1::ViewMode mode) {
  switch (mode) {
    case v1::VIEW_MODE_TARGET:
      return ViewMode::kTarget;
    case v1::VIEW_MODE_SOURCE:
      return ViewMode::kSource;
    case v1::VIEW_MODE_YAW:
      return ViewMode::kYaw;
    default:
      return ViewMode::kUnspecified;
  }
}

v1::RetargetMethod MethodToProto(RetargetMethod method) {
  switch (method) {
    case RetargetMethod::kLiftedLimbs:
      return v1::RETARGET_METHOD_LIFTED_LIMBS;
    case RetargetMethod::kLifted3d:
      return v1::RETARGET_METHOD_LIFTED_3D;
    case RetargetMethod::kDecoder:
      break;
  }
  return v1::RETARGET_METHOD_DECODER;
}

}  // namespace transmomo::server
