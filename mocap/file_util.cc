// file_util.cc: ReadFileToString and path helpers.
#include "mocap/file_util.h"

#include <filesystem>
#include <fstream>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace transmomo::mocap {

absl::StatusOr<std::string> ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open file: ", path));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return absl::DataLossError(absl::StrCat("cannot size file: ", path));
  std::string data(static_cast<size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(data.data(), size)) {
    return absl::DataLossError(absl::StrCat("cannot read file: ", path));
  }
  return data;
}

std::string FileStem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  return absl::AsciiStrToLower(ext);
}

}  // namespace transmomo::mocap
