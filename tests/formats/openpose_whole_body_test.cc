// formats/openpose_reader.h and openpose_writer.h with hands and face: the followed person's
// parts (empty arrays, all-zero parts, 68- and 70-point faces, --person), one-frame files,
// wrong lengths, the frame-size guess, and the BODY_25 writer's 25 joints, hands and face
// through a write -> read round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/body_parts.h"
#include "formats/file_io.h"
#include "formats/openpose_reader.h"
#include "formats/openpose_writer.h"
#include "tests/formats/body_poses.h"
#include "tests/formats/test_util.h"
#include "tests/formats/whole_body_poses.h"

namespace transmomo::formats {
namespace {

namespace fs = std::filesystem;
using testing::Body25;
using testing::FaceAt;
using testing::HandAt;
using testing::MakeTempDir;
using testing::StandingBody;
using testing::WriteFile;

struct Person {
  std::vector<float> pose, hand_left, hand_right, face;
};

// A person of `b` with both hands at its wrists and a `face_points` face (0: none).
Person WholePerson(const testing::Body& b, int face_points = 70) {
  return {Body25(b), HandAt(b.l_wrist), HandAt(b.r_wrist),
          face_points > 0 ? FaceAt(b.nose, face_points) : std::vector<float>()};
}

std::string FrameJson(const std::vector<Person>& people) {
  nlohmann::json list = nlohmann::json::array();
  for (const Person& p : people) {
    list.push_back({{"person_id", {-1}},
                    {"pose_keypoints_2d", p.pose},
                    {"face_keypoints_2d", p.face},
                    {"hand_left_keypoints_2d", p.hand_left},
                    {"hand_right_keypoints_2d", p.hand_right}});
  }
  return nlohmann::json{{"version", 1.3}, {"people", list}}.dump();
}

void ExpectPoints(const std::vector<float>& clip_part, int points, int64_t frame,
                  const std::vector<float>& expected, const char* what) {
  ASSERT_GE(clip_part.size(), static_cast<size_t>(frame + 1) * points * 3) << what;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(clip_part[frame * points * 3 + i], expected[i], 1e-3) << what << " " << i;
  }
}

TEST(OpenPoseWholeBodyTest, ReadsTheFollowedPersonsHandsAndFace) {
  const fs::path dir = MakeTempDir();
  const int frames = 6;
  for (int f = 0; f < frames; ++f) {
    Person main = WholePerson(StandingBody(200.f + 5.f * f, 100));
    const Person side = WholePerson(StandingBody(-250, 150, 0.5f), 68);
    if (f == 2) main.hand_left.clear();  // not detected in this frame
    if (f == 4) main.face = FaceAt(StandingBody(200.f + 5.f * f, 100).nose, 68);
    main.hand_right.clear();  // --hand off for this hand
    WriteFile(dir / ("take_" + std::to_string(f) + "_keypoints.json"),
              FrameJson(f % 2 ? std::vector{side, main} : std::vector{main, side}));
  }
  ReadOptions o;
  o.width = 1280, o.height = 720;
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25);
  EXPECT_EQ(clip->frames, frames);
  ASSERT_EQ(clip->hand_left.size(), frames * 21u * 3);
  EXPECT_TRUE(clip->hand_right.empty());  // the followed person never had one
  EXPECT_EQ(clip->face_points, 70);
  ASSERT_EQ(clip->face.size(), frames * 70u * 3);
  EXPECT_TRUE(ValidateClip(*clip).ok()) << ValidateClip(*clip);
  for (int f = 0; f < frames; ++f) {
    const testing::Body b = StandingBody(200.f + 5.f * f, 100);
    if (f == 2) {
      ExpectPoints(clip->hand_left, 21, f, std::vector<float>(63, 0.f), "absent hand");
    } else {
      ExpectPoints(clip->hand_left, 21, f, HandAt(b.l_wrist), "left hand");
    }
    ExpectPoints(clip->face, 70, f, FaceAt(b.nose, f == 4 ? 68 : 70), "face");
  }
  // The 68-point face of frame 4 has its pupils (0, 0, 0).
  for (int i = 68 * 3; i < 70 * 3; ++i) EXPECT_EQ(clip->face[4 * 210 + i], 0.f) << i;

  // --person 1 follows the smaller person, and takes its hands and 68-point face.
  o.tracking.person = 1;
  clip = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  const testing::Body side = StandingBody(-250, 150, 0.5f);
  EXPECT_EQ(clip->face_points, 68);
  ASSERT_EQ(clip->hand_right.size(), frames * 21u * 3);
  for (int f = 0; f < frames; ++f) {
    ExpectPoints(clip->hand_right, 21, f, HandAt(side.r_wrist), "side's right hand");
    ExpectPoints(clip->face, 68, f, FaceAt(side.nose, 68), "side's face");
  }
}

