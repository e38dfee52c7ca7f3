// The tar reader; see tar_archive.h. Layout of a 512-byte header: name [0, 100), size in octal
// [124, 136), checksum [148, 156), type flag 156, magic "ustar" [257, 262), prefix [345, 500).
#include "formats/tar_archive.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>

#include "absl/strings/str_cat.h"

namespace transmomo::formats {
namespace {

constexpr size_t kBlock = 512;

// A NUL- or space-terminated field.
std::string_view Field(std::string_view header, size_t offset, size_t length) {
  std::string_view f = header.substr(offset, length);
  const size_t end = f.find('\0');
  return end == std::string_view::npos ? f : f.substr(0, end);
}

// An octal number field (leading spaces and a trailing NUL or space allowed).
std::optional<uint64_t> Octal(std::string_view field) {
  size_t i = 0;
  while (i < field.size() && field[i] == ' ') ++i;
  uint64_t v = 0;
  bool any = false;
  for (; i < field.size() && field[i] >= '0' && field[i] <= '7'; ++i) {
    if (v > (UINT64_MAX >> 3)) return std::nullopt;
    v = v * 8 + static_cast<uint64_t>(field[i] - '0');
    any = true;
  }
  for (; i < field.size(); ++i) {
    if (field[i] != ' ' && field[i] != '\0') return std::nullopt;
  }
  if (!any) return std::nullopt;
  return v;
}

bool ChecksumMatches(std::string_view header) {
  const std::optional<uint64_t> stored = Octal(header.substr(148, 8));
  if (!stored) return false;
  uint64_t sum = 0;
  for (size_t i = 0; i < kBlock; ++i) {
    sum += (i >= 148 && i < 156) ? ' ' : static_cast<unsigned char>(header[i]);
  }
  return sum == *stored;
}

bool AllZero(std::string_view block) {
  for (char c : block) {
    if (c != '\0') return false;
  }
  return true;
}

// The "path" record of a pax extended header ("LEN path=VALUE\n" records), if any.
std::optional<std::string> PaxPath(std::string_view data) {
  while (!data.empty()) {
    const size_t space = data.find(' ');
    if (space == std::string_view::npos) return std::nullopt;
    uint64_t n = 0;
    for (size_t i = 0; i < space; ++i) {
      if (data[i] < '0' || data[i] > '9') return std::nullopt;
      n = n * 10 + static_cast<uint64_t>(data[i] - '0');
      if (n > data.size()) return std::nullopt;
    }
    if (n <= space + 1 || n > data.size()) return std::nullopt;
    std::string_view record = data.substr(space + 1, n - space - 1);  // "key=value\n"
    if (!record.empty() && record.back() == '\n') record.remove_suffix(1);
    if (record.substr(0, 5) == "path=") return std::string(record.substr(5));
    data.remove_prefix(n);
  }
  return std::nullopt;
}

}  // namespace

bool LooksLikeTar(std::string_view bytes) {
  return bytes.size() >= kBlock && bytes.substr(257, 5) == "ustar";
}

absl::StatusOr<std::vector<ArchiveFile>> ReadTarArchive(std::string_view bytes,
                                                        const std::string& origin) {
  std::vector<ArchiveFile> files;
  std::optional<std::string> next_name;  // from a GNU long-name entry or a pax header
  size_t pos = 0;
  for (size_t entry = 0; pos < bytes.size(); ++entry) {
    if (bytes.size() - pos < kBlock) {
      return absl::InvalidArgumentError(absl::StrCat(origin, ": tar entry ", entry, " at byte ",
                                                     pos,
                                                     ": the archive ends inside its header "
                                                     "(a truncated archive)"));
    }
    const std::string_view header = bytes.substr(pos, kBlock);
    if (AllZero(header)) break;  // the end-of-archive blocks
    const std::string where = absl::StrCat(origin, ": tar entry ", entry);
    if (!ChecksumMatches(header)) {
      return absl::InvalidArgumentError(absl::StrCat(where, " at byte ", pos,
                                                     ": bad header checksum (not a tar archive, "
                                                     "or a damaged one)"));
    }
    const std::optional<uint64_t> size = Octal(header.substr(124, 12));
    if (!size) return absl::InvalidArgumentError(absl::StrCat(where, ": bad size field"));
    const size_t data_at = pos + kBlock;
    if (*size > bytes.size() - data_at) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": ", *size, " bytes of data, but the archive ends ",
                       bytes.size() - data_at, " bytes after its header (a truncated archive)"));
    }
    const std::string_view data = bytes.substr(data_at, *size);
    const char type = header[156];
    std::string name(Field(header, 0, 100));
    const std::string_view prefix = Field(header, 345, 155);
    if (!prefix.empty() && header.substr(257, 5) == "ustar") {
      name = std::string(prefix) + "/" + name;
    }
    if (next_name) name = *std::move(next_name), next_name.reset();
    if (type == 'L') {  // GNU: the next entry's long name
      next_name = std::string(Field(data, 0, data.size()));
    } else if (type == 'x') {  // pax: its "path" names the next entry
      next_name = PaxPath(data);
    } else if (type == '0' || type == '\0' || type == '7') {  // regular (and contiguous) files
      if (files.size() >= static_cast<size_t>(kMaxArchiveFiles)) {
        return absl::InvalidArgumentError(
            absl::StrCat(origin, ": more than ", kMaxArchiveFiles, " files in the archive"));
      }
      files.push_back({std::move(name), data});
    }
    pos = data_at + (*size + kBlock - 1) / kBlock * kBlock;
    if (pos > bytes.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat(where,
                       ": the archive ends inside the padding of its data (a truncated "
                       "archive)"));
    }
  }
  return files;
}

absl::StatusOr<std::string> WriteTarArchive(
    const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out;
  for (const auto& [name, data] : files) {
    if (name.empty() || name.size() > 99) {
      return absl::InvalidArgumentError(
          absl::StrCat("a tar entry's name must have 1 to 99 bytes, got \"", name, "\""));
    }
    std::string h(512, '\0');
    name.copy(&h[0], name.size());
    std::snprintf(&h[100], 8, "%07o", 0644);
    std::snprintf(&h[108], 8, "%07o", 0);
    std::snprintf(&h[116], 8, "%07o", 0);
    std::snprintf(&h[124], 12, "%011llo", static_cast<unsigned long long>(data.size()));
    std::snprintf(&h[136], 12, "%011o", 0);
    h[156] = '0';
    std::memcpy(&h[257], "ustar", 6);
    std::memcpy(&h[263], "00", 2);
    std::memset(&h[148], ' ', 8);
    unsigned sum = 0;
    for (unsigned char c : h) sum += c;
    std::snprintf(&h[148], 8, "%06o", sum);
    h[155] = ' ';
    out += h;
    out += data;
    out.append((512 - data.size() % 512) % 512, '\0');
  }
  out.append(1024, '\0');
  return out;
}

}  // namespace transmomo::formats
