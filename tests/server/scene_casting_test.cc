// server/handlers/scene_casting.h on plain spans: the three ways to cast a scene, the people
// left out and why, and every refusal naming the field (the gRPC tests in scene_test.cc cover
// the same rules end to end).
#include "server/handlers/scene_casting.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "absl/strings/match.h"

namespace transmomo::server {
namespace {

// Three people: 0 and 1 seen in 100 frames, 2 in frames 40-44 only.
std::vector<formats::PersonSpan> Trio() {
  return {{0, 0, 99, 100}, {1, 0, 99, 100}, {2, 40, 44, 5}};
}

void ExpectRefused(const absl::StatusOr<SceneCast>& cast, const std::string& message) {
  ASSERT_FALSE(cast.ok());
  EXPECT_EQ(cast.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(cast.status().message(), message)) << cast.status();
}

TEST(SceneCastingTest, OneForEveryoneLeavesOutWhoIsSeenTooLittle) {
  auto cast = CastScene({{}}, Trio(), 16);
  ASSERT_TRUE(cast.ok()) << cast.status();
  ASSERT_EQ(cast->roles.size(), 2u);
  EXPECT_EQ(cast->roles[1].track, 1);
  EXPECT_EQ(cast->roles[1].target, 0);
  ASSERT_EQ(cast->left_out.size(), 1u);
  EXPECT_EQ(cast->left_out[0].track, 2);
  EXPECT_TRUE(absl::StrContains(cast->left_out[0].reason, "seen in 5 frames (40-44)"));
  // Nobody left: a clear error, not an empty scene.
  ExpectRefused(CastScene({{}}, {{0, 0, 2, 3}}, 16),
                "targets: nobody to retarget: track 0 is seen");
}

TEST(SceneCastingTest, OnePerPersonOrByName) {
  const std::vector<formats::PersonSpan> duet = {{0, 0, 99, 100}, {1, 10, 99, 90}};
  auto each = CastScene({{}, {}}, duet, 16);
  ASSERT_TRUE(each.ok()) << each.status();
  EXPECT_EQ(each->roles[1].target, 1);
  EXPECT_TRUE(each->left_out.empty());
  auto named = CastScene({{1}}, Trio(), 16);  // only track 1
  ASSERT_TRUE(named.ok()) << named.status();
  ASSERT_EQ(named->roles.size(), 1u);
  EXPECT_EQ(named->roles[0].track, 1);
  ASSERT_EQ(named->left_out.size(), 2u);
  EXPECT_EQ(named->left_out[0].reason, "no target names this track");
  auto both = CastScene({{1}, {0}}, Trio(), 16);  // by track id, whatever the targets' order
  ASSERT_TRUE(both.ok()) << both.status();
  EXPECT_EQ(both->roles[0].track, 0);
  EXPECT_EQ(both->roles[0].target, 1);
}

TEST(SceneCastingTest, RefusalsNameTheFieldAndWhatToDo) {
  ExpectRefused(CastScene({}, Trio(), 16), "targets: required");
  ExpectRefused(CastScene({{}, {}}, Trio(), 16), "targets: 2 targets for 3 people (tracks 0-2)");
  ExpectRefused(CastScene({{}, {}, {}}, Trio(), 16),
                "targets[2]: track 2 is seen in 5 frames (40-44); a person needs at least 8");
  ExpectRefused(CastScene({{3}}, Trio(), 16), "targets[0].tracks[0]: track 3 does not exist");
  ExpectRefused(CastScene({{-1}}, Trio(), 16), "targets[0].tracks[0]: track -1 does not exist");
  ExpectRefused(CastScene({{0, 0}}, Trio(), 16),
                "targets[0].tracks[1]: track 0 is already given to targets[0]");
  ExpectRefused(CastScene({{0}, {}}, Trio(), 16), "targets[1].tracks: name the tracks");
  ExpectRefused(CastScene({{}, {1}}, Trio(), 16), "targets[1].tracks: name the tracks");
  ExpectRefused(CastScene({{}}, Trio(), 1),
                "targets: 2 people to retarget, more than the server's limit of 1 per scene");
}

}  // namespace
}  // namespace transmomo::server
