// An actor profile's codes from a cleaned clip; see actor_encoding.h.
#include "server/handlers/actor_encoding.h"

#include <utility>

#include "pose/part_transfer.h"

namespace transmomo::server {

absl::StatusOr<Codes> EncodeActor(const Engine& engine, const PreparedClip& clip,
                                  const CallContext& call) {
  auto codes = engine.Encode(clip.rows(), CodeSet::kProfile, call);
  if (!codes.ok()) return codes.status();
  codes->hand_size = pose::HandSize(clip.parts());
  return codes;
}

ActorLibrary::Reencoder ActorReencoder(const Engine& engine, CallContext call) {
  return [&engine, call = std::move(call)](const PreparedClip& clip) {
    return EncodeActor(engine, clip, call);
  };
}

}  // namespace transmomo::server
