// file_util.h: whole-file reading and path-name helpers for the mocap loaders.
#ifndef TRANSMOMO_MOCAP_FILE_UTIL_H_
#define TRANSMOMO_MOCAP_FILE_UTIL_H_

#include <string>

#include "absl/status/statusor.h"

namespace transmomo::mocap {

// Reads the whole file into memory (binary, no newline translation).
// NotFound if it cannot be opened.
absl::StatusOr<std::string> ReadFileToString(const std::string& path);

// "a/b/07_01.bvh" -> "07_01".
std::string FileStem(const std::string& path);
// Lower-cased extension without the dot: "a/B.BVH" -> "bvh"; "" if none.
std::string LowerExtension(const std::string& path);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_FILE_UTIL_H_
