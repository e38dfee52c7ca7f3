// Video files of rendered frames through OpenCV's VideoWriter (FFmpeg backend of Debian's
// OpenCV 4.6): the container comes from the file name, ".mp4" (MPEG-4 part 2, fourcc "mp4v")
// or ".avi" (Motion-JPEG, fourcc "MJPG"). Frames are BGR CV_8UC3 of the size given at Open.
// The video is written to a temporary file beside the target and renamed into place by
// Finish(), so a failed or interrupted run never leaves a truncated video under the name asked
// for; a writer destroyed without Finish() removes its temporary file.
#ifndef TRANSMOMO_RENDER_VIDEO_WRITER_H_
#define TRANSMOMO_RENDER_VIDEO_WRITER_H_

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace transmomo::render {

class VideoFileWriter {
 public:
  // width, height: pixels, each in [16, 4096] and even (MPEG-4 needs even sizes);
  // fps in (0, 240].
  static absl::StatusOr<std::unique_ptr<VideoFileWriter>> Open(const std::string& path, int width,
                                                               int height, double fps);
  ~VideoFileWriter();
  VideoFileWriter(const VideoFileWriter&) = delete;
  VideoFileWriter& operator=(const VideoFileWriter&) = delete;

  // frame: CV_8UC3 BGR, exactly width x height.
  absl::Status Write(const cv::Mat& frame);
  // Closes the file and moves it to the path given at Open. Fails without frames.
  absl::Status Finish();

  int64_t frames_written() const { return frames_; }

 private:
  VideoFileWriter(std::string path, std::string temp_path, int width, int height);

  std::string path_, temp_path_;
  int width_, height_;
  int64_t frames_ = 0;
  bool finished_ = false;
  cv::VideoWriter writer_;
};

// True for the file names Open accepts (".mp4" or ".avi", any case).
bool IsVideoPath(const std::string& path);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_VIDEO_WRITER_H_
