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
  std::string id;             // see actor_id.h
  std::vector<float> body;    // structure code [256]
  std::vector<float> view;    // view code [8]
  Placement placement;        // pixels of the frame below
  int width = 0, height = 0;  // frame, pixels
  double fps = 0;
  int64_t frames = 0;  // frames of the sequence it was made from
  int64_t created_unix_ms = 0;
  std::string model_version;  // the model that computed the codes
  // 3D limb lengths [8] in body heights (Codes::limb_lengths), what a lifted-limbs retarget
  // needs; empty for a profile stored by a server older than that method.
  std::vector<float> limb_lengths;
  // What a lifted-3D retarget needs (Codes::lift); empty for a profile stored by a server
  // older than that method.
  LiftGeometry lift;
  // The cleaned keypoints it was made from, packed (store/keypoint_pack.h), so that a server
  // with another model version can make it again; empty for a profile stored by a server older
  // than that (it cannot be re-encoded).
  std::string keypoints;
  // Its detection's hand size, pixels of the frame above (Codes::hand_size); 0 = no hands.
  float hand_size = 0;

  bool operator==(const ActorProfile& o) const {
    return id == o.id && body == o.body && view == o.view && placement.scale == o.placement.scale &&
           placement.start_x == o.placement.start_x && placement.start_y == o.placement.start_y &&
           width == o.width && height == o.height && fps == o.fps && frames == o.frames &&
           created_unix_ms == o.created_unix_ms && model_version == o.model_version &&
           limb_lengths == o.limb_lengths && lift == o.lift && keypoints == o.keypoints &&
           hand_size == o.hand_size;
  }
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_ACTOR_PROFILE_H_
