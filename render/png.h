// PNG encoding and decoding of label maps. 3-channel images are taken as OpenCV BGR (written as
// RGB PNGs); 1-channel images as 8-bit grey.
//
// The default encoder (kLabelMapPng) is our own, made for label maps (a few flat colours, long
// runs): rows with PNG filter None, deflated by run-length matching only (a row equal to the
// one above is one match; a run of equal pixels is a match at the pixel's distance) and one
// dynamic Huffman block per 32k symbols, so it costs about a byte compare per pixel, not
// zlib's per-byte hashing. It is lossless for any 8-bit 1- or 3-channel image (a photograph
// only compresses worse than with zlib). Other images, and a zlib level 0-9, go through
// OpenCV (libpng + zlib).
//
// Ours is several times cheaper per frame than the packaged libpng + zlib tuned for label maps
// (docs/performance.md, "Measurements behind design choices").
#ifndef TRANSMOMO_RENDER_PNG_H_
#define TRANSMOMO_RENDER_PNG_H_

#include <opencv2/core.hpp>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace transmomo::render {

// EncodePng's compression_level for the run-length label-map encoder (see above).
inline constexpr int kLabelMapPng = -1;

// compression_level: kLabelMapPng, or a zlib level 0-9 through OpenCV (libpng's adaptive
// filters; slower, smaller for pictures that are not flat).
absl::StatusOr<std::string> EncodePng(const cv::Mat& image, int compression_level = kLabelMapPng);
// The same into *png (its capacity is reused: no allocation once it is large enough).
absl::Status EncodePngTo(const cv::Mat& image, std::string* png,
                         int compression_level = kLabelMapPng);
// Decodes a PNG as stored (no colour conversion beyond OpenCV's RGB -> BGR; grey stays 1 channel).
absl::StatusOr<cv::Mat> DecodePng(const std::string& bytes);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_PNG_H_
