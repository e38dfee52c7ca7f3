// asf_amc_reader_test.cc: ASF/AMC parsing and Acclaim FK (L = C M C^-1) on a
// tiny hand-written skeleton with a hand-computed answer.
#include "mocap/asf_amc_reader.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mocap/clip_loader.h"
#include "mocap/motion_clip.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

using ::transmomo::mocap::testing::ExpectNear;

// lfemur: direction (0,-1,0), length 4, axis "0 90 0 XYZ" (C = Ry(90)).
// ltibia: direction (0,-1,0), length 3, axis 0 (C = I), one dof rx.
constexpr char kAsf[] = R"(# tiny test skeleton
:version 1.10
:name test
:units
  mass 1.0
  length 0.45
  angle deg
:documentation
   hand written
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name lfemur
     direction 0 -2 0
     length 4
     axis 0 90 0  XYZ
    dof rx ry rz
    limits (-160.0 20.0)
           (-70.0 70.0)
           (-60.0 70.0)
  end
  begin
     id 2
     name ltibia
     direction 0 -1 0
     length 3
     axis 0 0 0 XYZ
    dof rx
    limits (-10.0 170.0)
  end
:hierarchy
  begin
    root lfemur
    lfemur ltibia
  end
)";

constexpr char kAmc[] = R"(#!OML:ASF test.asf
:FULLY-SPECIFIED
:DEGREES
1
root 1 2 3 0 0 0
lfemur 0 0 0
ltibia 0
2
root 1 2 3 0 0 0
lfemur 90 0 0
ltibia 90
3
root 1 2 3 0 0 90
lfemur 0 0 0
ltibia 0
)";

TEST(AsfAmcReaderTest, ParsesSkeleton) {
  absl::StatusOr<AsfSkeleton> asf = ParseAsf(kAsf);
  ASSERT_TRUE(asf.ok()) << asf.status();
  EXPECT_DOUBLE_EQ(asf->length_unit, 0.45);
  EXPECT_NEAR(asf->meters_per_unit(), 0.056444, 1e-6);
  ASSERT_EQ(asf->bones.size(), 2u);
  EXPECT_EQ(asf->bones[0].name, "lfemur");
  ExpectNear(asf->bones[0].direction, {0, -1, 0});  // normalized
  EXPECT_EQ(asf->bones[0].axis.y, 90.0);
  EXPECT_EQ(asf->bones[0].dofs.size(), 3u);
  EXPECT_EQ(asf->bones[1].parent, 0);
  EXPECT_EQ(asf->root_order.size(), 6u);
}

TEST(AsfAmcReaderTest, AcclaimForwardKinematics) {
  absl::StatusOr<AsfSkeleton> asf = ParseAsf(kAsf);
  ASSERT_TRUE(asf.ok()) << asf.status();
  absl::StatusOr<AmcMotion> amc = ParseAmc(kAmc, *asf);
  ASSERT_TRUE(amc.ok()) << amc.status();
  EXPECT_EQ(amc->num_frames, 3);
  absl::StatusOr<MotionClip> clip = AsfAmcToMotionClip(*asf, *amc, 1.0 / 120);
  ASSERT_TRUE(clip.ok()) << clip.status();
  // Joints: root, lfemur (at the hip = bone start), ltibia (knee), ltibia_End (ankle).
  ASSERT_EQ(clip->num_joints(), 4);
  EXPECT_EQ(clip->skeleton.joints[2].name, "ltibia");
  EXPECT_EQ(clip->skeleton.joints[3].name, "ltibia_End");
  EXPECT_NEAR(clip->info.meters_per_unit, 0.0254 / 0.45, 1e-12);

  std::vector<Vec3> p = ComputeGlobalPositions(*clip, 0);
  ExpectNear(p[1], {1, 2, 3});
  ExpectNear(p[2], {1, -2, 3});
  ExpectNear(p[3], {1, -5, 3});

  // Frame 2: lfemur rx = 90 about its LOCAL x axis, which is C x = Ry90 (1,0,0)
  // = (0,0,-1): L = C Rx90 C^-1 = Rz(-90), (0,-4,0) -> (-4,0,0).
  // ltibia rx = 90 (C = I): G = Rz(-90) Rx90; Rx90 (0,-3,0) = (0,0,-3), kept by Rz.
  p = ComputeGlobalPositions(*clip, 1);
  ExpectNear(p[2], {1 - 4, 2, 3}, 1e-9);
  ExpectNear(p[3], {1 - 4, 2, 3 - 3}, 1e-9);

  // Frame 3: root rz = 90 rotates everything about the root: (0,-4,0) -> (4,0,0).
  p = ComputeGlobalPositions(*clip, 2);
  ExpectNear(p[2], {1 + 4, 2, 3}, 1e-9);
  ExpectNear(p[3], {1 + 7, 2, 3}, 1e-9);
}

