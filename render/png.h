// PNG encoding and decoding of label maps (OpenCV imgcodecs). 3-channel images are taken as
// OpenCV BGR (written as RGB PNGs); 1-channel images as 8-bit grey.
#ifndef TRANSMOMO_RENDER_PNG_H_
#define TRANSMOMO_RENDER_PNG_H_

#include <opencv2/core.hpp>
#include <string>

#include "absl/status/statusor.h"

namespace transmomo::render {

// zlib level 1 (fast): label maps are mostly flat, so they stay small.
absl::StatusOr<std::string> EncodePng(const cv::Mat& image, int compression_level = 1);
// Decodes a PNG as stored (no colour conversion beyond OpenCV's RGB -> BGR; grey stays 1 channel).
absl::StatusOr<cv::Mat> DecodePng(const std::string& bytes);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_PNG_H_
