// An actor profile: what the service keeps of a target sequence so that later retargets onto
// it need only the source. Plain C++.
#ifndef TRANSMOMO_SERVER_TYPES_ACTOR_PROFILE_H_
#define TRANSMOMO_SERVER_TYPES_ACTOR_PROFILE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "server/types/clip.h"

namespace transmomo::server {

struct ActorProfile {
  std::string id;  // see actor_id.h
  // The body's codes as Engine::Encode(CodeSet::kProfile) makes them, without a motion code:
  // body [256] and view [8] codes, the placement in pixels of its frame (width x height, fps),
  // 3D limb lengths [8] and lift geometry (what the lifted methods need; empty for a profile
  // stored by a server older than those methods), and its detection's hand size (0 = no hands).
  Codes codes;
  int64_t frames = 0;  // frames of the sequence it was made from
  int64_t created_unix_ms = 0;
  std::string model_version;  // the model that computed the codes
  // The cleaned keypoints it was made from, packed (store/keypoint_pack.h), so that a server
  // with another model version can make it again; empty for a profile stored by a server older
  // than that (it cannot be re-encoded).
  std::string keypoints;

  bool operator==(const ActorProfile& o) const {
    const Codes &a = codes, &b = o.codes;
    return id == o.id && a.body == b.body && a.view == b.view &&
           a.placement.scale == b.placement.scale && a.placement.start_x == b.placement.start_x &&
           a.placement.start_y == b.placement.start_y && a.width == b.width &&
           a.height == b.height && a.fps == b.fps && a.limb_lengths == b.limb_lengths &&
           a.lift == b.lift && a.hand_size == b.hand_size && a.motion.values == b.motion.values &&
           frames == o.frames && created_unix_ms == o.created_unix_ms &&
           model_version == o.model_version && keypoints == o.keypoints;
  }
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_ACTOR_PROFILE_H_
