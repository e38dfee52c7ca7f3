// PNG encoding / decoding; see png.h.
#include "render/png.h"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "absl/status/status.h"

namespace transmomo::render {

absl::StatusOr<std::string> EncodePng(const cv::Mat& image, int compression_level) {
  if (image.empty()) return absl::InvalidArgumentError("EncodePng: empty image");
  std::vector<uchar> buf;
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, compression_level};
  if (!cv::imencode(".png", image, buf, params)) {
    return absl::InternalError("EncodePng: cv::imencode failed");
  }
  return std::string(buf.begin(), buf.end());
}

absl::StatusOr<cv::Mat> DecodePng(const std::string& bytes) {
  std::vector<uchar> buf(bytes.begin(), bytes.end());
  cv::Mat img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  if (img.empty()) return absl::InvalidArgumentError("DecodePng: not a decodable PNG");
  return img;
}

}  // namespace transmomo::render
