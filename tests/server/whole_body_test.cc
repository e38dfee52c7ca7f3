// Whole-body retargets over gRPC (a random-weights model): a source with hands and a face gets
// RetargetResponse.whole_body (BODY_25 with its first 15 joints those of joints2d, each hand's
// wrist point on the retargeted wrist, the face at the head); a source without parts gets none;
// the hands take an actor's own hand size; wrong hand and face sizes are refused by field;
// a real OpenPose clip's hands come along frame by frame; RenderView draws OpenPose-style
// frames with the hands and face.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "client/cli/clip_io.h"
#include "client/cli/proto_json.h"
#include "formats/body_parts.h"
#include "pose/part_transfer.h"
#include "render/openpose_drawing.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

constexpr int kHand = formats::kHandPoints;

// A hand of 21 points for every frame of `seq` around joint `wrist` (TRANSMOMO15 layout),
// `size` pixels from the wrist to the finger bases, point 0 on the wrist.
std::vector<float> HandAt(const v1::KeypointSequence& seq, int wrist, float size) {
  std::vector<float> out;
  for (int t = 0; t < seq.frames(); ++t) {
    const float wx = seq.data((t * 15 + wrist) * 3), wy = seq.data((t * 15 + wrist) * 3 + 1);
    for (int i = 0; i < kHand; ++i) {
      const float r = i == 0 ? 0 : size * (0.6f + 0.1f * static_cast<float>((i - 1) % 4 + 1));
      out.push_back(wx + r * std::cos(0.3f * static_cast<float>(i)));
      out.push_back(wy + r * std::sin(0.3f * static_cast<float>(i)));
      out.push_back(0.8f);
    }
  }
  return out;
}

std::vector<float> FaceAt(const v1::KeypointSequence& seq) {
  std::vector<float> out;
  for (int t = 0; t < seq.frames(); ++t) {
    const float nx = seq.data(t * 45), ny = seq.data(t * 45 + 1);
    for (int i = 0; i < formats::kFacePoints; ++i) {
      out.push_back(nx + 8 * std::cos(0.1f * static_cast<float>(i)));
      out.push_back(ny + 8 * std::sin(0.1f * static_cast<float>(i)));
      out.push_back(0.7f);
    }
  }
  return out;
}

v1::KeypointSequence WithHandsAndFace(v1::KeypointSequence seq, float hand_size) {
  const std::vector<float> left = HandAt(seq, 7, hand_size), right = HandAt(seq, 4, hand_size);
  const std::vector<float> face = FaceAt(seq);
  seq.mutable_hand_left()->Assign(left.begin(), left.end());
  seq.mutable_hand_right()->Assign(right.begin(), right.end());
  seq.mutable_face()->Assign(face.begin(), face.end());
  return seq;
}

// The HandSize of a sequence's hands (a response's whole body, a request's source).
float HandSizeOf(const v1::KeypointSequence& body) {
  formats::BodyParts parts;
  parts.frames = body.frames();
  parts.hand_left.assign(body.hand_left().begin(), body.hand_left().end());
  parts.hand_right.assign(body.hand_right().begin(), body.hand_right().end());
  return pose::HandSize(parts);
}

// RobustLength of both forearms (elbow -> wrist) of a TRANSMOMO15 sequence.
float ForearmLength(const v1::KeypointSequence& seq) {
  std::vector<float> lengths;
  for (int t = 0; t < seq.frames(); ++t) {
    for (auto [elbow, wrist] : {std::pair{3, 4}, std::pair{6, 7}}) {
      lengths.push_back(
          std::hypot(seq.data((t * 15 + wrist) * 3) - seq.data((t * 15 + elbow) * 3),
                     seq.data((t * 15 + wrist) * 3 + 1) - seq.data((t * 15 + elbow) * 3 + 1)));
    }
  }
  return pose::RobustLength(std::move(lengths));
}

class WholeBodyTest : public SharedServerTest {
 protected:
  // Retarget of `source` onto the inline `target`.
  grpc::Status RetargetOnto(const v1::KeypointSequence& source, const v1::KeypointSequence& target,
                            v1::RetargetResponse* resp) {
    v1::RetargetRequest req;
    *req.mutable_source() = source;
    *req.mutable_target_sequence() = target;
    return Call(server_->stub().get(), &v1::Retargeter::Stub::Retarget, req, resp);
  }
};

