// ActorLibrary (server/actors/actor_library.h) on a memory store, without gRPC: profiles in
// the caller's namespace, messages that never show another namespace, the usable-target checks
// (model version, damaged profiles), paging with tokens and its refusals.
#include "server/actors/actor_library.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "server/store/keypoint_pack.h"

namespace transmomo::server {
namespace {

// Codes as Engine::Encode(CodeSet::kProfile) gives them, marked by `mark`.
Codes SomeCodes(float mark) {
  Codes c;
  c.body.assign(kBodyChannels, mark);
  c.view.assign(kViewChannels, -mark);
  c.limb_lengths.assign(kLimbGroups, 0.2f);
  c.lift.lengths.assign(kLimbGroups, 0.2f);
  c.lift.depth_lengths.assign(kLimbGroups, 0.19f);
  c.lift.facing = 0.5f;
  c.placement.scale = 300;
  c.placement.start_x = 640;
  c.placement.start_y = 500;
  c.width = 1280;
  c.height = 720;
  c.fps = 30;
  return c;
}

class ActorLibraryTest : public ::testing::Test {
 protected:
  std::unique_ptr<ProfileStore> store_ = NewMemoryProfileStore();
  ActorLibrary actors_{store_.get(), "model-a", /*default_page_size=*/3, /*max_page_size=*/10};

