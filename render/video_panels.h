// Skeleton videos made of panels: each panel draws one 15-joint 2D sequence as a stick figure
// (render/pose_drawing.h) with a title; panels sit in a grid. This is what the client's video
// commands compose: one panel (a skeleton video), source | target | result side by side (the
// paper's Fig. 6), a row of novel views (Fig. 7) and a grid of interpolated codes (Fig. 8).
//
// Units: a track's points are pixels of its own frame (x right, y down); NaN marks a missing
// point. Each track is fitted to its panel by a uniform scale and a shift that keep every point
// of every frame inside the panel (below the title band), so a figure that walks across its
// frame also walks across its panel. The video lasts as long as the longest track; shorter
// tracks loop.
#ifndef TRANSMOMO_RENDER_VIDEO_PANELS_H_
#define TRANSMOMO_RENDER_VIDEO_PANELS_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "render/openpose_drawing.h"
#include "render/video_writer.h"

namespace transmomo::render {

struct PanelTrack {
  std::string title;
  int64_t frames = 0;
  // [frames, people, 15, 2], pixels of the track's frame; NaN = missing (a person of a scene
  // not in a frame: all NaN). One person but for a scene, whose people are all drawn.
  int people = 1;
  std::vector<float> xy;
  // Optional, one per frame: the whole body in the same pixels (one person only). A track with
  // it is drawn OpenPose-style (render/openpose_drawing.h) on a black panel instead of as a
  // stick figure; `xy` still places it in its panel.
  std::vector<OpenPosePose> whole_body;
};

struct PanelLayout {
  int panel_width = 360;   // pixels, even
  int panel_height = 480;  // pixels, even
  int columns = 0;         // panels per row; 0 = all in one row
  // One scale for every panel (views or blends of one body keep their relative size) instead
  // of each track filling its own panel.
  bool shared_scale = false;
  // One scale and one placement for every panel: tracks in one frame (a scene and its
  // retarget) stay where they are relative to each other from panel to panel.
  bool shared_frame = false;
};

// Where a track lands in its panel: panel pixel = point * scale + offset.
struct PanelFit {
  float scale = 1;
  float offset_x = 0, offset_y = 0;
};

// Video size of `panels` panels in `layout`: columns x rows panels.
cv::Size PanelVideoSize(int panels, const PanelLayout& layout);

// Fits of every track (see the header); a track without any finite point gets scale 1.
std::vector<PanelFit> FitPanels(const std::vector<PanelTrack>& tracks, const PanelLayout& layout);

// Frame `t` of the video (BGR, PanelVideoSize): track i shows its frame t mod its length.
cv::Mat ComposePanelFrame(const std::vector<PanelTrack>& tracks, const std::vector<PanelFit>& fits,
                          const PanelLayout& layout, int64_t t);

// Checks the tracks (non-empty, xy sized frames x 30, whole_body empty or one per frame), then
// writes every frame to `writer` (opened with PanelVideoSize) and finishes it.
absl::Status WritePanelVideo(const std::vector<PanelTrack>& tracks, const PanelLayout& layout,
                             VideoFileWriter* writer);

// A still of the video for documents and reviews: `samples` frames spread evenly over the
// video's length (first and last included), stacked top to bottom, each with its frame number.
// Returns BGR, width PanelVideoSize().width, height samples x PanelVideoSize().height.
absl::StatusOr<cv::Mat> ComposeContactSheet(const std::vector<PanelTrack>& tracks,
                                            const PanelLayout& layout, int samples);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_VIDEO_PANELS_H_