// ReadOptions::every_person: each person a clip of their own with their hands and face, the
// same as reading that person alone (--person k), and the frame and rate of the file.
TEST(OpenPoseWholeBodyTest, EveryPersonIsAClipOfTheirOwnWithTheirHandsAndFace) {
  const fs::path dir = MakeTempDir();
  const int frames = 6;
  for (int f = 0; f < frames; ++f) {
    const Person main = WholePerson(StandingBody(200.f + 5.f * f, 100));
    const Person side = WholePerson(StandingBody(-250, 150, 0.5f), 68);
    std::vector<Person> people = f % 2 ? std::vector{side, main} : std::vector{main, side};
    if (f >= 4) people.push_back(WholePerson(StandingBody(700, 120, 0.8f)));  // enters late
    WriteFile(dir / ("take_" + std::to_string(f) + "_keypoints.json"), FrameJson(people));
  }
  ReadOptions o;
  o.width = 1280, o.height = 720;
  o.every_person = true;
  absl::StatusOr<KeypointClip> all = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(all.ok()) << all.status();
  ASSERT_EQ(all->people.size(), 3u);
  ASSERT_EQ(all->everyone.size(), 3u);
  o.every_person = false;
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    o.tracking.person = k;
    absl::StatusOr<KeypointClip> alone = ReadOpenPoseFolder(dir.string(), o);
    ASSERT_TRUE(alone.ok()) << alone.status();
    const KeypointClip& one = all->everyone[k];
    EXPECT_TRUE(ValidateClip(one).ok()) << ValidateClip(one);
    EXPECT_EQ(one.layout, alone->layout);
    EXPECT_EQ(one.width, 1280);
    EXPECT_EQ(one.fps, alone->fps);
    const int64_t first = all->people[k].first_frame;
    EXPECT_EQ(one.frames, all->people[k].last_frame - first + 1);
    const size_t pose = 25 * 3, hand = 21 * 3;
    auto span = [&](const std::vector<float>& v, size_t size) {
      return std::vector<float>(v.begin() + first * size, v.begin() + (first + one.frames) * size);
    };
    EXPECT_EQ(one.data, span(alone->data, pose));
    EXPECT_EQ(one.hand_left, span(alone->hand_left, hand));
    EXPECT_EQ(one.face_points, alone->face_points);
    EXPECT_EQ(one.face, span(alone->face, alone->face_points * 3));
  }
  EXPECT_EQ(all->everyone[2].frames, 2);  // frames 4 and 5

  // A clip with everyone is a scene: written with every person, it reads back the same.
  const fs::path out = MakeTempDir() / "scene";
  ASSERT_TRUE(WriteOpenPoseFolder(*all, out.string()).ok());
  o.tracking.person = 0;
  o.every_person = true;
  absl::StatusOr<KeypointClip> back = ReadOpenPoseFolder(out.string(), o);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->everyone.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(back->people[k].first_frame, all->people[k].first_frame) << k;
    ASSERT_EQ(back->everyone[k].data.size(), all->everyone[k].data.size()) << k;
    for (size_t i = 0; i < back->everyone[k].data.size(); ++i) {
      ASSERT_NEAR(back->everyone[k].data[i], all->everyone[k].data[i], 1e-3) << k << " " << i;
    }
    EXPECT_EQ(back->everyone[k].face_points, 70) << k;  // 68-point faces are written as 70
  }
}

TEST(OpenPoseWholeBodyTest, PartsWithoutAFoundPointLeaveTheFieldEmpty) {
  const fs::path dir = MakeTempDir();
  for (int f = 0; f < 3; ++f) {
    Person p = WholePerson(StandingBody(), 0);
    p.hand_left = std::vector<float>(63, 0.f);  // OpenPose --hand: an undetected hand is zeros
    p.hand_right.clear();
    WriteFile(dir / ("c_" + std::to_string(f) + "_keypoints.json"), FrameJson({p}));
  }
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_TRUE(clip->hand_left.empty());
  EXPECT_TRUE(clip->hand_right.empty());
  EXPECT_TRUE(clip->face.empty());
  EXPECT_EQ(clip->face_points, 0);
}