TEST(AsfAmcReaderTest, RadiansAreHonoured) {
  std::string asf_text = kAsf;
  asf_text.replace(asf_text.find("angle deg"), 9, "angle rad");
  asf_text.replace(asf_text.find("axis 0 90 0"), 11, "axis 0 1.5707963267948966 0");
  absl::StatusOr<AsfSkeleton> asf = ParseAsf(asf_text);
  ASSERT_TRUE(asf.ok()) << asf.status();
  EXPECT_NEAR(asf->bones[0].axis.y, 90.0, 1e-9);
  absl::StatusOr<AmcMotion> amc =
      ParseAmc(":RADIANS\n1\nroot 1 2 3 0 0 0\nlfemur 1.5707963267948966 0 0\nltibia 0\n", *asf);
  ASSERT_TRUE(amc.ok()) << amc.status();
  absl::StatusOr<MotionClip> clip = AsfAmcToMotionClip(*asf, *amc);
  ASSERT_TRUE(clip.ok());
  ExpectNear(ComputeGlobalPositions(*clip, 0)[2], {-3, 2, 3}, 1e-9);
}

TEST(AsfAmcReaderTest, ErrorsNameTheLine) {
  absl::StatusOr<AsfSkeleton> asf = ParseAsf(kAsf);
  ASSERT_TRUE(asf.ok());
  auto amc_error = [&](const std::string& text) {
    absl::StatusOr<AmcMotion> amc = ParseAmc(text, *asf);
    return amc.ok() ? std::string("ok") : std::string(amc.status().message());
  };
  EXPECT_NE(amc_error("1\nroot 1 2 3 0 0 0\nlfemur 0 0\n")
                .find("<amc>:3: segment 'lfemur' has 2 "
                      "values, the ASF declares 3"),
            std::string::npos);
  EXPECT_NE(amc_error("1\nrfemur 0 0 0\n").find("<amc>:2: unknown segment 'rfemur'"),
            std::string::npos);
  EXPECT_NE(amc_error("1\nltibia 0\n3\n").find("<amc>:3: expected frame number 2, found 3"),
            std::string::npos);
  EXPECT_NE(amc_error("1\nltibia x\n").find("'x' is not a finite number"), std::string::npos);

  std::string bad = kAsf;
  bad.replace(bad.find("lfemur ltibia"), 13, "lfemur lknee");
  absl::StatusOr<AsfSkeleton> b = ParseAsf(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("<asf>:39: hierarchy: unknown bone 'lknee'"),
            absl::string_view::npos)
      << b.status();
  bad = kAsf;
  bad.replace(bad.find("length 3"), 8, "length x");
  b = ParseAsf(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("<asf>:31: 'length': expected a number, found 'x'"),
            absl::string_view::npos)
      << b.status();
}

TEST(AsfAmcReaderTest, LoaderFindsTheAsfNextToTheAmc) {
  const auto dir = testing::MakeTempDir();
  testing::WriteFile(dir / "07.asf", kAsf);
  const std::string amc = testing::WriteFile(dir / "07_03.amc", kAmc);
  LoadOptions options;
  options.target_fps = 0;
  absl::StatusOr<MotionClip> clip = LoadMotionClip(amc, options);
  ASSERT_FALSE(clip.ok());  // our tiny leg cannot be mapped to 15 joints...
  EXPECT_EQ(clip.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(clip.status().message().find("missing: Nose, RShoulder"), absl::string_view::npos)
      << clip.status();  // ...but the .asf was found and parsed.
  options.asf_path = (dir / "missing.asf").string();
  EXPECT_EQ(LoadMotionClip(amc, options).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace transmomo::mocap
