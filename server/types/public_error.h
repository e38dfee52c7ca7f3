// Errors whose message may reach the client as is. At the gRPC edge (status_util.h) INTERNAL
// and UNKNOWN errors are logged and replaced by a generic message, since they can carry server
// details (database paths, LibTorch exception texts); an error marked with ClientVisible keeps
// its message. Plain Abseil: usable below the gRPC edge (the engine, the stores).
#ifndef TRANSMOMO_SERVER_TYPES_PUBLIC_ERROR_H_
#define TRANSMOMO_SERVER_TYPES_PUBLIC_ERROR_H_

#include "absl/status/status.h"
#include "absl/strings/cord.h"

namespace transmomo::server {

inline constexpr char kClientVisiblePayload[] = "transmomo.dev/client-visible";

inline absl::Status ClientVisible(absl::Status s) {
  if (!s.ok()) s.SetPayload(kClientVisiblePayload, absl::Cord("1"));
  return s;
}

inline bool IsClientVisible(const absl::Status& s) {
  return s.GetPayload(kClientVisiblePayload).has_value();
}

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_PUBLIC_ERROR_H_