TEST_F(WholeBodyTest, HandsAndFaceTravelWithTheRetargetedBody) {
  v1::RetargetResponse resp;
  ASSERT_TRUE(RetargetOnto(WithHandsAndFace(MakeSequence(Figure::kDancer, 40), 20),
                           MakeSequence(Figure::kWalker, 40), &resp)
                  .ok());
  ASSERT_TRUE(resp.has_whole_body());
  const v1::KeypointSequence& body = resp.whole_body();
  EXPECT_EQ(body.layout(), v1::JOINT_LAYOUT_BODY25);
  EXPECT_EQ(body.joints(), 25);
  ASSERT_EQ(body.frames(), 40);
  EXPECT_EQ(body.width(), resp.joints2d().width());
  ASSERT_EQ(body.hand_left_size(), 40 * kHand * 3);
  ASSERT_EQ(body.hand_right_size(), 40 * kHand * 3);
  ASSERT_EQ(body.face_size(), 40 * 68 * 3);
  for (int t = 0; t < 40; ++t) {
    for (int j = 0; j < 15; ++j) {
      EXPECT_EQ(body.data((t * 25 + j) * 3), resp.joints2d().data((t * 15 + j) * 3));
      EXPECT_EQ(body.data((t * 25 + j) * 3 + 1), resp.joints2d().data((t * 15 + j) * 3 + 1));
    }
    for (int j = 15; j < 25; ++j) {
      EXPECT_EQ(body.data((t * 25 + j) * 3 + 2), 0) << "the source has no eyes, ears or feet";
    }
    // Each hand's wrist point on the retargeted wrist (left 7, right 4).
    EXPECT_NEAR(body.hand_left(t * 63), body.data((t * 25 + 7) * 3), 1e-3);
    EXPECT_NEAR(body.hand_left(t * 63 + 1), body.data((t * 25 + 7) * 3 + 1), 1e-3);
    EXPECT_NEAR(body.hand_right(t * 63), body.data((t * 25 + 4) * 3), 1e-3);
    EXPECT_EQ(body.hand_right(t * 63 + 5 * 3 + 2), 0.8f) << "confidence kept";
    // The face around the retargeted nose.
    const float nx = body.data(t * 75), ny = body.data(t * 75 + 1);
    for (int i = 0; i < 68; ++i) {
      EXPECT_LT(std::hypot(body.face((t * 68 + i) * 3) - nx, body.face((t * 68 + i) * 3 + 1) - ny),
                100)
          << "frame " << t << " face point " << i;
    }
  }
}

TEST_F(WholeBodyTest, ASourceWithoutPartsGetsNoWholeBody) {
  v1::RetargetResponse resp;
  ASSERT_TRUE(
      RetargetOnto(MakeSequence(Figure::kDancer, 24), MakeSequence(Figure::kWalker, 24), &resp)
          .ok());
  EXPECT_FALSE(resp.has_whole_body());
}

TEST_F(WholeBodyTest, HandsTakeTheActorsOwnHandSize) {
  auto stub = server_->stub();
  const v1::KeypointSequence walker = WithHandsAndFace(MakeSequence(Figure::kWalker, 32), 40);
  v1::CreateActorResponse created;
  ASSERT_TRUE(CreateActor(stub.get(), "big-hands", walker, true, &created).ok());
  const float actor_hand = created.profile().hand_size();
  ASSERT_GT(actor_hand, 20);
  v1::RetargetRequest req;
  *req.mutable_source() = WithHandsAndFace(MakeSequence(Figure::kDancer, 32), 10);
  req.set_actor_id("big-hands");
  v1::RetargetResponse resp;
  ASSERT_TRUE(Call(stub.get(), &v1::Retargeter::Stub::Retarget, req, &resp).ok());
  EXPECT_NEAR(HandSizeOf(resp.whole_body()), actor_hand, 0.01 * actor_hand);
  // An actor without hands: scaled by the forearms instead (retargeted over source lengths).
  ASSERT_TRUE(
      CreateActor(stub.get(), "no-hands", MakeSequence(Figure::kWalker, 32), true, &created).ok());
  EXPECT_EQ(created.profile().hand_size(), 0);
  req.set_actor_id("no-hands");
  ASSERT_TRUE(Call(stub.get(), &v1::Retargeter::Stub::Retarget, req, &resp).ok());
  const float ratio = ForearmLength(resp.joints2d()) / ForearmLength(req.source());
  EXPECT_NEAR(HandSizeOf(resp.whole_body()), ratio * HandSizeOf(req.source()), 0.01 * ratio * 7);
}

