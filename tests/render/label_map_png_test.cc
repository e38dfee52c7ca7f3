// The fast label-map drawing and PNG encoder (render/label_map.h, render/png.h) against their
// definitions: EDN's drawing done literally (fill a copy of the whole canvas, cv::addWeighted
// the whole canvas) and the class-index map drawn straight with OpenCV, pixel for pixel over
// random poses and sizes; the blend formula against cv::addWeighted for every input; and the
// run-length PNG encoder's output decoded by libpng (OpenCV) and its checksums recomputed;
// StreamPngFrames' order, bound and stopping.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "model/skeleton.h"
#include "render/label_map.h"
#include "render/png.h"
#include "render/png_stream.h"

namespace transmomo::render {
namespace {

// ---- The definitions, drawn the slow, literal way ------------------------------------------

bool Drawable(float x, float y) {
  return std::isfinite(x) && std::isfinite(y) && std::abs(x) < 1e6f && std::abs(y) < 1e6f;
}

std::vector<cv::Point> ReferencePolygon(float ax, float ay, float bx, float by) {
  const double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
  const double length = std::hypot(ax - bx, ay - by);
  const double angle = std::atan2(ay - by, ax - bx) * 180.0 / M_PI;
  std::vector<cv::Point> poly;
  cv::ellipse2Poly(cv::Point(static_cast<int>(mx), static_cast<int>(my)),
                   cv::Size(static_cast<int>(length / 2), kStickHalfWidth), static_cast<int>(angle),
                   0, 360, 1, poly);
  return poly;
}

// EDN's renderpose25 on our 15 joints: discs, then per limb a filled copy of the whole canvas
// blended over it with cv::addWeighted(canvas, 0.4, copy, 0.6, 0).
cv::Mat ReferenceEdn(const float* pose, const Canvas& c) {
  cv::Mat img(c.height, c.width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::array<float, 30> p;
  for (int j = 0; j < kPoseJoints; ++j) {
    p[2 * j] = pose[2 * j] * c.scale_x, p[2 * j + 1] = pose[2 * j + 1] * c.scale_y;
  }
  for (int j = 0; j < kPoseJoints; ++j) {
    if (!Drawable(p[2 * j], p[2 * j + 1])) continue;
    const cv::Vec3b& col = kEdnJointColours[j];
    cv::circle(img, cv::Point(static_cast<int>(p[2 * j]), static_cast<int>(p[2 * j + 1])),
               kJointRadius, cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
  }
  for (const auto& [a, b] : kEdnLimbs) {
    if (!Drawable(p[2 * a], p[2 * a + 1]) || !Drawable(p[2 * b], p[2 * b + 1])) continue;
    cv::Mat copy = img.clone();
    const cv::Vec3b& col = kEdnJointColours[a];
    cv::fillConvexPoly(copy, ReferencePolygon(p[2 * a], p[2 * a + 1], p[2 * b], p[2 * b + 1]),
                       cv::Scalar(col[0], col[1], col[2]));
    cv::addWeighted(img, 1.0 - kLimbAlpha, copy, kLimbAlpha, 0.0, img);
  }
  return img;
}

cv::Mat ReferenceClassIndex(const float* pose, const Canvas& c) {
  cv::Mat img(c.height, c.width, CV_8UC1, cv::Scalar(0));
  for (int l = 0; l < kNumLimbs; ++l) {
    const int a = kLimbs[l].parent, b = kLimbs[l].child;
    const float ax = pose[2 * a] * c.scale_x, ay = pose[2 * a + 1] * c.scale_y;
    const float bx = pose[2 * b] * c.scale_x, by = pose[2 * b + 1] * c.scale_y;
    if (!Drawable(ax, ay) || !Drawable(bx, by)) continue;
    cv::fillConvexPoly(img, ReferencePolygon(ax, ay, bx, by), cv::Scalar(l + 1));
  }
  return img;
}

int DifferentPixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return -1;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1));
}

// Random poses in a frame_w x frame_h frame: mostly inside, some joints outside the frame,
// missing (NaN) or absurdly far away, some limbs degenerate (both ends on one point).
std::vector<std::array<float, 30>> RandomPoses(int n, int frame_w, int frame_h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(-0.2f * frame_w, 1.2f * frame_w);
  std::uniform_real_distribution<float> uy(-0.2f * frame_h, 1.2f * frame_h);
  std::uniform_int_distribution<int> dice(0, 39);
  std::vector<std::array<float, 30>> poses(n);
  for (auto& p : poses) {
    for (int j = 0; j < kPoseJoints; ++j) {
      p[2 * j] = ux(rng), p[2 * j + 1] = uy(rng);
      const int d = dice(rng);
      if (d == 0) p[2 * j] = std::nanf("");
      if (d == 1) p[2 * j + 1] = 3e6f;
      if (d == 2 && j > 0) p[2 * j] = p[2 * j - 2], p[2 * j + 1] = p[2 * j - 1];
    }
  }
  return poses;
}

// ---- Drawing -------------------------------------------------------------------------------

TEST(LabelMapBlendTest, IntegerBlendIsAddWeightedForEveryValue) {
  // Every (canvas v, colour c) pair, at a width with SIMD lanes and at width 1 (scalar code).
  cv::Mat v(256, 256, CV_8UC3), c(256, 256, CV_8UC3);
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      v.at<cv::Vec3b>(y, x) = cv::Vec3b(y, x, 255 - y);
      c.at<cv::Vec3b>(y, x) = cv::Vec3b(x, y, 255 - x);
    }
  }
  for (const cv::Size shape : {cv::Size(256, 256), cv::Size(1, 256 * 256)}) {
    const cv::Mat vs = v.reshape(3, shape.height), cs = c.reshape(3, shape.height);
    cv::Mat blended, same;
    cv::addWeighted(vs, 1.0 - kLimbAlpha, cs, kLimbAlpha, 0.0, blended);
    cv::addWeighted(vs, 1.0 - kLimbAlpha, vs, kLimbAlpha, 0.0, same);
    int wrong = 0;
    for (int i = 0; i < 256 * 256 * 3; ++i) {
      const int old = vs.data[i], col = cs.data[i];
      wrong += blended.data[i] != (4 * old + 6 * col + 5) / 10;
      wrong += same.data[i] != old;  // outside the polygon a pixel stays as it was
    }
    EXPECT_EQ(wrong, 0) << "width " << shape.width;
  }
}

