// The keypoint-file dispatcher; see keypoint_file.h.
#include "formats/keypoint_file.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "formats/coco_results.h"
#include "formats/coco_wholebody.h"
#include "formats/file_io.h"
#include "formats/mediapipe_json.h"
#include "formats/npy_reader.h"
#include "formats/openpose_reader.h"
#include "formats/pose_keypoint.h"
#include "formats/tar_archive.h"
#include "formats/transmomo_json.h"
#include "formats/zip_archive.h"

namespace transmomo::formats {

const char kAcceptedKeypointFormats[] =
    "accepted: our JSON {\"format\": \"transmomo.keypoints/1\", ...}; an OpenPose output folder "
    "(or a tar or zip archive of its frame files) or one OpenPose frame file {\"people\": [...]}; "
    "POSE_KEYPOINT JSON [{\"people\": [...], \"canvas_width\", \"canvas_height\"}, ...]; COCO "
    "keypoint results [{\"image_id\", \"keypoints\", \"score\"}, ...] with 17 points (COCO) or "
    "133 (COCO-WholeBody); MediaPipe Pose landmarks {\"frames\": [...]} or [frame, ...]; a "
    "NumPy .npy file [15, 2, T], [T, 15, 2] or [T, 15, 3]";

namespace {

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

std::string_view Basename(std::string_view path) {
  const size_t slash = path.rfind('/');
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}

std::string_view Folder(std::string_view path) {
  const size_t slash = path.rfind('/');
  return slash == std::string_view::npos ? std::string_view() : path.substr(0, slash);
}

// The OpenPose frame files of an archive (`kind`: "tar" or "zip"), as a folder's would be read.
absl::StatusOr<KeypointClip> ClipFromArchive(const std::vector<ArchiveFile>& files,
                                             const std::string& origin, const char* kind,
                                             const ReadOptions& options) {
  std::vector<const ArchiveFile*> frames;
  for (const char* suffix : {"_keypoints.json", ".json"}) {
    for (const ArchiveFile& f : files) {
      const std::string_view base = Basename(f.name);
      if (EndsWith(base, suffix) && !StartsWith(base, "._")) frames.push_back(&f);
    }
    if (!frames.empty()) break;
  }
  if (frames.empty()) {
    return Bad(origin, absl::StrCat("the ", kind,
                                    " archive holds no *.json files (OpenPose frame "
                                    "files were expected)"));
  }
  std::vector<std::string> folders;
  for (const ArchiveFile* f : frames) {
    const std::string folder(Folder(f->name));
    if (std::find(folders.begin(), folders.end(), folder) == folders.end()) {
      folders.push_back(folder);
    }
  }
  if (folders.size() > 1) {
    for (std::string& f : folders) {
      if (f.empty()) f = "(top)";
    }
    return Bad(origin, absl::StrCat("the ", kind, " archive holds frame files in ", folders.size(),
                                    " folders (", absl::StrJoin(folders, ", "),
                                    "); send the frame files of one clip"));
  }
  std::sort(frames.begin(), frames.end(), [](const ArchiveFile* a, const ArchiveFile* b) {
    return NaturalLess(Basename(a->name), Basename(b->name));
  });
  std::vector<OpenPoseFrame> parsed;
  std::vector<std::string> origins;
  parsed.reserve(frames.size());
  for (const ArchiveFile* f : frames) {
    origins.push_back(absl::StrCat(origin, ":", f->name));
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(f->data);
    } catch (const std::exception& e) {
      return Bad(origins.back(), absl::StrCat("not valid JSON: ", e.what()));
    }
    absl::StatusOr<OpenPoseFrame> frame = ParseOpenPoseFrameWithParts(j, origins.back());
    if (!frame.ok()) return frame.status();
    parsed.push_back(*std::move(frame));
  }
  return ClipFromOpenPoseFrames(parsed, origins, options);
}

absl::StatusOr<KeypointClip> OneOpenPoseFrame(const nlohmann::json& j, const std::string& origin,
                                              const ReadOptions& options) {
  absl::StatusOr<OpenPoseFrame> frame = ParseOpenPoseFrameWithParts(j, origin);
  if (!frame.ok()) return frame.status();
  const std::vector<OpenPoseFrame> frames = {*std::move(frame)};
  return ClipFromOpenPoseFrames(frames, {origin}, options);
}

absl::StatusOr<KeypointClip> OurJson(const nlohmann::json& j, const std::string& origin,
                                     const ReadOptions& /*options*/) {
  return ParseTransmomoJson(j, origin);
}

bool HasFormatKey(const nlohmann::json& j) { return j.is_object() && j.contains("format"); }

// The JSON formats in the order they are told apart, each with its test and its reader.
struct JsonFormat {
  KeypointFileFormat format;
  bool (*looks_like)(const nlohmann::json&);
  absl::StatusOr<KeypointClip> (*read)(const nlohmann::json&, const std::string&,
                                       const ReadOptions&);
};
const JsonFormat kJsonFormats[] = {
    {KeypointFileFormat::kTransmomoJson, HasFormatKey, OurJson},
    {KeypointFileFormat::kPoseKeypoint, LooksLikePoseKeypoint, ParsePoseKeypoint},
    {KeypointFileFormat::kCocoWholeBody, LooksLikeCocoWholeBody, ParseCocoWholeBody},
    {KeypointFileFormat::kCocoResults, LooksLikeCocoResults, ParseCocoResults},
    {KeypointFileFormat::kOpenPose, LooksLikeOpenPoseFrame, OneOpenPoseFrame},
    {KeypointFileFormat::kMediaPipe, LooksLikeMediaPipe, ParseMediaPipeJson},
};

// The clip of a JSON document: the named format's reader, else the first format it looks like.
absl::StatusOr<KeypointClip> ParseJsonAs(const nlohmann::json& j, const std::string& origin,
                                         const ReadOptions& options,
                                         std::optional<KeypointFileFormat> format) {
  try {
    for (const JsonFormat& f : kJsonFormats) {
      if (format ? f.format == *format : f.looks_like(j)) return f.read(j, origin, options);
    }
  } catch (const std::exception& e) {  // a JSON value of an unexpected type
    return Bad(origin, e.what());
  }
  if (format) return Bad(origin, "not a JSON format");  // kNpy: its reader runs before JSON
  return Bad(origin, absl::StrCat("unrecognized keypoint file; ", kAcceptedKeypointFormats));
}

}  // namespace

