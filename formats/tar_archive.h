// The regular files of a tar archive held in memory (POSIX ustar, with GNU long names and pax
// "path" records, as GNU tar, bsdtar and Python's tarfile write them), for the keypoint readers
// that take a folder of frame files as one archive (keypoint_file.h). No compression: a .tar.gz
// must be unpacked first.
#ifndef TRANSMOMO_FORMATS_TAR_ARCHIVE_H_
#define TRANSMOMO_FORMATS_TAR_ARCHIVE_H_

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"

namespace transmomo::formats {

struct ArchiveFile {
  std::string name;       // its path inside the archive, e.g. "dance/000001_keypoints.json"
  std::string_view data;  // its bytes, a view into the archive
};

// True when `bytes` starts with a ustar header (the "ustar" magic at offset 257).
bool LooksLikeTar(std::string_view bytes);

// The archive's regular files in archive order (directories, links and devices are skipped).
// InvalidArgument naming `origin` and the entry for a header whose checksum or size is wrong,
// an entry that runs past the end, or more than kMaxArchiveFiles files.
inline constexpr int kMaxArchiveFiles = 100000;
absl::StatusOr<std::vector<ArchiveFile>> ReadTarArchive(std::string_view bytes,
                                                        const std::string& origin);

// A ustar archive of `files` (name, bytes) in the given order, as ReadTarArchive reads it
// (regular files, mode 0644; names of up to 99 bytes: InvalidArgument for a longer one).
absl::StatusOr<std::string> WriteTarArchive(
    const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_TAR_ARCHIVE_H_
