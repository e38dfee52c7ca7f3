// The actor profiles of the store fixtures in testdata/release_stores/: an SQLite database and
// Redis values that the release before the serialized profile (StoredProfile) wrote, one
// profile with every field and one with only the fields of the first stored profiles. The
// store tests read those files back and compare with these values.
#ifndef TRANSMOMO_TESTS_SERVER_RELEASE_PROFILES_H_
#define TRANSMOMO_TESTS_SERVER_RELEASE_PROFILES_H_

#include <cmath>
#include <string>
#include <vector>

#include "server/types/actor_profile.h"

namespace transmomo::testing {

// Ids ascending: "acme/dancer" (a tenant's actor, every field set) and "old-timer" (no limb
// lengths, lift, keypoints or hands). `keypoints` are the packed bytes the fixtures hold.
inline std::vector<server::ActorProfile> ReleaseProfiles(const std::string& keypoints) {
  server::ActorProfile full;
  full.id = "acme/dancer";
  for (int i = 0; i < 256; ++i) full.codes.body.push_back(std::sin(0.37f * i) * (1.f + i / 64.f));
  for (int i = 0; i < 8; ++i) full.codes.view.push_back(std::cos(1.3f * i) - 0.25f);
  full.codes.placement = {412.75f, 640.5f, 188.125f};
  full.codes.width = 1920, full.codes.height = 1080, full.codes.fps = 29.97, full.frames = 96;
  full.created_unix_ms = 1766500000123;
  full.model_version = "transmomo-release-fixture";
  for (int i = 0; i < 8; ++i) full.codes.limb_lengths.push_back(0.11f + 0.013f * i);
  for (int i = 0; i < 8; ++i) full.codes.lift.lengths.push_back(0.12f + 0.011f * i);
  for (int i = 0; i < 8; ++i) full.codes.lift.depth_lengths.push_back(0.02f * i - 0.05f);
  full.codes.lift.facing = -0.4375f;
  full.keypoints = keypoints;
  full.codes.hand_size = 41.5f;

  server::ActorProfile old;
  old.id = "old-timer";
  for (int i = 0; i < 256; ++i) old.codes.body.push_back(1e-3f * (i - 128));
  for (int i = 0; i < 8; ++i) old.codes.view.push_back(-0.5f * i);
  old.codes.placement = {300.5f, 12.25f, -3.f};
  old.codes.width = 1280, old.codes.height = 720, old.codes.fps = 25, old.frames = 77;
  old.created_unix_ms = 1700000000123;
  old.model_version = "m1";
  return {full, old};
}

// The [frames, 15, 2] pixels packed into the full profile's keypoints.
inline std::vector<float> ReleaseKeypoints(int frames) {
  std::vector<float> xy;
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < 15; ++j) {
      xy.push_back(900.f + 40.f * j + 3.f * std::sin(0.2f * t));
      xy.push_back(300.f + 35.f * j + 2.f * std::cos(0.3f * t));
    }
  }
  return xy;
}

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_RELEASE_PROFILES_H_
