// Skeleton videos (render/video_writer.h, render/video_panels.h): written files open again with
// OpenCV with the right frame count and size; panels fit their tracks; failures leave no file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "render/video_panels.h"
#include "render/video_writer.h"

namespace transmomo::render {
namespace {
namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path d =
      fs::temp_directory_path() /
      ("transmomo-video-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A figure 200 px tall whose arms swing, walking right by 2 px a frame, in a 640x480 frame.
PanelTrack Walker(const std::string& title, int frames, float x0 = 200) {
  static const float kPose[15][2] = {{0, -190},  {0, -160},  {-25, -160}, {-35, -120}, {-40, -80},
                                     {25, -160}, {35, -120}, {40, -80},   {0, -90},    {-15, -90},
                                     {-18, -45}, {-20, 0},   {15, -90},   {18, -45},   {20, 0}};
  PanelTrack t;
  t.title = title;
  t.frames = frames;
  for (int f = 0; f < frames; ++f) {
    const float swing = 20 * std::sin(0.3f * f);
    for (int j = 0; j < 15; ++j) {
      float x = kPose[j][0], y = kPose[j][1];
      if (j == 4 || j == 7) x += (j == 4 ? swing : -swing);
      t.xy.push_back(x0 + 2 * f + x);
      t.xy.push_back(400 + y);
    }
  }
  return t;
}

struct VideoFacts {
  bool opened = false;
  int frames = 0;  // decoded, not the container's claim
  int width = 0, height = 0;
};

VideoFacts Inspect(const fs::path& path) {
  VideoFacts v;
  cv::VideoCapture cap(path.string());
  v.opened = cap.isOpened();
  cv::Mat frame;
  while (cap.read(frame)) {
    ++v.frames;
    v.width = frame.cols, v.height = frame.rows;
  }
  return v;
}

class VideoFormatTest : public ::testing::TestWithParam<std::string> {};

TEST_P(VideoFormatTest, WrittenVideoReopensWithItsFramesAndSize) {
  const fs::path path = TempDir() / ("clip" + GetParam());
  PanelLayout layout;
  layout.panel_width = 160, layout.panel_height = 240;
  const std::vector<PanelTrack> tracks = {Walker("source", 25), Walker("target", 10),
                                          Walker("result", 25)};
  const cv::Size size = PanelVideoSize(3, layout);
  ASSERT_EQ(size, cv::Size(480, 240));
  auto writer = VideoFileWriter::Open(path.string(), size.width, size.height, 30);
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(WritePanelVideo(tracks, layout, writer->get()).ok());
  EXPECT_EQ((*writer)->frames_written(), 25);  // the longest track; "target" loops
  const VideoFacts v = Inspect(path);
  ASSERT_TRUE(v.opened);
  EXPECT_EQ(v.frames, 25);
  EXPECT_EQ(v.width, 480);
  EXPECT_EQ(v.height, 240);
  // Only the finished video is left in the folder (the temporary file was renamed).
  EXPECT_EQ(std::distance(fs::directory_iterator(path.parent_path()), fs::directory_iterator()), 1);
}

INSTANTIATE_TEST_SUITE_P(Containers, VideoFormatTest, ::testing::Values(".mp4", ".avi"));

TEST(VideoWriterTest, RefusesBadNamesSizesAndFrames) {
  const fs::path dir = TempDir();
  EXPECT_EQ(VideoFileWriter::Open((dir / "a.mkv").string(), 64, 64, 30).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(VideoFileWriter::Open((dir / "a.mp4").string(), 63, 64, 30).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(VideoFileWriter::Open((dir / "a.mp4").string(), 64, 64, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto w = VideoFileWriter::Open((dir / "a.mp4").string(), 64, 64, 30);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ((*w)->Write(cv::Mat(32, 64, CV_8UC3)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ((*w)->Finish().code(), absl::StatusCode::kFailedPrecondition);  // no frames
}

TEST(VideoWriterTest, AbandonedVideoLeavesNoFile) {
  const fs::path dir = TempDir();
  {
    auto w = VideoFileWriter::Open((dir / "a.mp4").string(), 64, 64, 30);
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE((*w)->Write(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0))).ok());
  }  // destroyed without Finish
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(VideoPanelsTest, FitKeepsEveryPointInsideItsPanelBelowTheTitle) {
  PanelLayout layout;
  layout.panel_width = 200, layout.panel_height = 300;
  const std::vector<PanelTrack> tracks = {Walker("a", 40), Walker("b", 40, 900)};
  const std::vector<PanelFit> fits = FitPanels(tracks, layout);
  ASSERT_EQ(fits.size(), 2u);
  for (size_t i = 0; i < tracks.size(); ++i) {
    for (size_t k = 0; k < tracks[i].xy.size(); k += 2) {
      const float x = tracks[i].xy[k] * fits[i].scale + fits[i].offset_x;
      const float y = tracks[i].xy[k + 1] * fits[i].scale + fits[i].offset_y;
      EXPECT_GE(x, 0);
      EXPECT_LE(x, layout.panel_width);
      EXPECT_GE(y, 28);  // the title band
      EXPECT_LE(y, layout.panel_height);
    }
  }
  // Same extent (one is shifted by 700 px): same scale; the shift is undone by the offset.
  EXPECT_FLOAT_EQ(fits[0].scale, fits[1].scale);
  EXPECT_NEAR(fits[0].offset_x - fits[1].offset_x, 700 * fits[0].scale, 1e-2);
}

TEST(VideoPanelsTest, SharedScaleKeepsRelativeSizes) {
  PanelLayout layout;
  layout.shared_scale = true;
  PanelTrack small = Walker("small", 5);
  for (size_t k = 0; k < small.xy.size(); ++k) small.xy[k] *= 0.5f;  // half the size
  const std::vector<PanelFit> fits = FitPanels({Walker("big", 5), small}, layout);
  EXPECT_FLOAT_EQ(fits[0].scale, fits[1].scale);
  layout.shared_scale = false;
  const std::vector<PanelFit> own = FitPanels({Walker("big", 5), small}, layout);
  EXPECT_NEAR(own[1].scale, 2 * own[0].scale, 1e-4);
}

TEST(VideoPanelsTest, SharedFramePlacesEveryPanelAlikeAndAScenePanelDrawsEveryone) {
  PanelLayout layout;
  layout.shared_frame = true;
  PanelTrack moved = Walker("moved", 5);
  for (size_t k = 0; k < moved.xy.size(); k += 2) moved.xy[k] += 300;  // 300 px to the right
  const std::vector<PanelFit> fits = FitPanels({Walker("here", 5), moved}, layout);
  EXPECT_FLOAT_EQ(fits[0].scale, fits[1].scale);
  EXPECT_FLOAT_EQ(fits[0].offset_x, fits[1].offset_x);  // the shift stays visible
  EXPECT_FLOAT_EQ(fits[0].offset_y, fits[1].offset_y);

  // Two people in one panel: [frames, 2, 15, 2], the second absent (NaN) in frame 1.
  const PanelTrack a = Walker("a", 2);
  PanelTrack scene;
  scene.title = "scene";
  scene.frames = 2;
  scene.people = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int64_t f = 0; f < 2; ++f) {
    scene.xy.insert(scene.xy.end(), a.xy.begin() + f * 30, a.xy.begin() + (f + 1) * 30);
    for (int i = 0; i < 30; ++i) {
      scene.xy.push_back(f == 1 ? nan : a.xy[f * 30 + i] + (i % 2 == 0 ? 300.f : 0.f));
    }
  }
  layout.shared_frame = false;
  const std::vector<PanelFit> fit = FitPanels({scene}, layout);
  auto inked = [&](int64_t t) {
    const cv::Mat frame = ComposePanelFrame({scene}, fit, layout, t);
    cv::Mat grey, mask;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    cv::threshold(grey, mask, 200, 255, cv::THRESH_BINARY_INV);
    return cv::countNonZero(mask(cv::Rect(0, 30, frame.cols, frame.rows - 40)));
  };
  EXPECT_GT(inked(0), 1.6 * inked(1));  // two figures, then one
  PanelTrack wrong = scene;
  wrong.xy.resize(wrong.xy.size() - 2);
  EXPECT_FALSE(ComposeContactSheet({wrong}, layout, 1).ok());
}

TEST(VideoPanelsTest, DrawsTheFigureAndSkipsMissingJoints) {
  PanelLayout layout;
  layout.panel_width = 200, layout.panel_height = 300;
  PanelTrack t = Walker("a", 1);
  const std::vector<PanelFit> fits = FitPanels({t}, layout);
  const cv::Mat with = ComposePanelFrame({t}, fits, layout, 0);
  for (float& v : t.xy) v = std::nanf("");  // nobody detected
  const cv::Mat without = ComposePanelFrame({t}, fits, layout, 0);
  auto coloured = [](const cv::Mat& m) {  // pixels of the limb colours (not white or grey)
    int n = 0;
    for (int y = 0; y < m.rows; ++y) {
      for (int x = 0; x < m.cols; ++x) {
        const cv::Vec3b p = m.at<cv::Vec3b>(y, x);
        if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60) ++n;
      }
    }
    return n;
  };
  EXPECT_GT(coloured(with), 500);
  EXPECT_EQ(coloured(without), 0);
}

TEST(VideoPanelsTest, ContactSheetStacksEvenlySpacedFrames) {
  PanelLayout layout;
  layout.panel_width = 100, layout.panel_height = 150;
  const std::vector<PanelTrack> tracks = {Walker("a", 31), Walker("b", 31)};
  auto sheet = ComposeContactSheet(tracks, layout, 4);
  ASSERT_TRUE(sheet.ok()) << sheet.status();
  EXPECT_EQ(sheet->cols, 200);
  EXPECT_EQ(sheet->rows, 4 * 150);
  // Row 2 is frame 20 (0, 10, 20, 30): the same pixels as composing that frame alone.
  const cv::Mat frame20 = ComposePanelFrame(tracks, FitPanels(tracks, layout), layout, 20);
  EXPECT_EQ(cv::norm((*sheet)(cv::Rect(0, 300, 200, 150)), frame20, cv::NORM_INF), 0);
  // Never more rows than frames; bad counts refused.
  auto short_sheet = ComposeContactSheet({Walker("a", 2)}, layout, 8);
  ASSERT_TRUE(short_sheet.ok());
  EXPECT_EQ(short_sheet->rows, 2 * 150);
  EXPECT_FALSE(ComposeContactSheet(tracks, layout, 0).ok());
}

TEST(VideoPanelsTest, RefusesMisshapenTracks) {
  PanelTrack t = Walker("a", 3);
  t.xy.pop_back();
  auto w = VideoFileWriter::Open((TempDir() / "a.avi").string(), 360, 480, 30);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(WritePanelVideo({t}, PanelLayout{}, w->get()).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(WritePanelVideo({}, PanelLayout{}, w->get()).code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace transmomo::render