TEST_F(WholeBodyTest, WrongHandAndFaceSizesAreRefusedByField) {
  auto stub = server_->stub();
  v1::RetargetRequest req;
  *req.mutable_source() = WithHandsAndFace(MakeSequence(Figure::kDancer, 24), 20);
  *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 24);
  req.mutable_source()->mutable_hand_left()->RemoveLast();
  grpc::Status s = Call(stub.get(), &v1::Retargeter::Stub::Retarget, req);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "source.hand_left: expected"))
      << s.error_message();
  *req.mutable_source() = WithHandsAndFace(MakeSequence(Figure::kDancer, 24), 20);
  req.mutable_source()->mutable_face()->Add(1);
  s = Call(stub.get(), &v1::Retargeter::Stub::Retarget, req);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "source.face: expected")) << s.error_message();
  *req.mutable_source() = WithHandsAndFace(MakeSequence(Figure::kDancer, 24), 20);
  req.mutable_target_sequence()->mutable_hand_right()->Add(NAN);
  req.mutable_target_sequence()->mutable_hand_right()->Resize(24 * 63, 0.5f);
  s = Call(stub.get(), &v1::Retargeter::Stub::Retarget, req);
  EXPECT_TRUE(
      absl::StartsWith(s.error_message(), "target_sequence.hand_right: frame 0 point 0 x is NaN"))
      << s.error_message();
}

// A body-height measure of frame t of a TRANSMOMO15 sequence: neck to the ankles' midpoint.
float BodyHeight(const v1::KeypointSequence& seq, int t) {
  auto at = [&](int j, int d) { return seq.data((t * 15 + j) * 3 + d); };
  return std::hypot(at(1, 0) - (at(11, 0) + at(14, 0)) / 2, at(1, 1) - (at(11, 1) + at(14, 1)) / 2);
}

// One still as the target (an actor made of one frame, or the still inline): the result sits
// in the still's framing: its canvas, its position (the first frame's mid-hip) and its scale.
TEST_F(WholeBodyTest, AOneFrameStillIsATargetAndTheResultSitsInItsFraming) {
  auto stub = server_->stub();
  v1::KeypointSequence still = MakeSequence(Figure::kWalker, 1);
  still.set_width(1000);
  still.set_height(800);
  for (int j = 0; j < 15; ++j) {  // half the size, at the right of a larger canvas
    still.set_data(j * 3, 0.5f * still.data(j * 3) + 600);
    still.set_data(j * 3 + 1, 0.5f * still.data(j * 3 + 1) + 300);
  }
  ASSERT_TRUE(CreateActor(stub.get(), "still", still, true).ok());
  for (const bool inline_still : {false, true}) {
    v1::RetargetRequest req;
    *req.mutable_source() = MakeSequence(Figure::kDancer, 40);
    if (inline_still) {
      *req.mutable_target_sequence() = still;
    } else {
      req.set_actor_id("still");
    }
    v1::RetargetResponse resp;
    ASSERT_TRUE(Call(stub.get(), &v1::Retargeter::Stub::Retarget, req, &resp).ok());
    const v1::KeypointSequence& out = resp.joints2d();
    EXPECT_EQ(out.width(), 1000);
    EXPECT_EQ(out.height(), 800);
    EXPECT_EQ(out.frames(), 40);
    const float height = BodyHeight(still, 0);
    EXPECT_NEAR(out.data(8 * 3), still.data(8 * 3), 0.1 * height)
        << "mid-hip x, inline " << inline_still;
    EXPECT_NEAR(out.data(8 * 3 + 1), still.data(8 * 3 + 1), 0.1 * height) << "mid-hip y";
    EXPECT_NEAR(BodyHeight(out, 0), height, 0.35 * height) << "the still's scale";
  }
}

std::string DataDir() {
  const char* env = std::getenv("TRANSMOMO_DATA");
  return env != nullptr && *env != '\0' ? env : TRANSMOMO_DEFAULT_DATA_DIR;
}