TEST(OpenPoseWholeBodyTest, OneFrameFileIsAOneFrameClipWithHands) {
  const nlohmann::json j = nlohmann::json::parse(FrameJson({WholePerson(StandingBody())}));
  absl::StatusOr<OpenPoseFrame> frame = ParseOpenPoseFrameWithParts(j, "one.json");
  ASSERT_TRUE(frame.ok()) << frame.status();
  ASSERT_EQ(frame->people.size(), 1u);
  ASSERT_EQ(frame->parts.size(), 1u);
  absl::StatusOr<KeypointClip> clip = ClipFromOpenPoseFrames({*frame}, {"one.json"}, {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frames, 1);
  ExpectPoints(clip->hand_left, 21, 0, HandAt(StandingBody().l_wrist), "left");
  ExpectPoints(clip->hand_right, 21, 0, HandAt(StandingBody().r_wrist), "right");
  EXPECT_EQ(clip->face_points, 70);
  // The bodies-only entry points still give the body.
  absl::StatusOr<Candidates> people = ParseOpenPoseFrame(j, "one.json");
  ASSERT_TRUE(people.ok());
  EXPECT_EQ(people->front(), Body25(StandingBody()));
}

TEST(OpenPoseWholeBodyTest, WrongPartLengthsNameTheFileAndTheField) {
  const fs::path dir = MakeTempDir();
  WriteFile(dir / "a_000_keypoints.json", FrameJson({WholePerson(StandingBody())}));
  Person bad = WholePerson(StandingBody());
  bad.hand_left.resize(60);
  WriteFile(dir / "a_001_keypoints.json", FrameJson({WholePerson(StandingBody(), 0), bad}));
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(clip.status().message().find("a_001_keypoints.json: people[1].hand_left_keypoints_2d "
                                         "has 60 numbers; expected 63 (21 points)"),
            std::string::npos)
      << clip.status();

  bad = WholePerson(StandingBody());
  bad.face.resize(207);
  WriteFile(dir / "a_001_keypoints.json", FrameJson({bad}));
  clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("people[0].face_keypoints_2d has 207 numbers; expected "
                                         "210 (70 points) or 204 (68 points)"),
            std::string::npos)
      << clip.status();

  nlohmann::json j = nlohmann::json::parse(FrameJson({WholePerson(StandingBody())}));
  j["people"][0]["hand_right_keypoints_2d"][5] = "x";
  absl::StatusOr<OpenPoseFrame> frame = ParseOpenPoseFrameWithParts(j, "f.json");
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(frame.status().message().find("f.json: people[0].hand_right_keypoints_2d[5] is not a "
                                          "number"),
            std::string::npos)
      << frame.status();
  j["people"][0]["hand_right_keypoints_2d"] = 3;
  EXPECT_FALSE(ParseOpenPoseFrameWithParts(j, "f.json").ok());
}

TEST(OpenPoseWholeBodyTest, FrameSizeGuessCountsTheHands) {
  const fs::path dir = MakeTempDir();
  Person p = WholePerson(StandingBody(), 0);
  p.hand_right = testing::Grid(21, 700, 200);  // a hand reaching past 640
  WriteFile(dir / "0.json", FrameJson({p}));
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->width, 1280);
  EXPECT_EQ(clip->height, 720);
}

// A BODY_25 clip of a person walking right, with eyes, ears, feet, hands and a face.
KeypointClip WholeBodyClip(int frames, int face_points) {
  KeypointClip c;
  c.layout = KeypointLayout::kBody25;
  c.width = 1280, c.height = 720, c.fps = 25, c.frames = frames;
  c.face_points = face_points;
  for (int f = 0; f < frames; ++f) {
    const testing::Body b = StandingBody(3.3337f * f, 0.25f * f);
    const std::vector<float> body = Body25(b, 0.7f), left = HandAt(b.l_wrist, 0.6f),
                             right = HandAt(b.r_wrist, 0.5f), face = FaceAt(b.nose, face_points);
    c.data.insert(c.data.end(), body.begin(), body.end());
    c.hand_left.insert(c.hand_left.end(), left.begin(), left.end());
    c.hand_right.insert(c.hand_right.end(), right.begin(), right.end());
    c.face.insert(c.face.end(), face.begin(), face.end());
  }
  return c;
}

