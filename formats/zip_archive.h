// The files of a zip archive held in memory (stored or deflated entries, as zip(1), Windows'
// "compressed folder", macOS Finder and Python's zipfile write them), for the keypoint readers
// that take a folder of frame files as one archive (keypoint_file.h). Every entry's CRC-32 is
// checked; ZIP64, encrypted and other compression methods are refused.
#ifndef TRANSMOMO_FORMATS_ZIP_ARCHIVE_H_
#define TRANSMOMO_FORMATS_ZIP_ARCHIVE_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace transmomo::formats {

struct ZipFile {
  std::string name;  // its path inside the archive
  std::string data;  // its bytes, inflated
};

// True when `bytes` starts with a zip local file header ("PK\3\4").
bool LooksLikeZip(std::string_view bytes);

// The inflated bytes of all entries together at most (a guard against zip bombs).
inline constexpr int64_t kMaxZipInflatedBytes = int64_t{256} << 20;

// The archive's files in central-directory order (directories skipped). InvalidArgument naming
// `origin` and the entry for a damaged archive (no end-of-central-directory record, an entry
// past the end, a bad CRC-32 or size), an unsupported one (ZIP64, encryption, a method other
// than stored or deflate), more than kMaxArchiveFiles (tar_archive.h) files, or more than
// kMaxZipInflatedBytes inflated.
absl::StatusOr<std::vector<ZipFile>> ReadZipArchive(std::string_view bytes,
                                                    const std::string& origin);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_ZIP_ARCHIVE_H_
