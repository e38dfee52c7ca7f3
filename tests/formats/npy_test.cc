// formats/npy_reader.h and npy_writer.h: header versions, dtypes, C and Fortran order, the
// three accepted shapes, missing points, errors, and the [15, 2, T] round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "formats/file_io.h"
#include "formats/npy_reader.h"
#include "formats/npy_writer.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

// An .npy file written here independently of npy_writer: any version, dtype, order.
std::string NpyBytes(int major, const std::string& descr, bool fortran, const std::string& shape,
                     const std::vector<double>& file_order_values) {
  std::string header = "{'descr': '" + descr +
                       "', 'fortran_order': " + (fortran ? "True" : "False") +
                       ", 'shape': " + shape + ", }";
  const size_t fixed = major == 1 ? 10 : 12;
  while ((fixed + header.size() + 1) % 16 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  const size_t n = header.size();
  for (size_t b = 0; b < (major == 1 ? 2u : 4u); ++b)
    out += static_cast<char>((n >> (8 * b)) & 0xff);
  out += header;
  for (double v : file_order_values) {
    if (descr == "<f8") {
      char bytes[8];
      std::memcpy(bytes, &v, 8);  // the test machine is little-endian (x86-64, arm64)
      out.append(bytes, 8);
    } else {
      const float f = static_cast<float>(v);
      char bytes[4];
      std::memcpy(bytes, &f, 4);
      out.append(bytes, 4);
    }
  }
  return out;
}

// Value of element (j, d, t) of a [15, 2, T] test array.
double RefValue(int j, int d, int t) { return 100.0 + 10.0 * j + (d == 1 ? 500.0 : 0.0) + t; }

TEST(NpyTest, ReferenceLayoutInEveryVersionDtypeAndOrder) {
  const int frames = 4;
  for (int major : {1, 2}) {
    for (const char* descr : {"<f4", "<f8"}) {
      for (bool fortran : {false, true}) {
        SCOPED_TRACE(::testing::Message() << major << " " << descr << " " << fortran);
        std::vector<double> values;
        if (fortran) {  // first index fastest
          for (int t = 0; t < frames; ++t)
            for (int d = 0; d < 2; ++d)
              for (int j = 0; j < 15; ++j) values.push_back(RefValue(j, d, t));
        } else {
          for (int j = 0; j < 15; ++j)
            for (int d = 0; d < 2; ++d)
              for (int t = 0; t < frames; ++t) values.push_back(RefValue(j, d, t));
        }
        const std::string bytes = NpyBytes(major, descr, fortran, "(15, 2, 4)", values);
        absl::StatusOr<KeypointClip> clip = ParseNpyClip(bytes, "a.npy", {});
        ASSERT_TRUE(clip.ok()) << clip.status();
        EXPECT_EQ(clip->layout, KeypointLayout::kTransmomo15);
        ASSERT_EQ(clip->frames, frames);
        for (int t = 0; t < frames; ++t) {
          for (int j = 0; j < 15; ++j) {
            const float* p = &clip->data[(t * 15 + j) * 3];
            EXPECT_FLOAT_EQ(p[0], RefValue(j, 0, t));
            EXPECT_FLOAT_EQ(p[1], RefValue(j, 1, t));
            EXPECT_FLOAT_EQ(p[2], 1.f);
          }
        }
        EXPECT_EQ(clip->fps, 30);
        EXPECT_EQ(clip->width, 720);  // y reaches 743: portrait 720x1280
        EXPECT_EQ(clip->height, 1280);
      }
    }
  }
}

TEST(NpyTest, FramesFirstShapesAndMissingPoints) {
  std::vector<double> xy, xyc;
  for (int t = 0; t < 3; ++t) {
    for (int j = 0; j < 15; ++j) {
      double x = 10.0 * j + t, y = 20.0 * j;
      if (t == 1 && j == 4) x = y = 0;         // missing: (0, 0)
      if (t == 2 && j == 6) x = std::nan("");  // missing: NaN
      xy.insert(xy.end(), {x, y});
      xyc.insert(xyc.end(), {x, y, 0.5});
    }
  }
  ReadOptions o;
  o.width = 320, o.height = 240, o.fps = 12;
  for (bool with_confidence : {false, true}) {
    SCOPED_TRACE(with_confidence);
    const std::string bytes = with_confidence ? NpyBytes(1, "<f8", false, "(3, 15, 3)", xyc)
                                              : NpyBytes(1, "<f4", false, "(3, 15, 2)", xy);
    absl::StatusOr<KeypointClip> clip = ParseNpyClip(bytes, "b.npy", o);
    ASSERT_TRUE(clip.ok()) << clip.status();
    ASSERT_EQ(clip->frames, 3);
    EXPECT_EQ(clip->width, 320);
    EXPECT_EQ(clip->fps, 12);
    const float* p = &clip->data[(2 * 15 + 5) * 3];
    EXPECT_FLOAT_EQ(p[0], 52.f);
    EXPECT_FLOAT_EQ(p[1], 100.f);
    EXPECT_FLOAT_EQ(p[2], with_confidence ? 0.5f : 1.f);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(clip->data[(1 * 15 + 4) * 3 + i], 0.f);
      EXPECT_EQ(clip->data[(2 * 15 + 6) * 3 + i], 0.f);
    }
  }
}

