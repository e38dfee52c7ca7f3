// Golden-file tests of the label maps (render/): fixed poses drawn at small sizes are compared
// pixel-exactly with the PNGs in tests/render/golden/. To regenerate after an intended
// change, run   TRANSMOMO_UPDATE_GOLDEN=1 build/bin/render_tests   and review the new PNGs.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "render/label_map.h"
#include "render/png.h"

namespace transmomo::render {
namespace {

// A standing figure in a 200 x 300 frame, pixels.
std::array<float, 30> StandingPose() {
  return {100, 40,  100, 80, 75,  82, 60,  125, 50,  165, 125, 82,  140, 125, 150,
          165, 100, 170, 88, 170, 86, 225, 85,  280, 112, 170, 114, 225, 115, 280};
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void CheckGolden(const cv::Mat& image, const std::string& name) {
  const std::string path = std::string(TRANSMOMO_GOLDEN_DIR) + "/" + name;
  auto png = EncodePng(image);
  ASSERT_TRUE(png.ok()) << png.status();
  if (std::getenv("TRANSMOMO_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(path, std::ios::binary) << *png;
    GTEST_SKIP() << "wrote " << path;
  }
  const std::string golden = ReadFile(path);
  ASSERT_FALSE(golden.empty()) << "missing golden file " << path
                               << " (TRANSMOMO_UPDATE_GOLDEN=1 regenerates it)";
  auto expected = DecodePng(golden);
  ASSERT_TRUE(expected.ok()) << expected.status();
  // Round trip through our own PNG bytes too: what the service sends is what is compared.
  auto actual = DecodePng(*png);
  ASSERT_TRUE(actual.ok()) << actual.status();
  ASSERT_EQ(actual->size(), expected->size());
  ASSERT_EQ(actual->type(), expected->type());
  cv::Mat diff;
  cv::absdiff(*actual, *expected, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << name << " differs from its golden file";
}

TEST(RenderGoldenTest, EdnFrameSize) {
  const auto pose = StandingPose();
  CheckGolden(RenderEdnLabelMap(pose.data(), CanvasFor(200, 300, 200, 300)), "edn_200x300.png");
}

TEST(RenderGoldenTest, EdnScaledDown) {
  const auto pose = StandingPose();
  CheckGolden(RenderEdnLabelMap(pose.data(), CanvasFor(200, 300, 64, 96)), "edn_64x96.png");
}

TEST(RenderGoldenTest, ClassIndex) {
  const auto pose = StandingPose();
  CheckGolden(RenderClassIndexMap(pose.data(), CanvasFor(200, 300, 100, 150)), "class_100x150.png");
}

TEST(RenderTest, EdnColoursAreReversedTriplesInThePng) {
  // Only the nose: its disc in the PNG is RGB (85, 0, 255), EDN's triple [255, 0, 85] reversed.
  std::array<float, 30> pose;
  pose.fill(std::nanf(""));
  pose[0] = 50, pose[1] = 50;
  auto png = EncodePng(RenderEdnLabelMap(pose.data(), CanvasFor(100, 100, 100, 100)));
  ASSERT_TRUE(png.ok());
  auto img = DecodePng(*png);  // OpenCV decodes to BGR
  ASSERT_TRUE(img.ok());
  const cv::Vec3b bgr = img->at<cv::Vec3b>(50, 50);
  EXPECT_EQ(bgr[2], 85);                                          // R
  EXPECT_EQ(bgr[1], 0);                                           // G
  EXPECT_EQ(bgr[0], 255);                                         // B
  EXPECT_EQ(img->at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));  // white canvas
  EXPECT_EQ(img->at<cv::Vec3b>(50, 50 + kJointRadius + 1), cv::Vec3b(255, 255, 255));
}

TEST(RenderTest, ClassIndexValuesAreLimbNumbers) {
  const auto pose = StandingPose();
  cv::Mat m = RenderClassIndexMap(pose.data(), CanvasFor(200, 300, 200, 300));
  EXPECT_EQ(m.at<uchar>(0, 0), 0);
  // Middle of the right shin (limb 10: joints 10 -> 11) is class 11.
  EXPECT_EQ(m.at<uchar>(252, 85), 11);
  double lo, hi;
  cv::minMaxLoc(m, &lo, &hi);
  EXPECT_EQ(hi, 14);
}

TEST(RenderTest, LimbAlphaBlendsOverWhite) {
  // A lone forearm-free limb (nose-neck) over white: 0.4 * 255 + 0.6 * colour.
  std::array<float, 30> pose;
  pose.fill(std::nanf(""));
  pose[0] = 20, pose[1] = 50;  // nose
  pose[2] = 80, pose[3] = 50;  // neck
  cv::Mat img = RenderEdnLabelMap(pose.data(), CanvasFor(100, 100, 100, 100));
  const cv::Vec3b mid = img.at<cv::Vec3b>(50, 50);  // on the limb, away from the discs
  EXPECT_EQ(mid, cv::Vec3b(255, 102, 153));         // [255, 0, 85] blended: 255, 102, 153
}

}  // namespace
}  // namespace transmomo::render