  void Create(const std::string& tenant, const std::string& id, float mark = 1) {
    bool replaced = true;
    auto p = actors_.Create(tenant, id, SomeCodes(mark), 40, /*overwrite=*/false, &replaced);
    ASSERT_TRUE(p.ok()) << p.status();
    EXPECT_FALSE(replaced);
  }
};

TEST_F(ActorLibraryTest, CreateStoresUnderTheNamespaceAndAnswersInTheCallersIds) {
  Create("acme", "dancer", 1.5f);
  auto got = actors_.Get("acme", "dancer");
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_EQ(got->id, "dancer");
  EXPECT_EQ(got->codes.body, std::vector<float>(kBodyChannels, 1.5f));
  EXPECT_EQ(got->model_version, "model-a");
  EXPECT_EQ(got->frames, 40);
  EXPECT_EQ(got->codes.lift, SomeCodes(1.5f).lift);
  EXPECT_GT(got->created_unix_ms, 0);
  EXPECT_TRUE(store_->Get("acme/dancer").ok());  // stored under TENANT/ID
  // Another tenant, or none: exactly the answer for an id that never existed.
  for (const std::string tenant : {"other", ""}) {
    auto miss = actors_.Get(tenant, "dancer");
    EXPECT_EQ(miss.status().code(), absl::StatusCode::kNotFound);
    EXPECT_EQ(miss.status().message(), "actor_id: no actor \"dancer\"");
  }
}

TEST_F(ActorLibraryTest, ASecondCreateNeedsOverwriteAndNamesNoNamespace) {
  Create("acme", "dancer", 1);
  bool replaced = false;
  auto again = actors_.Create("acme", "dancer", SomeCodes(2), 40, /*overwrite=*/false, &replaced);
  EXPECT_EQ(again.status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_TRUE(absl::StartsWith(again.status().message(), "actor_id: ")) << again.status();
  EXPECT_FALSE(absl::StrContains(again.status().message(), "acme")) << again.status();
  auto replace = actors_.Create("acme", "dancer", SomeCodes(2), 40, /*overwrite=*/true, &replaced);
  ASSERT_TRUE(replace.ok()) << replace.status();
  EXPECT_TRUE(replaced);
  EXPECT_EQ(actors_.Get("acme", "dancer")->codes.body[0], 2);
  EXPECT_EQ(actors_.Create("acme", "bad id!", SomeCodes(1), 40, false, &replaced).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(ActorLibraryTest, LoadUsableRefusesAnotherModelsAndDamagedProfiles) {
  Create("", "walker");
  EXPECT_TRUE(actors_.LoadUsable("", "walker", "actor_id").ok());
  ActorLibrary newer(store_.get(), "model-b", 3, 10);
  auto stale = newer.LoadUsable("", "walker", "retarget.actor_id");
  EXPECT_EQ(stale.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(absl::StartsWith(stale.status().message(), "retarget.actor_id: actor \"walker\""))
      << stale.status();
  EXPECT_TRUE(newer.Get("", "walker").ok());  // Get shows it whatever made it
  // A profile damaged in the store: DATA_LOSS naming the actor by the caller's id.
  ActorProfile damaged = *actors_.Get("", "walker");
  damaged.id = "t/broken";
  damaged.codes.body[3] = std::nanf("");
  ASSERT_TRUE(store_->Put(damaged, false, nullptr).ok());
  auto bad = actors_.LoadUsable("t", "broken", "actor_id");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(bad.status().message(),
            "actor_id: the stored profile of actor \"broken\" is corrupt: its codes are not "
            "finite");
}

// A re-encode stores its result only over the profile it was made from: when the owner
// re-creates the actor (from another replica, say) while the re-encode runs, the new profile
// stays, and the call that asked is still served from what it read.
TEST_F(ActorLibraryTest, AReencodeNeverOverwritesAProfileRecreatedMeanwhile) {
  std::vector<float> xy(40 * kJoints * 2, 320.f);
  bool replaced = false;
  ASSERT_TRUE(
      actors_.Create("acme", "walker", SomeCodes(1), 40, false, &replaced, *PackKeypoints(xy, 40))
          .ok());
  ActorProfile recreated = *store_->Get("acme/walker");
  recreated.codes.body.assign(kBodyChannels, 9.f);
  recreated.created_unix_ms += 1000;
  recreated.model_version = "model-b";
  ActorLibrary newer(store_.get(), "model-b", 3, 10);
  auto recreating = [&](const PreparedClip&) {
    EXPECT_TRUE(store_->Put(recreated, /*overwrite=*/true, nullptr).ok());  // meanwhile
    return absl::StatusOr<Codes>(SomeCodes(7));
  };
  auto served = newer.LoadUsable("acme", "walker", "actor_id", recreating);
  ASSERT_TRUE(served.ok()) << served.status();
  EXPECT_EQ(served->codes.body, std::vector<float>(kBodyChannels, 7.f));
  EXPECT_EQ(store_->Get("acme/walker")->codes.body, recreated.codes.body);  // the owner's, kept

  // Deleted meanwhile: not brought back.
  ASSERT_TRUE(
      actors_.Create("acme", "gone", SomeCodes(1), 40, false, &replaced, *PackKeypoints(xy, 40))
          .ok());
  auto deleting = [&](const PreparedClip&) {
    EXPECT_TRUE(store_->Delete("acme/gone").ok());
    return absl::StatusOr<Codes>(SomeCodes(7));
  };
  ASSERT_TRUE(newer.LoadUsable("acme", "gone", "actor_id", deleting).ok());
  EXPECT_EQ(store_->Get("acme/gone").status().code(), absl::StatusCode::kNotFound);
}

// A profile with stored keypoints that another model made, or that lacks the lifted methods'
// geometry, is made again with the caller's Reencoder from those keypoints (in the profile's
// frame), stored for this model and counted; the Reencoder's error (its call's deadline, say)
// names the field and the actor.
TEST_F(ActorLibraryTest, LoadUsableMakesAProfileAgainFromItsKeypoints) {
  std::vector<float> xy(40 * kJoints * 2, 320.f);
  xy[1] = 200.f;
  bool replaced = false;
  ASSERT_TRUE(
      actors_.Create("acme", "walker", SomeCodes(1), 40, false, &replaced, *PackKeypoints(xy, 40))
          .ok());
  int calls = 0;
  PreparedClip seen;
  ActorLibrary newer(store_.get(), "model-b", 3, 10);
  const ActorLibrary::Reencoder counting = [&](const PreparedClip& clip) {
    ++calls;
    seen = clip;
    return absl::StatusOr<Codes>(SomeCodes(7));
  };
  auto made = newer.LoadUsable("acme", "walker", "actor_id", counting);
  ASSERT_TRUE(made.ok()) << made.status();
  EXPECT_EQ(made->id, "walker");
  EXPECT_EQ(made->model_version, "model-b");
  EXPECT_EQ(made->codes.body, std::vector<float>(kBodyChannels, 7.f));
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(seen.frames(), 40);
  EXPECT_EQ(seen.pose.width, 1280);
  ASSERT_EQ(seen.xy.size(), xy.size());
  EXPECT_NEAR(seen.xy[1], 200.f, 0.01f);
  EXPECT_NEAR(seen.xy[2], 320.f, 0.01f);
  EXPECT_EQ(newer.reencoded(), 1);
  EXPECT_EQ(store_->Get("acme/walker")->model_version, "model-b");  // stored so
  ASSERT_TRUE(newer.LoadUsable("acme", "walker", "actor_id", counting).ok());
  EXPECT_EQ(calls, 1);  // once

  // Same model, no lift geometry (stored before the lifted methods): made again too.
  ActorProfile old = *store_->Get("acme/walker");
  old.codes.lift = LiftGeometry();
  ASSERT_TRUE(store_->Put(old, true, nullptr).ok());
  ASSERT_TRUE(newer.LoadUsable("acme", "walker", "actor_id", counting).ok());
  EXPECT_EQ(calls, 2);
  EXPECT_FALSE(store_->Get("acme/walker")->codes.lift.empty());

  ActorLibrary failing(store_.get(), "model-c", 3, 10);
  auto refused = failing.LoadUsable("acme", "walker", "retarget.actor_id", [](const PreparedClip&) {
    return absl::StatusOr<Codes>(absl::DeadlineExceededError("the caller's deadline passed"));
  });
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_TRUE(absl::StartsWith(refused.status().message(), "retarget.actor_id: actor \"walker\""))
      << refused.status();
  EXPECT_EQ(refused.status().message().find("acme"), std::string::npos) << refused.status();
}

TEST_F(ActorLibraryTest, PagesWalkOneNamespaceWithTokens) {
  for (const std::string id : {"e", "a", "d", "b", "c"}) Create("acme", id);
  for (const std::string id : {"a", "z"}) Create("zeta", id);
  for (const std::string id : {"m", "n"}) Create("", id);
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    auto page = actors_.List("acme", 2, token);
    ASSERT_TRUE(page.ok()) << page.status();
    for (const auto& p : page->actors) seen.push_back(p.id);
    token = page->next_page_token;
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(seen, (std::vector<std::string>{"a", "b", "c", "d", "e"}));
  EXPECT_EQ(pages, 3);
  // No namespace: only the ids stored without one; page size 0 is the default (3).
  auto plain = actors_.List("", 0, "");
  ASSERT_TRUE(plain.ok()) << plain.status();
  ASSERT_EQ(plain->actors.size(), 2u);
  EXPECT_EQ(plain->actors[0].id, "m");
  EXPECT_TRUE(plain->next_page_token.empty());
  EXPECT_EQ(actors_.List("acme", 11, "").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(actors_.List("acme", -1, "").status().code(), absl::StatusCode::kInvalidArgument);
  auto forged = actors_.List("acme", 2, "not-a-token");
  EXPECT_EQ(forged.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(forged.status().message(), "page_token: ")) << forged.status();
}

TEST_F(ActorLibraryTest, DeleteRemovesOnlyInTheCallersNamespace) {
  Create("acme", "dancer");
  Create("zeta", "dancer");
  EXPECT_EQ(actors_.Delete("other", "dancer").code(), absl::StatusCode::kNotFound);
  ASSERT_TRUE(actors_.Delete("acme", "dancer").ok());
  EXPECT_EQ(actors_.Get("acme", "dancer").status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(actors_.Get("zeta", "dancer").ok());
  const absl::Status again = actors_.Delete("acme", "dancer");
  EXPECT_EQ(again.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(again.message(), "actor_id: no actor \"dancer\"");
}

}  // namespace
}  // namespace transmomo::server