TEST(NpyTest, Errors) {
  const std::vector<double> v(15 * 2 * 2, 1.0);
  auto message = [](const std::string& bytes) {
    absl::StatusOr<KeypointClip> clip = ParseNpyClip(bytes, "c.npy", {});
    EXPECT_FALSE(clip.ok());
    return clip.ok() ? std::string() : std::string(clip.status().message());
  };
  EXPECT_NE(message(NpyBytes(1, "<i4", false, "(15, 2, 2)", {})).find("dtype '<i4'"),
            std::string::npos);
  EXPECT_NE(message(NpyBytes(1, ">f4", false, "(15, 2, 2)", {})).find("'>f4'"), std::string::npos);
  EXPECT_NE(message(NpyBytes(1, "<f4", false, "(15, 3, 2)", std::vector<double>(90, 1)))
                .find("is not [15, 2, T], [T, 15, 2] or [T, 15, 3]"),
            std::string::npos);
  EXPECT_NE(message(NpyBytes(1, "<f4", false, "(30, 2)", std::vector<double>(60, 1)))
                .find("shape [30, 2]"),
            std::string::npos);
  std::string truncated = NpyBytes(1, "<f4", false, "(15, 2, 2)", v);
  truncated.resize(truncated.size() - 3);
  EXPECT_NE(message(truncated).find("truncated"), std::string::npos);
  EXPECT_NE(message("PK\x03\x04 a zip file").find("not a NumPy .npy file"), std::string::npos);
  EXPECT_NE(message(NpyBytes(1, "<f4", false, "(15, 2, 0)", {})).find("no frames"),
            std::string::npos);
  ReadOptions coco;
  coco.layout = KeypointLayout::kCoco17;
  EXPECT_FALSE(ParseNpyClip(NpyBytes(1, "<f4", false, "(15, 2, 2)", v), "c.npy", coco).ok());
  EXPECT_EQ(ReadNpy("/nonexistent/x.npy", {}).status().code(), absl::StatusCode::kNotFound);
}

TEST(NpyTest, EncoderWritesAValidHeader) {
  const std::string bytes = EncodeNpyFloat32({2, 3}, {1, 2, 3, 4, 5, 6});
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const size_t header = static_cast<unsigned char>(bytes[8]) |
                        static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8;
  EXPECT_EQ((10 + header) % 64, 0u);
  EXPECT_EQ(bytes[10 + header - 1], '\n');
  EXPECT_NE(bytes.find("'shape': (2, 3)"), std::string::npos);
  EXPECT_EQ(bytes.size(), 10 + header + 6 * 4);
  absl::StatusOr<NpyArray> a = ParseNpyArray(bytes, "mem");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(a->values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
}

TEST(NpyTest, WriteNpyRoundTrips) {
  KeypointClip clip;
  clip.layout = KeypointLayout::kBody25;  // converted to our 15 joints on the way out
  clip.width = 1920, clip.height = 1080, clip.fps = 50, clip.frames = 5;
  for (int t = 0; t < 5; ++t) {
    for (int j = 0; j < 25; ++j) clip.data.insert(clip.data.end(), {5.5f * j + t, 7.25f * j, 0.9f});
  }
  clip.data[(2 * 25 + 3) * 3 + 2] = 0.f;  // frame 2, right elbow missing
  const std::string path = (testing::MakeTempDir() / "clip.npy").string();
  ASSERT_TRUE(WriteNpy(clip, path).ok());
  absl::StatusOr<NpyArray> raw = ParseNpyArray(*ReadFileBytes(path), path);
  ASSERT_TRUE(raw.ok()) << raw.status();
  EXPECT_EQ(raw->shape, (std::vector<int64_t>{15, 2, 5}));
  EXPECT_FLOAT_EQ(raw->values[(4 * 2 + 0) * 5 + 3], 5.5f * 4 + 3);  // [4, 0, 3]: x of RWrist
  EXPECT_FLOAT_EQ(raw->values[(4 * 2 + 1) * 5 + 3], 7.25f * 4);

  ReadOptions o;
  o.width = 1920, o.height = 1080, o.fps = 50;
  absl::StatusOr<KeypointClip> back = ReadNpy(path, o);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->frames, 5);
  const std::vector<float> expected = ToTransmomo15(clip.layout, clip.frames, clip.data.data());
  for (int i = 0; i < 5 * 45; ++i) {
    if (i % 3 == 2) {
      EXPECT_EQ(back->data[i], expected[i] > 0 ? 1.f : 0.f) << i;  // confidence is not stored
    } else {
      EXPECT_FLOAT_EQ(back->data[i], expected[i]) << i;
    }
  }
  EXPECT_EQ(back->data[(2 * 15 + 3) * 3 + 2], 0.f);
}

}  // namespace
}  // namespace transmomo::formats