// A label map format: its two drawing calls (render/label_map.h) and the literal drawing they
// must equal.
struct LabelMapFormat {
  cv::Mat (*render)(const float* pose, const Canvas& canvas);
  void (*render_into)(const float* pose, const Canvas& canvas, cv::Mat* image);
  cv::Mat (*reference)(const float* pose, const Canvas& canvas);
};

// Every pose of RandomPoses(40, 640, 480, seed), drawn at w x h both into a new image and into
// *reused, is the literal drawing, pixel for pixel.
void ExpectLiteralDrawings(const LabelMapFormat& format, int w, int h, int seed, cv::Mat* reused) {
  const Canvas canvas = CanvasFor(640, 480, w, h);
  int frame = 0;
  for (const auto& pose : RandomPoses(40, 640, 480, seed)) {
    const cv::Mat expected = format.reference(pose.data(), canvas);
    EXPECT_EQ(DifferentPixels(format.render(pose.data(), canvas), expected), 0)
        << w << "x" << h << " pose " << frame;
    format.render_into(pose.data(), canvas, reused);
    EXPECT_EQ(DifferentPixels(*reused, expected), 0) << w << "x" << h << " pose " << frame;
    ++frame;
  }
}

TEST(LabelMapEquivalenceTest, EdnIsTheLiteralDrawing) {
  for (const auto& [w, h] : {std::pair{512, 512}, std::pair{1024, 512}, std::pair{64, 96},
                             std::pair{37, 211}, std::pair{16, 16}}) {
    cv::Mat reused;  // drawn into again and again, across the poses
    ExpectLiteralDrawings({RenderEdnLabelMap, RenderEdnLabelMap, ReferenceEdn}, w, h, 7 + w,
                          &reused);
  }
}

TEST(LabelMapEquivalenceTest, ClassIndexIsTheLiteralDrawing) {
  cv::Mat reused;  // drawn into again and again, across sizes
  for (const auto& [w, h] : {std::pair{512, 512}, std::pair{1024, 512}, std::pair{37, 211}}) {
    ExpectLiteralDrawings({RenderClassIndexMap, RenderClassIndexMap, ReferenceClassIndex}, w, h,
                          11 + w, &reused);
  }
}

