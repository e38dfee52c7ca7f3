// Sequence outputs; see sequence_output.h.
#include "client/cli/sequence_output.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "formats/keypoint_layouts.h"
#include "render/png.h"
#include "render/video_writer.h"

namespace transmomo::client {
namespace fs = std::filesystem;

absl::StatusOr<OutputKind> OutputKindFor(const std::string& out) {
  if (out.empty() || out == "-") return OutputKind::kStdout;
  const std::string ext = absl::AsciiStrToLower(fs::path(out).extension().string());
  if (absl::EndsWith(out, "/") || fs::is_directory(out) || ext.empty()) {
    return OutputKind::kOpenPoseFolder;
  }
  if (ext == ".json") {
    return absl::EndsWithIgnoreCase(out, ".pose.json") ? OutputKind::kPoseKeypoint
                                                       : OutputKind::kJson;
  }
  if (ext == ".npy") return OutputKind::kNpy;
  if (render::IsVideoPath(out)) return OutputKind::kVideo;
  if (ext == ".png") return OutputKind::kSheet;
  return absl::InvalidArgumentError(absl::StrCat(
      "--out ", out, ": unknown output \"", ext,
      "\"; use NAME.json (our JSON), NAME.pose.json (POSE_KEYPOINT JSON), NAME.npy ([15, 2, T] "
      "NumPy), NAME.mp4 or NAME.avi (skeleton video), NAME.png (still of the video), a folder "
      "(OpenPose JSON per frame) or - (stdout)"));
}

render::PanelTrack TrackFromScene(const formats::KeypointClip& scene, const std::string& title) {
  render::PanelTrack t;
  t.title = title;
  t.frames = scene.frames;
  t.people = static_cast<int>(scene.everyone.size());
  t.xy.assign(static_cast<size_t>(scene.frames) * t.people * 15 * 2,
              std::numeric_limits<float>::quiet_NaN());
  for (int k = 0; k < t.people; ++k) {
    const render::PanelTrack one = TrackFromClip(scene.everyone[k], "");
    const int64_t first =
        k < static_cast<int>(scene.people.size()) ? scene.people[k].first_frame : 0;
    for (int64_t i = 0; i < one.frames && first + i < scene.frames; ++i) {
      std::copy(one.xy.begin() + i * 30, one.xy.begin() + (i + 1) * 30,
                t.xy.begin() + ((first + i) * t.people + k) * 30);
    }
  }
  return t;
}

render::PanelTrack TrackFromClip(const formats::KeypointClip& clip, const std::string& title) {
  const formats::KeypointClip ours = formats::ToOurJoints(clip);
  render::PanelTrack t;
  t.title = title;
  t.frames = ours.frames;
  t.xy.resize(static_cast<size_t>(ours.frames) * 15 * 2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int64_t i = 0; i < ours.frames * 15; ++i) {
    const float* p = &ours.data[i * 3];
    const bool missing = formats::IsMissing(p[0], p[1], p[2]);
    t.xy[i * 2] = missing ? nan : p[0];
    t.xy[i * 2 + 1] = missing ? nan : p[1];
  }
  return t;
}

absl::Status WriteTracksVideo(const OutputOptions& o, const std::vector<render::PanelTrack>& tracks,
                              int columns, bool shared_scale, double fps, bool shared_frame) {
  if (!(fps > 0 && fps <= 240)) fps = 30;
  render::PanelLayout layout;
  layout.panel_width = o.panel_width;
  layout.panel_height = o.panel_height;
  layout.columns = columns;
  layout.shared_scale = shared_scale;
  layout.shared_frame = shared_frame;
  const cv::Size size = render::PanelVideoSize(static_cast<int>(tracks.size()), layout);
  if (absl::EndsWithIgnoreCase(o.path, ".png")) {
    auto sheet = render::ComposeContactSheet(tracks, layout, o.sheet_frames);
    if (!sheet.ok()) return sheet.status();
    auto png = render::EncodePng(*sheet, 6);
    if (!png.ok()) return png.status();
    if (auto s = WriteTextFile(o.path, *png); !s.ok()) return s;
    if (!o.quiet) {
      std::cerr << "wrote " << o.path << " (" << sheet->cols << "x" << sheet->rows << ")\n";
    }
    return absl::OkStatus();
  }
  auto writer = render::VideoFileWriter::Open(o.path, size.width, size.height, fps);
  if (!writer.ok()) return writer.status();
  if (auto s = render::WritePanelVideo(tracks, layout, writer->get()); !s.ok()) return s;
  if (!o.quiet) {
    std::cerr << "wrote " << o.path << " (" << (*writer)->frames_written() << " frames, "
              << size.width << "x" << size.height << ", " << fps << " fps)\n";
  }
  return absl::OkStatus();
}

absl::Status WriteSequenceOutput(const OutputOptions& o, const formats::KeypointClip& clip,
                                 const nlohmann::json& json) {
  auto kind = OutputKindFor(o.path);
  if (!kind.ok()) return kind.status();
  switch (*kind) {
    case OutputKind::kStdout:
      std::cout << json.dump() << "\n";
      return absl::OkStatus();
    case OutputKind::kJson:
      if (auto s = WriteTextFile(o.path, json.dump() + "\n"); !s.ok()) return s;
      break;
    case OutputKind::kNpy:
      if (!clip.everyone.empty()) {
        return absl::InvalidArgumentError(
            "a .npy holds one person; write a scene to .json, .pose.json, a folder or a video");
      }
      if (auto s = WriteNpy(formats::ToOurJoints(clip), o.path); !s.ok()) return s;
      break;
    case OutputKind::kPoseKeypoint:
      if (auto s = WritePoseKeypoint(clip, o.path); !s.ok()) return s;
      break;
    case OutputKind::kOpenPoseFolder:
      if (auto s = WriteOpenPoseFolder(clip, o.path, o.overwrite); !s.ok()) return s;
      break;
    case OutputKind::kVideo:
    case OutputKind::kSheet:
      return WriteTracksVideo(
          o, {clip.everyone.empty() ? TrackFromClip(clip, "") : TrackFromScene(clip, "")}, 1, false,
          clip.fps);
  }
  if (!o.quiet) std::cerr << "wrote " << o.path << "\n";
  return absl::OkStatus();
}

}  // namespace transmomo::client
