// Label maps of RenderView (render/label_map.h, render/png.h, render/png_stream.h):
//   BM_DrawLabelMap/<format>/<width>/<height>: drawing only (format 0 = EDN, 1 = class index);
//   BM_EncodePng/<format>/<width>/<height>:    PNG encoding only, of frames drawn beforehand;
//   BM_RenderFrame/<format>/<width>/<height>/<level>: both, what RenderView does per frame,
//                                              with our encoder (level -1) or zlib level 1;
//                                              format 2 is an OpenPose-style frame
//                                              (render/openpose_drawing.h) of a whole-body
//                                              pose: body 18, both hands, 68-point face;
//   BM_RenderFrameLibpng/...:                  BM_RenderFrame with libpng + zlib set for label
//   maps; BM_RenderFrameReused/...:                  both into an image and a PNG string reused
//                                              from frame to frame;
//   BM_StreamPngFrames/.../<threads>:          256 frames through render::StreamPngFrames on
//                                              1 or 2 worker threads (frames/s to one caller).
// All but BM_StreamPngFrames run on one thread. items_per_second is frames/s; png_bytes is the
// mean PNG size. The poses are 64 frames of the synthetic dance in a 1280 x 720 frame, cycled,
// as a RenderView of a clip (format 2: the same dance as whole-body OpenPose poses).
#include <benchmark/benchmark.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"
#include "render/label_map.h"
#include "render/openpose_drawing.h"
#include "render/png.h"
#include "render/png_stream.h"

