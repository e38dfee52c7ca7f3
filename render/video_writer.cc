// Video files; see video_writer.h.
#include "render/video_writer.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "formats/file_io.h"

namespace transmomo::render {
namespace fs = std::filesystem;

namespace {

std::string Extension(const std::string& path) {
  return absl::AsciiStrToLower(fs::path(path).extension().string());
}

}  // namespace

bool IsVideoPath(const std::string& path) {
  const std::string ext = Extension(path);
  return ext == ".mp4" || ext == ".avi";
}

absl::StatusOr<std::unique_ptr<VideoFileWriter>> VideoFileWriter::Open(const std::string& path,
                                                                       int width, int height,
                                                                       double fps) {
  const std::string ext = Extension(path);
  int fourcc = 0;
  if (ext == ".mp4") {
    fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  } else if (ext == ".avi") {
    fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": a video file must end in .mp4 or .avi"));
  }
  if (width < 16 || width > 4096 || height < 16 || height > 4096 || width % 2 || height % 2) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": video size ", width, "x", height,
                                                   " must be even and within 16..4096 pixels"));
  }
  if (!(fps > 0 && fps <= 240)) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": video fps ", fps, " must lie in (0, 240]"));
  }
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) {
      return absl::UnavailableError(
          absl::StrCat("cannot create ", target.parent_path().string(), ": ", ec.message()));
    }
  }
  // Same folder (so the rename is atomic), same extension (FFmpeg picks the muxer by it).
  const std::string temp =
      (target.parent_path() / absl::StrCat(".", target.stem().string(), ".partial-", getpid(), ext))
          .string();
  std::unique_ptr<VideoFileWriter> w(new VideoFileWriter(path, temp, width, height));
  if (!w->writer_.open(temp, cv::CAP_FFMPEG, fourcc, fps, cv::Size(width, height), true)) {
    return absl::UnavailableError(absl::StrCat("cannot open a ", ext, " video writer for ", path,
                                               " (this OpenCV build lacks the FFmpeg encoder?)"));
  }
  return w;
}

VideoFileWriter::VideoFileWriter(std::string path, std::string temp_path, int width, int height)
    : path_(std::move(path)), temp_path_(std::move(temp_path)), width_(width), height_(height) {}

VideoFileWriter::~VideoFileWriter() {
  if (finished_) return;
  writer_.release();
  std::error_code ec;
  fs::remove(temp_path_, ec);
}

absl::Status VideoFileWriter::Write(const cv::Mat& frame) {
  if (finished_) return absl::FailedPreconditionError("video already finished");
  if (frame.type() != CV_8UC3 || frame.cols != width_ || frame.rows != height_) {
    return absl::InvalidArgumentError(absl::StrCat("video frame must be ", width_, "x", height_,
                                                   " BGR, got ", frame.cols, "x", frame.rows,
                                                   " type ", frame.type()));
  }
  writer_.write(frame);
  ++frames_;
  return absl::OkStatus();
}

absl::Status VideoFileWriter::Finish() {
  if (finished_) return absl::FailedPreconditionError("video already finished");
  if (frames_ == 0) return absl::FailedPreconditionError(absl::StrCat(path_, ": no frames"));
  writer_.release();
  if (auto s = formats::MoveIntoPlace(temp_path_, path_); !s.ok()) return s;
  finished_ = true;
  return absl::OkStatus();
}

}  // namespace transmomo::render
