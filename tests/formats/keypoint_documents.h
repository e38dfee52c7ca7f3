// Keypoint files made at test time, one per format that formats/keypoint_file.h reads, as their
// bytes: standing figures (test_util.h's Figure) that move a little from frame to frame. Shared
// by the formats tests and the service's file-input tests (tests/server/file_input_test.cc).
#ifndef TRANSMOMO_TESTS_FORMATS_KEYPOINT_DOCUMENTS_H_
#define TRANSMOMO_TESTS_FORMATS_KEYPOINT_DOCUMENTS_H_

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/formats/test_util.h"

namespace transmomo::formats::testing {

inline nlohmann::json Triples(int points, float x0, float y0) {
  return nlohmann::json(Figure(points, x0, y0));
}

// Our "transmomo.keypoints/1" JSON: COCO-17 figures in a 640 x 480 frame at 25 fps.
inline std::string OurJsonDocument(int frames) {
  nlohmann::json all = nlohmann::json::array();
  for (int t = 0; t < frames; ++t) {
    const std::vector<float> f = Figure(17, 10 + 2 * t, 10);
    nlohmann::json points = nlohmann::json::array();
    for (size_t i = 0; i < f.size(); i += 3) points.push_back({f[i], f[i + 1], f[i + 2]});
    all.push_back(points);
  }
  return nlohmann::json{{"format", "transmomo.keypoints/1"},
                        {"layout", "coco17"},
                        {"width", 640},
                        {"height", 480},
                        {"fps", 25},
                        {"frames", all}}
      .dump();
}

// POSE_KEYPOINT (ComfyUI): COCO-18 bodies with a right hand and a 70-point face, pixels of a
// 720 x 960 canvas.
inline std::string PoseKeypointDocument(int frames) {
  nlohmann::json all = nlohmann::json::array();
  for (int t = 0; t < frames; ++t) {
    nlohmann::json person = {{"pose_keypoints_2d", Triples(18, 100 + t, 50)},
                             {"hand_right_keypoints_2d", Triples(21, 90 + t, 300)},
                             {"hand_left_keypoints_2d", nullptr},
                             {"face_keypoints_2d", Triples(70, 120 + t, 20)}};
    all.push_back({{"people", {person}}, {"canvas_width", 720}, {"canvas_height", 960}});
  }
  return all.dump();
}

// COCO keypoint results (17 points), or COCO-WholeBody's (133) when `whole_body`.
inline std::string CocoResultsDocument(int frames, bool whole_body = false) {
  nlohmann::json results = nlohmann::json::array();
  for (int t = 0; t < frames; ++t) {
    results.push_back({{"image_id", t},
                       {"category_id", 1},
                       {"keypoints", whole_body ? Triples(133, 2 + t, 2) : Triples(17, 30 + t, 20)},
                       {"score", 0.9}});
  }
  return results.dump();
}

// A MediaPipe Pose dump: 33 landmarks per frame, normalized to a 1000 x 500 frame at 60 fps.
inline std::string MediaPipeDocument(int frames) {
  nlohmann::json all = nlohmann::json::array();
  for (int t = 0; t < frames; ++t) {
    nlohmann::json pose = nlohmann::json::array();
    for (int k = 0; k < 33; ++k) {
      pose.push_back(
          {{"x", 0.01 * k + 0.2 + 0.01 * t}, {"y", 0.02 * k + 0.1}, {"visibility", 0.9}});
    }
    all.push_back(pose);
  }
  return nlohmann::json{{"width", 1000}, {"height", 500}, {"fps", 60}, {"frames", all}}.dump();
}

// One OpenPose frame file: a BODY_25 person with a left hand, the body from x0.
inline std::string OpenPoseFrameDocument(float x0) {
  nlohmann::json person = {{"pose_keypoints_2d", Triples(25, x0, 40)},
                           {"hand_left_keypoints_2d", Triples(21, x0 + 5, 300)}};
  return nlohmann::json{{"version", 1.3}, {"people", {person}}}.dump();
}

// A ustar archive of `files` (name, bytes) as tar(1) writes one; `pax_names` gives each name in
// a pax "path" record, `gnu_names` in a GNU long-name entry, before a short header name.
inline std::string TarArchive(const std::vector<std::pair<std::string, std::string>>& files,
                              bool pax_names = false, bool gnu_names = false) {
  auto header = [](const std::string& name, size_t size, char type) {
    std::string h(512, '\0');
    name.copy(&h[0], std::min<size_t>(name.size(), 99));
    std::snprintf(&h[100], 8, "%07o", 0644);
    std::snprintf(&h[108], 8, "%07o", 0);
    std::snprintf(&h[116], 8, "%07o", 0);
    std::snprintf(&h[124], 12, "%011zo", size);
    std::snprintf(&h[136], 12, "%011o", 0);
    h[156] = type;
    std::string(
        "ustar\0"
        "00",
        8)
        .copy(&h[257], 8);
    std::fill(h.begin() + 148, h.begin() + 156, ' ');
    unsigned sum = 0;
    for (unsigned char c : h) sum += c;
    std::snprintf(&h[148], 8, "%06o", sum);
    return h;
  };
  auto padded = [](std::string data) {
    data.resize((data.size() + 511) / 512 * 512, '\0');
    return data;
  };
  std::string out;
  for (const auto& [name, data] : files) {
    if (pax_names) {  // "LEN path=NAME\n", LEN counting its own digits
      const std::string body = "path=" + name + "\n";
      size_t n = body.size() + 2;
      while (std::to_string(n).size() + 1 + body.size() != n) {
        n = std::to_string(n).size() + 1 + body.size();
      }
      const std::string record = std::to_string(n) + " " + body;
      out += header("PaxHeader", record.size(), 'x') + padded(record);
    } else if (gnu_names) {
      out += header("././@LongLink", name.size() + 1, 'L') + padded(name + '\0');
    }
    out += header(pax_names || gnu_names ? "short-name" : name, data.size(), '0') + padded(data);
  }
  return out + std::string(1024, '\0');
}

// A zip archive of `files` (name, bytes) as zip(1) writes one: each entry deflated when
// `deflated`, else stored, with its CRC-32, then the central directory.
inline std::string ZipArchive(const std::vector<std::pair<std::string, std::string>>& files,
                              bool deflated = true) {
  auto le = [](std::string* out, uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  std::string out, directory;
  for (const auto& [name, data] : files) {
    std::string packed = data;
    if (deflated) {
      z_stream z{};
      deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
      packed.assign(deflateBound(&z, data.size()), '\0');
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
      z.avail_in = static_cast<uInt>(data.size());
      z.next_out = reinterpret_cast<Bytef*>(packed.data());
      z.avail_out = static_cast<uInt>(packed.size());
      deflate(&z, Z_FINISH);
      packed.resize(z.total_out);
      deflateEnd(&z);
    }
    const uint32_t crc = static_cast<uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
    const uint32_t offset = static_cast<uint32_t>(out.size());
    const uint32_t method = deflated ? 8 : 0;
    out += std::string("PK\3\4", 4);
    le(&out, 20, 2), le(&out, 0, 2), le(&out, method, 2), le(&out, 0, 4), le(&out, crc, 4);
    le(&out, static_cast<uint32_t>(packed.size()), 4),
        le(&out, static_cast<uint32_t>(data.size()), 4);
    le(&out, static_cast<uint32_t>(name.size()), 2), le(&out, 0, 2);
    out += name + packed;
    directory += std::string("PK\1\2", 4);
    le(&directory, 20, 2), le(&directory, 20, 2), le(&directory, 0, 2), le(&directory, method, 2);
    le(&directory, 0, 4), le(&directory, crc, 4);
    le(&directory, static_cast<uint32_t>(packed.size()), 4);
    le(&directory, static_cast<uint32_t>(data.size()), 4);
    le(&directory, static_cast<uint32_t>(name.size()), 2), le(&directory, 0, 2),
        le(&directory, 0, 2);
    le(&directory, 0, 2), le(&directory, 0, 2), le(&directory, 0, 4), le(&directory, offset, 4);
    directory += name;
  }
  const uint32_t dir_offset = static_cast<uint32_t>(out.size());
  out += directory + std::string("PK\5\6", 4);
  le(&out, 0, 2), le(&out, 0, 2);
  le(&out, static_cast<uint32_t>(files.size()), 2),
      le(&out, static_cast<uint32_t>(files.size()), 2);
  le(&out, static_cast<uint32_t>(directory.size()), 4), le(&out, dir_offset, 4), le(&out, 0, 2);
  return out;
}

}  // namespace transmomo::formats::testing

#endif  // TRANSMOMO_TESTS_FORMATS_KEYPOINT_DOCUMENTS_H_