absl::StatusOr<KeypointClip> ParseKeypointJson(const nlohmann::json& j, const std::string& origin,
                                               const ReadOptions& options) {
  return ParseJsonAs(j, origin, options, std::nullopt);
}

absl::StatusOr<KeypointClip> ReadKeypointFile(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  try {
    if (std::filesystem::is_directory(path, ec)) return ReadOpenPoseFolder(path, options);
    if (absl::EndsWithIgnoreCase(path, ".npy")) return ReadNpy(path, options);
  } catch (const std::exception& e) {
    return Bad(path, e.what());
  }
  absl::StatusOr<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ParseKeypointBytes(*bytes, path, options);
}

absl::StatusOr<KeypointClip> ParseKeypointBytes(std::string_view bytes, const std::string& origin,
                                                const ReadOptions& options,
                                                std::optional<KeypointFileFormat> format) {
  const bool tar = LooksLikeTar(bytes), zip = !tar && LooksLikeZip(bytes);
  if (format == KeypointFileFormat::kNpy || (!format && StartsWith(bytes, "\x93NUMPY"))) {
    return ParseNpyClip(bytes, origin, options);
  }
  if ((tar || zip) && (!format || format == KeypointFileFormat::kOpenPose)) {
    if (tar) {
      absl::StatusOr<std::vector<ArchiveFile>> files = ReadTarArchive(bytes, origin);
      if (!files.ok()) return files.status();
      return ClipFromArchive(*files, origin, "tar", options);
    }
    absl::StatusOr<std::vector<ZipFile>> zipped = ReadZipArchive(bytes, origin);
    if (!zipped.ok()) return zipped.status();
    std::vector<ArchiveFile> files;
    for (const ZipFile& f : *zipped) files.push_back({f.name, f.data});
    return ClipFromArchive(files, origin, "zip", options);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(bytes);
  } catch (const std::exception& e) {
    return Bad(origin, absl::StrCat("not valid JSON (", e.what(),
                                    format ? ")"
                                           : "), nor a NumPy .npy file or a tar or zip archive of "
                                             "OpenPose frame files; ",
                                    format ? "" : kAcceptedKeypointFormats));
  }
  return ParseJsonAs(j, origin, options, format);
}

}  // namespace transmomo::formats