// A real OpenPose clip with hands (the treadmill walk, BODY_25 + 2 x 21 hand points) onto a
// still: every frame where the source has a hand, the result has it, attached at the
// retargeted wrist, with the source's confidences; where the source lacks it, so does the
// result; the eyes and ears come along the same way.
TEST_F(WholeBodyTest, RealOpenPoseHandsTravelWithTheBody) {
  const std::string clip_dir = DataDir() +
                               "/keypoints2d/deep_motion_editing_treadmill/style_transfer/data/"
                               "treadmill/json_inputs/27";
  if (!std::filesystem::is_directory(clip_dir)) {
    GTEST_SKIP() << clip_dir << " is absent (set TRANSMOMO_DATA to the shared/data folder)";
  }
  client::LoadOptions load;
  load.fps = 23.976;
  auto clip = client::LoadClip(clip_dir, load);
  ASSERT_TRUE(clip.ok()) << clip.status();
  ASSERT_FALSE(clip->hand_left.empty());
  v1::RetargetRequest req;
  ClipToProto(*clip, req.mutable_source());
  *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 1);
  auto stub = server_->stub();
  v1::RetargetResponse resp;
  grpc::Status status = Call(stub.get(), &v1::Retargeter::Stub::Retarget, req, &resp);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_TRUE(resp.has_whole_body());
  const v1::KeypointSequence& body = resp.whole_body();
  const int frames = static_cast<int>(clip->frames);
  ASSERT_EQ(body.frames(), frames);
  int with_hands = 0;
  for (const auto& [in, out, wrist] : {std::tuple{&clip->hand_left, &body.hand_left(), 7},
                                       std::tuple{&clip->hand_right, &body.hand_right(), 4}}) {
    ASSERT_EQ(out->size(), static_cast<int>(in->size()));
    for (int t = 0; t < frames; ++t) {
      for (int i = 0; i < 21; ++i) {
        const float c_in = (*in)[(t * 21 + i) * 3 + 2], c_out = (*out)[(t * 21 + i) * 3 + 2];
        const bool present =
            formats::IsMissing((*in)[(t * 21 + i) * 3], (*in)[(t * 21 + i) * 3 + 1], c_in) == false;
        EXPECT_EQ(c_out, present ? c_in : 0) << "frame " << t << " hand point " << i;
      }
      const float* w = &(*in)[t * 63];
      if (formats::IsMissing(w[0], w[1], w[2])) continue;
      ++with_hands;
      EXPECT_NEAR((*out)[t * 63], body.data((t * 25 + wrist) * 3), 1e-3) << "frame " << t;
      EXPECT_NEAR((*out)[t * 63 + 1], body.data((t * 25 + wrist) * 3 + 1), 1e-3) << "frame " << t;
    }
  }
  EXPECT_GT(with_hands, frames / 4) << "the clip's hands were read";
  int eyes = 0;
  for (int t = 0; t < frames; ++t) eyes += body.data((t * 25 + 15) * 3 + 2) > 0;
  EXPECT_GT(eyes, frames / 2) << "the right eye came along";
}

// RenderView with LABEL_FORMAT_OPENPOSE on a sequence (drawn as it is): a black canvas, the
// right upper arm in OpenPose's colour (at 0.6) at its midpoint, blue hand points, white face
// points, as the decoded PNG has them.
TEST_F(WholeBodyTest, RenderViewDrawsOpenPoseFramesWithHandsAndFace) {
  auto stub = server_->stub();
  v1::RenderViewRequest req;
  *req.mutable_sequence() = WithHandsAndFace(MakeSequence(Figure::kDancer, 4), 25);
  req.set_format(v1::LABEL_FORMAT_OPENPOSE);
  std::vector<v1::RenderViewResponse> frames;
  ASSERT_TRUE(RenderAll(stub.get(), req, &frames).ok());
  ASSERT_EQ(frames.size(), 4u);
  const v1::KeypointSequence& seq = req.sequence();
  for (const v1::RenderViewResponse& f : frames) {
    EXPECT_EQ(f.format(), v1::LABEL_FORMAT_OPENPOSE);
    const std::string& png = f.png();
    const cv::Mat image =
        cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
    ASSERT_EQ(image.cols, seq.width());
    const int t = f.frame_index();
    auto rgb = [&](float x, float y) {
      const cv::Vec3b bgr = image.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x));
      return cv::Vec3b(bgr[2], bgr[1], bgr[0]);
    };
    EXPECT_EQ(rgb(2, 2), cv::Vec3b(0, 0, 0)) << "black canvas";
    EXPECT_EQ(rgb(static_cast<float>(seq.width() - 3), static_cast<float>(seq.height() - 3)),
              cv::Vec3b(0, 0, 0));
    // Limb 2 of controlnet_aux's limbSeq: RShoulder (our 2) -> RElbow (our 3), colour 2.
    ASSERT_EQ(render::kOpenPoseLimbPairs[2], std::make_pair(2, 3));
    const float mx = (seq.data((t * 15 + 2) * 3) + seq.data((t * 15 + 3) * 3)) / 2;
    const float my = (seq.data((t * 15 + 2) * 3 + 1) + seq.data((t * 15 + 3) * 3 + 1)) / 2;
    cv::Vec3b dim;
    for (int c = 0; c < 3; ++c)
      dim[c] = static_cast<uchar>(render::kOpenPoseColoursRgb[2][c] * 0.6);
    EXPECT_EQ(rgb(mx, my), dim) << "frame " << t;
    const float* tip = &seq.hand_left().data()[(t * 21 + 20) * 3];
    EXPECT_EQ(rgb(tip[0], tip[1]), cv::Vec3b(0, 0, 255)) << "hand point, frame " << t;
    const float* face = &seq.face().data()[(t * 68 + 30) * 3];
    EXPECT_EQ(rgb(face[0], face[1]), cv::Vec3b(255, 255, 255)) << "face point, frame " << t;
  }
}

}  // namespace
}  // namespace transmomo::testing
