// File helpers of the format readers and writers: whole-file reads (bytes, JSON), atomic
// writes (temp file + rename, also for files written by others, such as videos), and the natural
// name order of per-frame files.
#ifndef TRANSMOMO_FORMATS_FILE_IO_H_
#define TRANSMOMO_FORMATS_FILE_IO_H_

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace transmomo::formats {

// NotFound when the file cannot be opened.
absl::StatusOr<std::string> ReadFileBytes(const std::string& path);

// NotFound when the file cannot be opened, InvalidArgument ("<path>: not valid JSON: ...").
absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);

// Writes `bytes` to a temporary file next to `path`, then renames it over `path`, so readers
// see the old file or the whole new one. Unavailable on failure (the temporary is removed).
absl::Status WriteFileAtomically(const std::string& path, std::string_view bytes);

// Renames the finished temporary file `temp` over `path` (atomic within one file system). On
// failure `temp` is removed: Unavailable "cannot rename TEMP to PATH: REASON".
absl::Status MoveIntoPlace(const std::string& temp, const std::string& path);

// Natural order: runs of digits compare by value ("f9" < "f10"), the rest byte by byte; equal
// values with different zero padding fall back to plain comparison.
bool NaturalLess(std::string_view a, std::string_view b);

// Regular files directly in `dir` whose names end with `suffix`, in NaturalLess order of
// their names. NotFound when `dir` cannot be listed.
absl::StatusOr<std::vector<std::string>> ListFiles(const std::string& dir, std::string_view suffix);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_FILE_IO_H_