TEST(LabelMapEquivalenceTest, ReusedImageIsRedrawnFromBlank) {
  // A buffer holding another frame (or garbage) must not show through.
  std::array<float, 30> pose;
  pose.fill(std::nanf(""));
  pose[0] = 50, pose[1] = 50;
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(1, 2, 3));
  RenderEdnLabelMap(pose.data(), CanvasFor(100, 100, 100, 100), &img);
  EXPECT_EQ(img.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));
  cv::Mat cls(100, 100, CV_8UC1, cv::Scalar(9));
  RenderClassIndexMap(pose.data(), CanvasFor(100, 100, 100, 100), &cls);
  EXPECT_EQ(cv::countNonZero(cls), 0);
}

// ---- PNG ------------------------------------------------------------------------------------

uint32_t ReadBigEndian32(const std::string& s, size_t at) {
  return static_cast<uint32_t>(static_cast<uint8_t>(s[at])) << 24 |
         static_cast<uint32_t>(static_cast<uint8_t>(s[at + 1])) << 16 |
         static_cast<uint32_t>(static_cast<uint8_t>(s[at + 2])) << 8 |
         static_cast<uint32_t>(static_cast<uint8_t>(s[at + 3]));
}

// Bitwise CRC-32 (PNG's), independent of the encoder's table.
uint32_t SlowCrc32(const std::string& s, size_t at, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = at; i < at + n; ++i) {
    c ^= static_cast<uint8_t>(s[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1)));
  }
  return ~c;
}

// Adler-32 of the image's rows as the encoder stores them: filter byte 0, then RGB or grey.
uint32_t SlowAdler32(const cv::Mat& img) {
  uint32_t a = 1, b = 0;
  const auto add = [&](uint8_t v) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  };
  for (int y = 0; y < img.rows; ++y) {
    add(0);
    const uint8_t* r = img.ptr<uint8_t>(y);
    for (int x = 0; x < img.cols; ++x) {
      if (img.channels() == 3) {
        add(r[3 * x + 2]), add(r[3 * x + 1]), add(r[3 * x]);
      } else {
        add(r[x]);
      }
    }
  }
  return b << 16 | a;
}

// Encodes with the run-length encoder, checks every chunk's CRC, the zlib header and Adler-32,
// and that libpng decodes it to `img` exactly.
void CheckRoundTrip(const cv::Mat& img, const std::string& what) {
  SCOPED_TRACE(what);
  auto png = EncodePng(img);
  ASSERT_TRUE(png.ok()) << png.status();
  ASSERT_GT(png->size(), 8u + 25 + 12 + 12);
  ASSERT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  size_t at = 8;
  std::vector<std::string> types;
  while (at + 12 <= png->size()) {
    const uint32_t n = ReadBigEndian32(*png, at);
    ASSERT_LE(at + 12 + n, png->size());
    const std::string type = png->substr(at + 4, 4);
    types.push_back(type);
    EXPECT_EQ(ReadBigEndian32(*png, at + 8 + n), SlowCrc32(*png, at + 4, n + 4)) << type;
    if (type == "IDAT") {
      ASSERT_GE(n, 6u);
      EXPECT_EQ(
          ((static_cast<uint8_t>((*png)[at + 8]) << 8) | static_cast<uint8_t>((*png)[at + 9])) % 31,
          0);
      EXPECT_EQ(ReadBigEndian32(*png, at + 8 + n - 4), SlowAdler32(img));
    }
    at += 12 + n;
  }
  EXPECT_EQ(at, png->size());
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  const cv::Mat decoded =
      cv::imdecode(std::vector<uchar>(png->begin(), png->end()), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(decoded.empty()) << "libpng rejected the PNG";
  EXPECT_EQ(DifferentPixels(decoded, img), 0);
}

TEST(RunLengthPngTest, LabelMapsRoundTrip) {
  int frame = 0;
  for (const auto& pose : RandomPoses(12, 640, 480, 3)) {
    for (const auto& [w, h] : {std::pair{512, 512}, std::pair{1024, 512}, std::pair{17, 16}}) {
      const Canvas canvas = CanvasFor(640, 480, w, h);
      const std::string name =
          std::to_string(w) + "x" + std::to_string(h) + " pose " + std::to_string(frame);
      CheckRoundTrip(RenderEdnLabelMap(pose.data(), canvas), "edn " + name);
      CheckRoundTrip(RenderClassIndexMap(pose.data(), canvas), "class " + name);
    }
    ++frame;
  }
}

TEST(RunLengthPngTest, AnyImageRoundTrips) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255), few(0, 3);
  // Noise (all literals, many Huffman blocks), few-colour noise (short runs of 1-2 pixels),
  // long runs (matches over 258 bytes, repeated rows), odd shapes, 1 and 3 channels.
  for (const int type : {CV_8UC1, CV_8UC3}) {
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(1, 300), cv::Size(300, 1),
                                cv::Size(257, 3), cv::Size(512, 512), cv::Size(87, 1031)}) {
      cv::Mat noise(size, type), stripes(size, type), flat(size, type, cv::Scalar::all(7));
      for (size_t i = 0; i < noise.total() * noise.channels(); ++i) noise.data[i] = byte(rng);
      for (size_t i = 0; i < stripes.total() * stripes.channels(); ++i) {
        stripes.data[i] = static_cast<uint8_t>(60 * few(rng));
      }
      // Rows of runs whose lengths vary row to row, with every few rows repeated.
      cv::Mat runs(size, type);
      for (int y = 0; y < size.height; ++y) {
        if (y % 4 == 3) {
          runs.row(y - 1).copyTo(runs.row(y));
          continue;
        }
        for (int x = 0; x < size.width;) {
          const int len = 1 + byte(rng) * (1 + few(rng) * 3), v = 80 * few(rng);
          for (int k = 0; k < len && x < size.width; ++k, ++x) {
            for (int ch = 0; ch < runs.channels(); ++ch) {
              runs.ptr<uint8_t>(y)[x * runs.channels() + ch] = static_cast<uint8_t>(v + ch);
            }
          }
        }
      }
      const std::string name = std::to_string(size.width) + "x" + std::to_string(size.height) +
                               (type == CV_8UC3 ? " rgb" : " grey");
      CheckRoundTrip(noise, "noise " + name);
      CheckRoundTrip(stripes, "stripes " + name);
      CheckRoundTrip(flat, "flat " + name);
      CheckRoundTrip(runs, "runs " + name);
    }
  }
}

