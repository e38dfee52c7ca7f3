// transmomo-make-examples: writes the example clips of examples/ in our JSON format
// (client/cli/clip_io.h) from the project's own procedural motion (model/synthetic_motion.h),
// seen by a pinhole camera into a 1280x720 frame at 30 fps:
//   walker.json  a tall, long-legged figure walking across the frame (TRANSMOMO15 layout)
//   dancer.json  a shorter, stockier figure dancing on the spot (BODY_25 layout, the extra
//                10 joints missing, a few wrist points dropped like a detector would)
// Deterministic: rerunning reproduces the committed files byte for byte.
//   build/bin/transmomo-make-examples --out_dir examples
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "client/cli/clip_io.h"
#include "common/program_usage.h"
#include "formats/transmomo_json.h"
#include "model/synthetic_motion.h"

ABSL_FLAG(std::string, out_dir, "examples", "folder to write walker.json and dancer.json into");

namespace {

constexpr int kWidth = 1280, kHeight = 720;
constexpr double kFps = 30;
// Camera on +Z looking at the origin (image x = world +X, image y = world -Y).
constexpr double kCameraDistance = 6.0;  // metres
constexpr double kCameraHeight = 1.0;    // metres
constexpr double kFocal = 1410.0;        // pixels: a 1.7 m figure at 6 m is ~400 px tall

// xyz: [frames, 15, 3] metres (Y up). Returns [frames, joints, 3] (x, y, c) pixels.
std::vector<float> Project(const std::vector<float>& xyz, int64_t frames, int joints,
                           double offset_x, double offset_z, unsigned seed) {
  std::vector<float> out(frames * joints * 3, 0.f);
  unsigned state = seed;
  for (int64_t f = 0; f < frames; ++f) {
    for (int j = 0; j < 15; ++j) {
      const float* p = &xyz[(f * 15 + j) * 3];
      const double depth = kCameraDistance - (p[2] + offset_z);
      float* q = &out[(f * joints + j) * 3];
      q[0] = static_cast<float>(kWidth / 2.0 + kFocal * (p[0] + offset_x) / depth);
      q[1] = static_cast<float>(kHeight / 2.0 - kFocal * (p[1] - kCameraHeight) / depth);
      state = state * 1103515245u + 12345u;  // a detector-like confidence in [0.8, 1)
      q[2] = 0.8f + 0.2f * static_cast<float>((state >> 16) & 0x7fff) / 32768.f;
    }
  }
  return out;
}

transmomo::SyntheticOptions Motion(transmomo::SyntheticStyle style, int64_t frames, double tempo,
                                   double heading) {
  transmomo::SyntheticOptions o;
  o.style = style;
  o.frames = frames;
  o.fps = kFps;
  o.tempo = tempo;
  o.heading = heading;
  return o;
}

// A figure of `body` moving as `motion`, filmed from offset_x metres beside the camera axis, as
// a clip of `layout` (`joints` points, those beyond our 15 missing).
transmomo::formats::KeypointClip Film(const transmomo::BodyShape& body,
                                      const transmomo::SyntheticOptions& motion,
                                      transmomo::formats::KeypointLayout layout, double offset_x,
                                      unsigned seed) {
  const int joints = transmomo::formats::JointCount(layout);
  transmomo::formats::KeypointClip clip;
  clip.layout = layout;
  clip.width = kWidth, clip.height = kHeight, clip.fps = kFps;
  clip.frames = motion.frames;
  clip.data =
      Project(transmomo::SynthesizeMotion(body, motion), motion.frames, joints, offset_x, 0, seed);
  return clip;
}

bool Write(const transmomo::formats::KeypointClip& clip, const std::string& path) {
  auto s =
      transmomo::client::WriteTextFile(path, transmomo::formats::TransmomoJson(clip).dump() + "\n");
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.ToString().c_str());
    return false;
  }
  std::printf("wrote %s (%lld frames, %s)\n", path.c_str(), static_cast<long long>(clip.frames),
              transmomo::formats::LayoutName(clip.layout));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  transmomo::SetProgramUsage(
      "transmomo-make-examples [--out_dir DIR]: writes the synthetic example clips walker.json "
      "and dancer.json into DIR.");
  absl::ParseCommandLine(argc, argv);
  const std::string dir = absl::GetFlag(FLAGS_out_dir);

  const transmomo::BodyShape tall{{0.26, 0.19, 0.32, 0.29, 0.52, 0.11, 0.49, 0.47}};
  const transmomo::BodyShape stocky{{0.21, 0.22, 0.26, 0.24, 0.44, 0.14, 0.39, 0.37}};
  const transmomo::formats::KeypointClip walker =
      Film(tall,
           // walking to the right, slightly towards the camera
           Motion(transmomo::SyntheticStyle::kWalk, 96, /*tempo=*/0.9, /*heading=*/1.25),
           transmomo::formats::KeypointLayout::kTransmomo15, /*offset_x=*/-1.7, /*seed=*/7);
  transmomo::formats::KeypointClip dancer =
      Film(stocky, Motion(transmomo::SyntheticStyle::kDance, 120, /*tempo=*/0.75, /*heading=*/0.35),
           transmomo::formats::KeypointLayout::kBody25, /*offset_x=*/0.2, /*seed=*/11);
  for (int64_t f = 40; f < 44; ++f) {  // a detector missing the left wrist for 4 frames
    float* q = &dancer.data[(f * 25 + 7) * 3];
    q[0] = q[1] = q[2] = 0.f;
  }
  const bool ok = Write(walker, dir + "/walker.json") && Write(dancer, dir + "/dancer.json");
  return ok ? 0 : 1;
}
