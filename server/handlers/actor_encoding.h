// The codes of an actor profile made from a cleaned clip, the one way the server makes them:
// for CreateActor, and again from a profile's stored keypoints when this server's model differs
// from the one that made it (ActorLibrary::LoadUsable), each under its own caller's deadline and
// cancellation. Plain C++ types; the model work runs on the engine.
#ifndef TRANSMOMO_SERVER_HANDLERS_ACTOR_ENCODING_H_
#define TRANSMOMO_SERVER_HANDLERS_ACTOR_ENCODING_H_

#include "absl/status/statusor.h"
#include "server/actors/actor_library.h"
#include "server/engine/engine.h"
#include "server/types/clip.h"

namespace transmomo::server {

// One structure-only encode of `clip` with the limb lengths and lift geometry that the lifted
// methods' retargets onto it need, and its hand size (pixels; 0 when its detection has no hands),
// what hands carried onto the body are scaled to. The engine's errors (DEADLINE_EXCEEDED and
// CANCELLED as `call` says).
absl::StatusOr<Codes> EncodeActor(const Engine& engine, const PreparedClip& clip,
                                  const CallContext& call);

// EncodeActor as ActorLibrary's Reencoder for the call `call` (copied): the engine must outlive
// it.
ActorLibrary::Reencoder ActorReencoder(const Engine& engine, CallContext call);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_ACTOR_ENCODING_H_