TEST(RunLengthPngTest, RowsAtAndPastTheDeflateWindow) {
  // A row plus its filter byte of exactly 32768 bytes is matched at the longest distance
  // deflate allows; one byte more and rows are not matched (runs still are).
  for (const int width : {32767, 32768, 11000}) {
    const int type = width == 11000 ? CV_8UC3 : CV_8UC1;
    cv::Mat img(4, width, type, cv::Scalar::all(200));
    img(cv::Rect(width / 3, 1, 5, 2)).setTo(cv::Scalar::all(9));
    CheckRoundTrip(img, "width " + std::to_string(width));
  }
}

TEST(RunLengthPngTest, NonContinuousImage) {
  cv::Mat big(64, 64, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::circle(big, cv::Point(30, 30), 12, cv::Scalar(0, 85, 255), cv::FILLED);
  const cv::Mat roi = big(cv::Rect(5, 7, 41, 50));
  ASSERT_FALSE(roi.isContinuous());
  CheckRoundTrip(roi, "roi");
}

TEST(RunLengthPngTest, SmallerThanOpenCvLevelOne) {
  // The standing figure of the golden tests at 512 x 512.
  const std::array<float, 30> pose = {100, 40,  100, 80,  75,  82,  60,  125, 50,  165,
                                      125, 82,  140, 125, 150, 165, 100, 170, 88,  170,
                                      86,  225, 85,  280, 112, 170, 114, 225, 115, 280};
  const Canvas canvas = CanvasFor(200, 300, 512, 512);
  for (const cv::Mat& img :
       {RenderEdnLabelMap(pose.data(), canvas), RenderClassIndexMap(pose.data(), canvas)}) {
    auto fast = EncodePng(img);
    auto zlib1 = EncodePng(img, 1);
    ASSERT_TRUE(fast.ok() && zlib1.ok());
    EXPECT_LE(fast->size(), zlib1->size()) << img.channels() << " channels";
    EXPECT_LT(fast->size(), img.total() * img.channels() / 20);  // flat maps compress well
  }
}

TEST(RunLengthPngTest, ReusesTheOutputAndKeepsOtherPaths) {
  cv::Mat img(40, 30, CV_8UC3, cv::Scalar(255, 255, 255));
  std::string png = "stale bytes that must go";
  ASSERT_TRUE(EncodePngTo(img, &png).ok());
  auto again = EncodePng(img);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(png, *again);
  // zlib levels and other depths still go through OpenCV; bad levels are refused.
  auto level6 = EncodePng(img, 6);
  ASSERT_TRUE(level6.ok());
  auto decoded = DecodePng(*level6);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(DifferentPixels(*decoded, img), 0);
  cv::Mat rgba(8, 8, CV_8UC4, cv::Scalar(1, 2, 3, 4));
  auto rgba_png = EncodePng(rgba);
  ASSERT_TRUE(rgba_png.ok());
  EXPECT_EQ(DecodePng(*rgba_png)->channels(), 4);
  EXPECT_FALSE(EncodePng(img, 12).ok());
  EXPECT_FALSE(EncodePng(cv::Mat()).ok());
}

// ---- StreamPngFrames ----------------------------------------------------------------------

TEST(PngStreamTest, WritesEveryFrameInOrderAsTheSerialEncoder) {
  const auto poses = RandomPoses(37, 640, 480, 21);
  const Canvas canvas = CanvasFor(640, 480, 96, 64);
  const auto draw = [&](int64_t t, cv::Mat* image) {
    RenderEdnLabelMap(poses[t].data(), canvas, image);
  };
  for (const int threads : {1, 2, 3}) {
    for (const int window : {1, 2, 8}) {
      std::vector<int64_t> order;
      int wrong = 0;
      auto s = StreamPngFrames(static_cast<int64_t>(poses.size()), {threads, window}, draw,
                               [&](int64_t t, std::string* png) {
                                 order.push_back(t);
                                 auto serial =
                                     EncodePng(RenderEdnLabelMap(poses[t].data(), canvas));
                                 wrong += !serial.ok() || *serial != *png;
                                 png->clear();  // as a writer that swaps the bytes out
                                 return absl::OkStatus();
                               });
      ASSERT_TRUE(s.ok()) << s;
      std::vector<int64_t> expected(poses.size());
      for (size_t t = 0; t < expected.size(); ++t) expected[t] = static_cast<int64_t>(t);
      EXPECT_EQ(order, expected) << threads << " threads, window " << window;
      EXPECT_EQ(wrong, 0) << threads << " threads, window " << window;
    }
  }
}

TEST(PngStreamTest, EncodesAtMostAWindowAheadOfTheWriter) {
  constexpr int kWindow = 4;
  std::atomic<int64_t> written{0}, most_ahead{0};
  auto s = StreamPngFrames(
      200, {3, kWindow},
      [&](int64_t t, cv::Mat* image) {
        int64_t ahead = t - written.load(), seen = most_ahead.load();
        while (ahead > seen && !most_ahead.compare_exchange_weak(seen, ahead)) {
        }
        image->create(8, 8, CV_8UC1);
        image->setTo(static_cast<int>(t % 256));
      },
      [&](int64_t t, std::string* png) {
        written = t + 1;
        return absl::OkStatus();
      });
  ASSERT_TRUE(s.ok()) << s;
  // Frame t is drawn only after frame t - window was written: t - written < window.
  EXPECT_LT(most_ahead.load(), kWindow);
  EXPECT_EQ(written.load(), 200);
}

TEST(PngStreamTest, WriterErrorStopsTheStream) {
  for (const int threads : {1, 2}) {
    std::atomic<int64_t> drawn{0};
    int64_t writes = 0;
    auto s = StreamPngFrames(
        1000, {threads, 4},
        [&](int64_t t, cv::Mat* image) {
          ++drawn;
          *image = cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
        },
        [&](int64_t t, std::string* png) {
          ++writes;
          return t == 5 ? absl::CancelledError("client went away") : absl::OkStatus();
        });
    EXPECT_TRUE(absl::IsCancelled(s)) << s;
    EXPECT_EQ(writes, 6);
    EXPECT_LE(drawn.load(), 6 + 4 + threads) << threads << " threads";
  }
}

TEST(PngStreamTest, EncoderErrorIsReturnedAndNothingIsDrawnForNoFrames) {
  int writes = 0;
  auto s = StreamPngFrames(
      10, {2, 4}, [](int64_t t, cv::Mat* image) { *image = cv::Mat(); },  // empty: not encodable
      [&](int64_t, std::string*) {
        ++writes;
        return absl::OkStatus();
      });
  EXPECT_TRUE(absl::IsInvalidArgument(s)) << s;
  EXPECT_EQ(writes, 0);
  bool called = false;
  EXPECT_TRUE(StreamPngFrames(
                  0, {}, [&](int64_t, cv::Mat*) { called = true; },
                  [&](int64_t, std::string*) {
                    called = true;
                    return absl::OkStatus();
                  })
                  .ok());
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace transmomo::render
