// subject_bodies_test.cc: real subjects' bodies from a folder of rest skeletons (hand-written
// fixtures, and the 88 CMU subjects of $TRANSMOMO_DATA/skeletons/cmu_subjects when present):
// every subject read and mapped, identical calibrations found, the split keeps them together.
#include "mocap/subject_bodies.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#include "absl/strings/str_replace.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

testing::Convention MotionBuilder() {
  return {"Left",      "Right",  "L",
          "R",         {"Hips"}, {"{2}HipJoint", "{}UpLeg"},
          "{}Leg",     "{}Foot", {"LowerBack", "Spine", "Spine1"},
          "Neck",      "Head",   {"{}Shoulder", "{}Arm"},
          "{}ForeArm", "{}Hand", "{}FingerBase"};
}

// Subject folders 001..006 under a temp folder; 002 repeats 001's offsets, the others have
// longer shins, one more centimetre each.
std::string WriteSubjects() {
  const std::string root = testing::MakeTempDir();
  const std::string base = testing::HumanoidBvh(MotionBuilder(), 2);
  for (int s = 1; s <= 6; ++s) {
    const std::string dir = root + "/00" + std::to_string(s);
    std::filesystem::create_directories(dir);
    const int shin = s <= 2 ? 40 : 40 + s;
    testing::WriteFile(dir + "/0" + std::to_string(s) + "_01.skeleton.bvh",
                       absl::StrReplaceAll(
                           base, {{"OFFSET 0 -40 0", "OFFSET 0 -" + std::to_string(shin) + " 0"}}));
  }
  return root;
}

TEST(SubjectBodiesTest, ReadsEverySubjectAndFindsIdenticalCalibrations) {
  auto bodies = LoadSubjectBodies(WriteSubjects());
  ASSERT_TRUE(bodies.ok()) << bodies.status();
  ASSERT_EQ(bodies->size(), 6u);
  EXPECT_EQ((*bodies)[0].subject, "001");
  EXPECT_EQ((*bodies)[1].calibration, "001");
  EXPECT_EQ((*bodies)[2].calibration, "003");
  EXPECT_EQ(CountCalibrations(*bodies), 5);
  const auto& a = (*bodies)[0].body.limb_lengths;
  const auto& c = (*bodies)[5].body.limb_lengths;
  EXPECT_NEAR(a[10] / a[9], 40.0 / 42.0, 1e-6);  // shin / thigh, both sides
  EXPECT_NEAR(a[13] / a[12], 40.0 / 42.0, 1e-6);
  EXPECT_NEAR(c[10] / c[9], 46.0 / 42.0, 1e-6);
  EXPECT_NEAR(a[1], a[4], 1e-12);  // shoulder halves
}

TEST(SubjectBodiesTest, SplitKeepsCalibrationsTogetherAndIsSeeded) {
  auto bodies = LoadSubjectBodies(WriteSubjects());
  ASSERT_TRUE(bodies.ok()) << bodies.status();
  for (uint64_t seed : {1, 2, 3, 4, 5, 6, 7, 8}) {
    const auto train = SplitBodies(*bodies, BodySplit::kTrain, 0.4, seed);
    const auto val = SplitBodies(*bodies, BodySplit::kValidation, 0.4, seed);
    EXPECT_EQ(train.size() + val.size(), bodies->size());
    EXPECT_EQ(CountCalibrations(val), 2);  // 40 % of 5 calibrations
    std::set<std::string> train_ids, val_ids;
    for (const auto& b : train) train_ids.insert(b.calibration);
    for (const auto& b : val) {
      val_ids.insert(b.calibration);
      EXPECT_EQ(train_ids.count(b.calibration), 0u) << b.subject;
    }
    const auto again = SplitBodies(*bodies, BodySplit::kValidation, 0.4, seed);
    ASSERT_EQ(again.size(), val.size());
    for (size_t i = 0; i < val.size(); ++i) EXPECT_EQ(again[i].subject, val[i].subject);
  }
  EXPECT_EQ(SplitBodies(*bodies, BodySplit::kAll, 0.4, 1).size(), bodies->size());
  // At least one on each side, whatever the fraction.
  EXPECT_EQ(CountCalibrations(SplitBodies(*bodies, BodySplit::kValidation, 0.0, 1)), 1);
  EXPECT_EQ(CountCalibrations(SplitBodies(*bodies, BodySplit::kTrain, 1.0, 1)), 1);
}

TEST(SubjectBodiesTest, ErrorsNameTheFolder) {
  auto missing = LoadSubjectBodies("/nonexistent/skeletons");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("/nonexistent/skeletons"), std::string::npos);
  const std::string root = testing::MakeTempDir();
  EXPECT_EQ(LoadSubjectBodies(root).status().code(), absl::StatusCode::kNotFound);
  std::filesystem::create_directories(root + "/007");
  auto empty = LoadSubjectBodies(root);
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(empty.status().message().find("007"), std::string::npos);
  testing::WriteFile(root + "/007/07_01.skeleton.bvh", "HIERARCHY\nROOT Hips\n{\n");
  auto broken = LoadSubjectBodies(root);
  EXPECT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("07_01.skeleton.bvh"), std::string::npos);
}

std::string SubjectsDir() {
  const char* env = std::getenv("TRANSMOMO_DATA");
  return std::string(env != nullptr && *env != '\0' ? env : TRANSMOMO_DEFAULT_DATA_DIR) +
         "/skeletons/cmu_subjects";
}

TEST(SubjectBodiesTest, RealCmuSubjects) {
  if (!std::filesystem::is_directory(SubjectsDir())) {
    GTEST_SKIP() << "no subject skeletons at " << SubjectsDir()
                 << " (set TRANSMOMO_DATA to the shared/data folder to run this test)";
  }
  auto bodies = LoadSubjectBodies(SubjectsDir());
  ASSERT_TRUE(bodies.ok()) << bodies.status();
  EXPECT_EQ(bodies->size(), 88u);
  // The folder's README names 018 = 020, 074 = 084, 078 = 102 and 091 = 105; five more pairs
  // have identical files too (077 = 139, 083 = 122, 085 = 117, 090 = 121, 106 = 141).
  EXPECT_EQ(CountCalibrations(*bodies), 79);
  std::set<std::pair<std::string, std::string>> same;
  for (const auto& b : *bodies) {
    if (b.calibration != b.subject) same.insert({b.calibration, b.subject});
    // Thighs of 6.0-7.9 CMU units (0.056444 m each).
    for (int l : {9, 12}) {
      EXPECT_GT(b.body.limb_lengths[l], 0.33) << b.subject;
      EXPECT_LT(b.body.limb_lengths[l], 0.46) << b.subject;
    }
  }
  const std::set<std::pair<std::string, std::string>> expected = {
      {"018", "020"}, {"074", "084"}, {"078", "102"}, {"091", "105"}, {"077", "139"},
      {"083", "122"}, {"085", "117"}, {"090", "121"}, {"106", "141"}};
  EXPECT_EQ(same, expected);
  const auto val =
      SplitBodies(*bodies, BodySplit::kValidation, kBodyValidationFraction, kBodySplitSeed);
  EXPECT_EQ(CountCalibrations(val), 16);  // round(0.2 x 79)
  // Subject 01's own skeleton moves in a training clip (mocap/cmu_fairmotion): a training body.
  for (const auto& b : val) EXPECT_NE(b.calibration, "001");
}

}  // namespace
}  // namespace transmomo::mocap