namespace transmomo::render {
namespace {

constexpr int kFrameW = 1280, kFrameH = 720, kPoses = 64;

// [kPoses, 15, 2] pixels of a kFrameW x kFrameH frame.
const std::vector<float>& DancePoses() {
  static const std::vector<float>* poses = [] {
    SyntheticOptions o;
    o.style = SyntheticStyle::kDance;
    o.frames = kPoses;
    const std::vector<float> xyz = SynthesizeMotion(BodyShape{}, o);
    auto* out = new std::vector<float>(kPoses * kNumJoints * 2);
    for (int i = 0; i < kPoses * kNumJoints; ++i) {
      (*out)[2 * i] = xyz[3 * i] * 300 + 640;
      (*out)[2 * i + 1] = 600 - xyz[3 * i + 1] * 300;
    }
    return out;
  }();
  return *poses;
}

// The dance as whole-body OpenPose poses (frame pixels, confidence 0.9): our 15 joints mapped
// to COCO-18 (mid-hip dropped), eyes and ears set around the nose, each hand fanned out from its
// wrist along the forearm (5 fingers of 4 points, 12 px apart), 68 face points on an ellipse
// around the nose: every part drawn, as a DWPose clip with everything detected.
const std::vector<OpenPosePose>& OpenPoseDancePoses() {
  static const std::vector<OpenPosePose>* poses = [] {
    const std::vector<float>& dance = DancePoses();
    auto* out = new std::vector<OpenPosePose>(kPoses);
    // COCO-18 point -> our joint (BODY_25 order: 8 is the mid-hip, not in COCO-18).
    constexpr int kFromOurs[14] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14};
    for (int f = 0; f < kPoses; ++f) {
      const float* j = &dance[f * kNumJoints * 2];
      OpenPosePose& p = (*out)[f];
      const auto add = [](std::vector<float>* v, float x, float y) {
        v->insert(v->end(), {x, y, 0.9f});
      };
      for (int k = 0; k < 14; ++k) add(&p.body, j[2 * kFromOurs[k]], j[2 * kFromOurs[k] + 1]);
      const float nx = j[0], ny = j[1];
      add(&p.body, nx - 8, ny - 8);   // 14 right eye
      add(&p.body, nx + 8, ny - 8);   // 15 left eye
      add(&p.body, nx - 20, ny - 4);  // 16 right ear
      add(&p.body, nx + 20, ny - 4);  // 17 left ear
      for (const auto& [wrist, elbow, hand] :
           {std::make_tuple(7, 6, &p.hand_left), std::make_tuple(4, 3, &p.hand_right)}) {
        const float wx = j[2 * wrist], wy = j[2 * wrist + 1];
        const float along = std::atan2(wy - j[2 * elbow + 1], wx - j[2 * elbow]);
        add(hand, wx, wy);
        for (int finger = 0; finger < 5; ++finger) {
          const float a = along + 0.3f * static_cast<float>(finger - 2);
          for (int k = 1; k <= 4; ++k) {
            add(hand, wx + 12.f * k * std::cos(a), wy + 12.f * k * std::sin(a));
          }
        }
      }
      for (int k = 0; k < 68; ++k) {
        const float a = 6.2831853f * static_cast<float>(k) / 68;
        add(&p.face, nx + 18 * std::cos(a), ny + 4 + 24 * std::sin(a));
      }
    }
    return out;
  }();
  return *poses;
}

cv::Mat Draw(bool class_index, const float* pose, const Canvas& canvas) {
  return class_index ? RenderClassIndexMap(pose, canvas) : RenderEdnLabelMap(pose, canvas);
}

// The same into *image (its buffer reused).
void DrawInto(bool class_index, const float* pose, const Canvas& canvas, cv::Mat* image) {
  if (class_index) {
    RenderClassIndexMap(pose, canvas, image);
  } else {
    RenderEdnLabelMap(pose, canvas, image);
  }
}

void SetLabel(benchmark::State& state) {
  state.SetLabel(state.range(0) == 2 ? "openpose" : state.range(0) == 1 ? "class_index" : "edn");
}

// The counters of the PNG cases: frames/s, the mean PNG size over `frames` frames, the label.
void FinishPngCase(benchmark::State& state, int64_t bytes, int64_t frames) {
  state.SetItemsProcessed(state.iterations());
  state.counters["png_bytes"] = benchmark::Counter(
      static_cast<double>(bytes) / static_cast<double>(std::max<int64_t>(1, frames)));
  SetLabel(state);
}

// The loop of the PNG cases: make_png(i, &png) makes the PNG of the i-th frame into `png` (an
// error ends the case with its message); then FinishPngCase.
template <typename MakePng>
void RunPngCase(benchmark::State& state, MakePng make_png) {
  std::string png;
  int64_t i = 0, bytes = 0;
  for (auto _ : state) {
    if (const absl::Status s = make_png(i++, &png); !s.ok()) {
      state.SkipWithError(std::string(s.message()).c_str());
      break;
    }
    bytes += static_cast<int64_t>(png.size());
    benchmark::DoNotOptimize(png.data());
  }
  FinishPngCase(state, bytes, i);
}

// EncodePng of `image` into *png (a new string each time, as RenderView's frames are).
absl::Status EncodeNew(const cv::Mat& image, int level, std::string* png) {
  absl::StatusOr<std::string> encoded = EncodePng(image, level);
  if (!encoded.ok()) return encoded.status();
  *png = *std::move(encoded);
  return absl::OkStatus();
}

void BM_DrawLabelMap(benchmark::State& state) {
  const bool class_index = state.range(0) == 1;
  const Canvas canvas = CanvasFor(kFrameW, kFrameH, state.range(1), state.range(2));
  const std::vector<float>& poses = DancePoses();
  int64_t i = 0;
  for (auto _ : state) {
    cv::Mat m = Draw(class_index, &poses[(i++ % kPoses) * kNumJoints * 2], canvas);
    benchmark::DoNotOptimize(m.data);
  }
  state.SetItemsProcessed(state.iterations());
  SetLabel(state);
}

void BM_EncodePng(benchmark::State& state) {
  const bool class_index = state.range(0) == 1;
  const Canvas canvas = CanvasFor(kFrameW, kFrameH, state.range(1), state.range(2));
  const std::vector<float>& poses = DancePoses();
  std::vector<cv::Mat> frames;
  for (int p = 0; p < kPoses; ++p) {
    frames.push_back(Draw(class_index, &poses[p * kNumJoints * 2], canvas));
  }
  RunPngCase(state, [&](int64_t i, std::string* png) {
    return EncodeNew(frames[i % kPoses], kLabelMapPng, png);
  });
}

// libpng + zlib set for label maps (filter None on every row, zlib level 1, default strategy:
// the fastest of filter None / Up / Sub with Z_RLE or the default strategy at levels 1-6 on
// these frames), BGR rows written as RGB: the packaged alternative to our encoder, for
// BM_RenderFrameLibpng.
void WritePngBytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<char*>(data), n);
}
bool EncodeWithLibpng(const cv::Mat& image, std::string* out) {
  out->clear();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, WritePngBytes, nullptr);
  png_set_IHDR(png, info, image.cols, image.rows, 8,
               image.channels() == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_write_info(png, info);
  if (image.channels() == 3) png_set_bgr(png);
  for (int r = 0; r < image.rows; ++r) {
    png_write_row(png, const_cast<png_bytep>(image.ptr<uint8_t>(r)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// BM_RenderFrameLibpng/<format>/<width>/<height>: BM_RenderFrame with EncodeWithLibpng.
void BM_RenderFrameLibpng(benchmark::State& state) {
  const bool class_index = state.range(0) == 1;
  const Canvas canvas = CanvasFor(kFrameW, kFrameH, state.range(1), state.range(2));
  const std::vector<float>& poses = DancePoses();
  RunPngCase(state, [&](int64_t i, std::string* png) {
    return EncodeWithLibpng(Draw(class_index, &poses[(i % kPoses) * kNumJoints * 2], canvas), png)
               ? absl::OkStatus()
               : absl::InternalError("libpng failed");
  });
}

// BM_RenderFrame/<format>/<width>/<height>/<level>: level -1 is our label-map encoder
// (kLabelMapPng), 1 libpng + zlib at level 1 through OpenCV (the packaged alternative); format 0
// EDN, 1 class index, 2 OpenPose-style whole-body frame.
void BM_RenderFrame(benchmark::State& state) {
  const bool class_index = state.range(0) == 1;
  const Canvas canvas = CanvasFor(kFrameW, kFrameH, state.range(1), state.range(2));
  const int level = static_cast<int>(state.range(3));
  if (state.range(0) == 2) {
    const std::vector<OpenPosePose>& poses = OpenPoseDancePoses();
    RunPngCase(state, [&](int64_t i, std::string* png) {
      return EncodeNew(RenderOpenPoseFrame(poses[i % kPoses], canvas), level, png);
    });
    return;
  }
  const std::vector<float>& poses = DancePoses();
  RunPngCase(state, [&](int64_t i, std::string* png) {
    return EncodeNew(Draw(class_index, &poses[(i % kPoses) * kNumJoints * 2], canvas), level, png);
  });
}

// BM_RenderFrame with the image and PNG buffers reused from frame to frame (one per stream).
void BM_RenderFrameReused(benchmark::State& state) {
  const bool class_index = state.range(0) == 1;
  const Canvas canvas = CanvasFor(kFrameW, kFrameH, state.range(1), state.range(2));
  const std::vector<float>& poses = DancePoses();
  cv::Mat image;
  RunPngCase(state, [&](int64_t i, std::string* png) {
    DrawInto(class_index, &poses[(i % kPoses) * kNumJoints * 2], canvas, &image);
    return EncodePngTo(image, png);
  });
}

// BM_StreamPngFrames/<format>/<width>/<height>/<threads>: RenderView's loop as
// render::StreamPngFrames runs it, 256 frames per iteration to a writer that only takes the
// bytes; items_per_second is frames/s to one caller (wall clock, all threads), without gRPC.
void BM_StreamPngFrames(benchmark::State& state) {
  const bool class_index = state.range(0) == 1;
  const Canvas canvas = CanvasFor(kFrameW, kFrameH, state.range(1), state.range(2));
  const PngStreamOptions options{static_cast<int>(state.range(3)), 8};
  const std::vector<float>& poses = DancePoses();
  constexpr int64_t kFrames = 256;
  int64_t bytes = 0;
  for (auto _ : state) {
    auto s = StreamPngFrames(
        kFrames, options,
        [&](int64_t t, cv::Mat* image) {
          DrawInto(class_index, &poses[(t % kPoses) * kNumJoints * 2], canvas, image);
        },
        [&](int64_t, std::string* png) {
          bytes += static_cast<int64_t>(png->size());
          return absl::OkStatus();
        });
    if (!s.ok()) {
      state.SkipWithError(std::string(s.message()).c_str());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
  state.counters["png_bytes"] =
      benchmark::Counter(static_cast<double>(bytes) /
                         static_cast<double>(std::max<int64_t>(1, state.iterations() * kFrames)));
  SetLabel(state);
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int format : {0, 1}) {
    b->Args({format, 512, 512});
    b->Args({format, 1024, 512});
  }
  b->ArgNames({"format", "width", "height"})->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_DrawLabelMap)->Apply(Sizes);
BENCHMARK(BM_EncodePng)->Apply(Sizes);
BENCHMARK(BM_RenderFrame)
    ->ArgsProduct({{0, 1, 2}, {512, 1024}, {512}, {kLabelMapPng, 1}})
    ->ArgNames({"format", "width", "height", "level"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderFrameReused)->Apply(Sizes);
BENCHMARK(BM_RenderFrameLibpng)->Apply(Sizes);
BENCHMARK(BM_StreamPngFrames)
    ->ArgsProduct({{0, 1}, {512, 1024}, {512}, {1, 2}})
    ->ArgNames({"format", "width", "height", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace transmomo::render
