// The API's enums and the handlers' plain ones: transmomo.v1.RetargetMethod <-> RetargetMethod
// (server/handlers/retarget_runner.h) and transmomo.v1.ViewMode -> ViewMode
// (server/handlers/retarget_planning.h).
#ifndef TRANSMOMO_SERVER_API_ENUM_CONVERSION_H_
#define TRANSMOMO_SERVER_API_ENUM_CONVERSION_H_

#include "server/handlers/retarget_planning.h"
#include "server/handlers/retarget_runner.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

// The method of a plan from a request's (not UNSPECIFIED: the planning resolves that first),
// and the response's method of a plan's.
RetargetMethod MethodFromProto(v1::RetargetMethod method);
v1::RetargetMethod MethodToProto(RetargetMethod method);
// The view mode of a valid v1::ViewMode (an unknown value is VIEW_MODE_UNSPECIFIED's).
ViewMode ViewModeFromProto(v1::ViewMode mode);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_ENUM_CONVERSION_H_