TEST(OpenPoseWholeBodyTest, WriterWritesTheBody25JointsHandsAndFace) {
  const fs::path dir = MakeTempDir() / "whole";
  KeypointClip clip = WholeBodyClip(4, 68);
  for (int i = 0; i < 63; ++i) clip.hand_right[2 * 63 + i] = 0;  // frame 2: no right hand
  ASSERT_TRUE(WriteOpenPoseFolder(clip, dir.string()).ok());
  absl::StatusOr<nlohmann::json> j =
      ReadJsonFile((dir / "whole_000000000002_keypoints.json").string());
  ASSERT_TRUE(j.ok()) << j.status();
  const nlohmann::json& p = (*j)["people"][0];
  ASSERT_EQ(p["pose_keypoints_2d"].size(), 75u);
  const std::vector<float> body = Body25(StandingBody(3.3337f * 2, 0.5f), 0.7f);
  for (int i = 0; i < 75; ++i) {
    EXPECT_NEAR(p["pose_keypoints_2d"][i].get<double>(), body[i], 1e-3) << i;  // feet included
  }
  EXPECT_EQ(p["hand_left_keypoints_2d"].size(), 63u);
  EXPECT_EQ(p["hand_right_keypoints_2d"], nlohmann::json(std::vector<double>(63, 0.0)));
  ASSERT_EQ(p["face_keypoints_2d"].size(), 210u);  // 68 points written as 70
  for (int i = 204; i < 210; ++i) EXPECT_EQ(p["face_keypoints_2d"][i], 0) << i;

  ReadOptions o;
  o.width = 1280, o.height = 720, o.fps = 25;
  absl::StatusOr<KeypointClip> back = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, KeypointLayout::kBody25);
  ASSERT_EQ(back->data.size(), clip.data.size());
  for (size_t i = 0; i < clip.data.size(); ++i) EXPECT_NEAR(back->data[i], clip.data[i], 1e-3) << i;
  ASSERT_EQ(back->hand_left.size(), clip.hand_left.size());
  for (size_t i = 0; i < clip.hand_left.size(); ++i) {
    EXPECT_NEAR(back->hand_left[i], clip.hand_left[i], 1e-3) << i;
    EXPECT_NEAR(back->hand_right[i], clip.hand_right[i], 1e-3) << i;
  }
  EXPECT_EQ(back->face_points, 70);
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 68 * 3; ++i) {
      EXPECT_NEAR(back->face[f * 210 + i], clip.face[f * 204 + i], 1e-3) << f << " " << i;
    }
    for (int i = 68 * 3; i < 210; ++i) EXPECT_EQ(back->face[f * 210 + i], 0.f);
  }

  // Without parts, the part arrays are empty, as OpenPose writes disabled parts.
  KeypointClip bare = WholeBodyClip(1, 70);
  bare.hand_left.clear(), bare.hand_right.clear(), bare.face.clear(), bare.face_points = 0;
  ASSERT_TRUE(WriteOpenPoseFolder(bare, (dir / "bare").string()).ok());
  j = ReadJsonFile((dir / "bare" / "bare_000000000000_keypoints.json").string());
  ASSERT_TRUE(j.ok());
  for (const char* key :
       {"face_keypoints_2d", "hand_left_keypoints_2d", "hand_right_keypoints_2d"}) {
    EXPECT_EQ((*j)["people"][0][key], nlohmann::json::array()) << key;
  }
}

TEST(OpenPoseWholeBodyTest, WriterPutsOtherLayoutsEyesAndEarsInBody25) {
  KeypointClip clip;
  clip.layout = KeypointLayout::kCoco17;
  clip.width = 640, clip.height = 480, clip.fps = 30, clip.frames = 1;
  clip.data = testing::Coco17(StandingBody());
  const fs::path dir = MakeTempDir() / "c17";
  ASSERT_TRUE(WriteOpenPoseFolder(clip, dir.string()).ok());
  absl::StatusOr<nlohmann::json> j =
      ReadJsonFile((dir / "c17_000000000000_keypoints.json").string());
  ASSERT_TRUE(j.ok());
  const nlohmann::json& pose = (*j)["people"][0]["pose_keypoints_2d"];
  const std::vector<float> body25 = Body25(StandingBody());
  for (int i = 0; i < 19 * 3; ++i) EXPECT_NEAR(pose[i].get<double>(), body25[i], 1e-3) << i;
  for (int i = 19 * 3; i < 75; ++i) EXPECT_EQ(pose[i], 0) << i;  // COCO-17 has no feet
}

TEST(OpenPoseWholeBodyTest, WriterRefusesPartsOfTheWrongSize) {
  KeypointClip clip = WholeBodyClip(2, 70);
  clip.hand_left.pop_back();
  const absl::Status s = WriteOpenPoseFolder(clip, (MakeTempDir() / "bad").string());
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
}

}  // namespace
}  // namespace transmomo::formats
