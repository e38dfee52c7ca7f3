// Panel videos; see video_panels.h.
#include "render/video_panels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "model/skeleton.h"
#include "render/pose_drawing.h"

namespace transmomo::render {
namespace {

constexpr int kTitleBand = 28;            // pixels at the top of a panel for its title
constexpr float kMarginFraction = 0.06f;  // of the panel's smaller side, around the figure

int Columns(int panels, const PanelLayout& layout) {
  return layout.columns > 0 ? std::min(layout.columns, std::max(panels, 1)) : std::max(panels, 1);
}

struct Box {
  float x0 = std::numeric_limits<float>::max(), y0 = x0;
  float x1 = std::numeric_limits<float>::lowest(), y1 = x1;
  bool empty() const { return x0 > x1; }
};

Box Bounds(const PanelTrack& track) {
  Box b;
  for (size_t i = 0; i + 1 < track.xy.size(); i += 2) {
    const float x = track.xy[i], y = track.xy[i + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
    b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
  }
  return b;
}

}  // namespace

cv::Size PanelVideoSize(int panels, const PanelLayout& layout) {
  const int columns = Columns(panels, layout);
  const int rows = (std::max(panels, 1) + columns - 1) / columns;
  return cv::Size(columns * layout.panel_width, rows * layout.panel_height);
}

std::vector<PanelFit> FitPanels(const std::vector<PanelTrack>& tracks, const PanelLayout& layout) {
  const float margin = kMarginFraction * std::min(layout.panel_width, layout.panel_height);
  const float avail_w = layout.panel_width - 2 * margin;
  const float avail_h = layout.panel_height - kTitleBand - 2 * margin;
  std::vector<Box> boxes;
  std::vector<float> scales;
  Box all;  // every track's points (shared_frame)
  for (const PanelTrack& t : tracks) {
    const Box b = Bounds(t);
    all.x0 = std::min(all.x0, b.x0), all.x1 = std::max(all.x1, b.x1);
    all.y0 = std::min(all.y0, b.y0), all.y1 = std::max(all.y1, b.y1);
  }
  for (const PanelTrack& t : tracks) {
    boxes.push_back(layout.shared_frame ? all : Bounds(t));
    const Box& b = boxes.back();
    float s = 1;
    if (!b.empty()) {
      // A figure standing still has a zero-width box in one axis: guard the division.
      s = std::min(avail_w / std::max(b.x1 - b.x0, 1.0f), avail_h / std::max(b.y1 - b.y0, 1.0f));
    }
    scales.push_back(s);
  }
  if (layout.shared_scale && !scales.empty()) {
    const float s = *std::min_element(scales.begin(), scales.end());
    std::fill(scales.begin(), scales.end(), s);
  }
  std::vector<PanelFit> fits;
  for (size_t i = 0; i < tracks.size(); ++i) {
    PanelFit f;
    f.scale = scales[i];
    if (!boxes[i].empty()) {
      const float cx = 0.5f * (boxes[i].x0 + boxes[i].x1), cy = 0.5f * (boxes[i].y0 + boxes[i].y1);
      f.offset_x = 0.5f * layout.panel_width - cx * f.scale;
      f.offset_y = kTitleBand + 0.5f * (layout.panel_height - kTitleBand) - cy * f.scale;
    }
    fits.push_back(f);
  }
  return fits;
}

namespace {

// `pose` moved by `fit` (panel pixel = point * scale + offset) and drawn OpenPose-style into
// *panel (CV_8UC3, black).
void DrawWholeBody(const OpenPosePose& pose, const PanelFit& fit, cv::Mat* panel) {
  OpenPosePose moved = pose;
  for (std::vector<float>* part : {&moved.body, &moved.hand_left, &moved.hand_right, &moved.face}) {
    for (size_t i = 0; i + 2 < part->size(); i += 3) {
      (*part)[i] = (*part)[i] * fit.scale + fit.offset_x;
      (*part)[i + 1] = (*part)[i + 1] * fit.scale + fit.offset_y;
    }
  }
  Canvas canvas;
  canvas.width = panel->cols;
  canvas.height = panel->rows;
  cv::Mat drawn;
  RenderOpenPoseFrame(moved, canvas, {}, &drawn);
  drawn.copyTo(*panel);
}

}  // namespace

cv::Mat ComposePanelFrame(const std::vector<PanelTrack>& tracks, const std::vector<PanelFit>& fits,
                          const PanelLayout& layout, int64_t t) {
  const cv::Size size = PanelVideoSize(static_cast<int>(tracks.size()), layout);
  cv::Mat frame(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const int columns = Columns(static_cast<int>(tracks.size()), layout);
  const int thickness = std::max(2, layout.panel_height / 120);
  for (size_t i = 0; i < tracks.size(); ++i) {
    const PanelTrack& track = tracks[i];
    const int px = static_cast<int>(i) % columns * layout.panel_width;
    const int py = static_cast<int>(i) / columns * layout.panel_height;
    cv::Mat panel = frame(cv::Rect(px, py, layout.panel_width, layout.panel_height));
    if (track.frames > 0) {
      const int64_t f = t % track.frames;
      float pose[2 * kNumJoints];
      for (int k = 0; k < track.people && track.whole_body.empty(); ++k) {
        const float* from = &track.xy[((f * track.people + k) * kNumJoints) * 2];
        for (int j = 0; j < kNumJoints; ++j) {
          pose[2 * j] = from[2 * j] * fits[i].scale + fits[i].offset_x;
          pose[2 * j + 1] = from[2 * j + 1] * fits[i].scale + fits[i].offset_y;
        }
        DrawStickFigure(&panel, pose, thickness, /*faded=*/false);
      }
      if (!track.whole_body.empty()) {
        panel.setTo(cv::Scalar(0, 0, 0));
        DrawWholeBody(track.whole_body[f], fits[i], &panel);
      }
    }
    // The title shrinks to fit its panel.
    int baseline = 0;
    const int text_w =
        cv::getTextSize(track.title, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &baseline).width;
    const double font = text_w > layout.panel_width - 16
                            ? 0.6 * (layout.panel_width - 16) / std::max(text_w, 1)
                            : 0.6;
    const cv::Scalar ink =
        track.whole_body.empty() ? cv::Scalar(40, 40, 40) : cv::Scalar(230, 230, 230);
    cv::putText(panel, track.title, cv::Point(8, kTitleBand - 8), cv::FONT_HERSHEY_SIMPLEX, font,
                ink, 1, cv::LINE_AA);
    // Panel borders: a light grey line on the right and bottom edges.
    cv::rectangle(panel, cv::Rect(0, 0, layout.panel_width, layout.panel_height),
                  cv::Scalar(210, 210, 210), 1);
  }
  const std::string stamp = absl::StrCat(t);
  cv::putText(frame, stamp,
              cv::Point(size.width - 12 * static_cast<int>(stamp.size()) - 8, size.height - 10),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  return frame;
}

namespace {

// The video's length, after checking every track.
absl::StatusOr<int64_t> VideoFrames(const std::vector<PanelTrack>& tracks) {
  if (tracks.empty()) return absl::InvalidArgumentError("a video needs at least one panel");
  int64_t frames = 0;
  for (const PanelTrack& t : tracks) {
    if (t.frames < 1 || t.people < 1 ||
        t.xy.size() != static_cast<size_t>(t.frames) * t.people * kNumJoints * 2) {
      return absl::InvalidArgumentError(absl::StrCat("panel \"", t.title, "\": ", t.xy.size(),
                                                     " numbers for ", t.frames, " frames of ",
                                                     t.people, " x 15 joints (x, y)"));
    }
    if (t.people > 1 && !t.whole_body.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("panel \"", t.title, "\": whole-body poses are for one person"));
    }
    if (!t.whole_body.empty() && t.whole_body.size() != static_cast<size_t>(t.frames)) {
      return absl::InvalidArgumentError(
          absl::StrCat("panel \"", t.title, "\": ", t.whole_body.size(), " whole-body poses for ",
                       t.frames, " frames"));
    }
    frames = std::max(frames, t.frames);
  }
  return frames;
}

}  // namespace

absl::StatusOr<cv::Mat> ComposeContactSheet(const std::vector<PanelTrack>& tracks,
                                            const PanelLayout& layout, int samples) {
  auto frames = VideoFrames(tracks);
  if (!frames.ok()) return frames.status();
  if (samples < 1 || samples > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("sheet samples ", samples, " must lie in [1, 64]"));
  }
  samples = static_cast<int>(std::min<int64_t>(samples, *frames));
  const std::vector<PanelFit> fits = FitPanels(tracks, layout);
  std::vector<cv::Mat> rows;
  for (int k = 0; k < samples; ++k) {
    const int64_t t = samples == 1 ? 0 : k * (*frames - 1) / (samples - 1);
    rows.push_back(ComposePanelFrame(tracks, fits, layout, t));
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  return sheet;
}

absl::Status WritePanelVideo(const std::vector<PanelTrack>& tracks, const PanelLayout& layout,
                             VideoFileWriter* writer) {
  auto frame_count = VideoFrames(tracks);
  if (!frame_count.ok()) return frame_count.status();
  const int64_t frames = *frame_count;
  const std::vector<PanelFit> fits = FitPanels(tracks, layout);
  for (int64_t t = 0; t < frames; ++t) {
    if (auto s = writer->Write(ComposePanelFrame(tracks, fits, layout, t)); !s.ok()) return s;
  }
  return writer->Finish();
}

}  // namespace transmomo::render
