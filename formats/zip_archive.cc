// The zip reader; see zip_archive.h. Records (little-endian): end of central directory
// "PK\5\6" (entries at 10, directory size at 12, offset at 16, comment length at 20; 22 bytes
// plus the comment), central directory entry "PK\1\2" (flags at 8, method at 10, CRC-32 at 16,
// compressed size at 20, size at 24, name/extra/comment lengths at 28/30/32, local header offset
// at 42; 46 bytes plus those), local header "PK\3\4" (name/extra lengths at 26/28; 30 bytes plus
// those, then the data).
#include "formats/zip_archive.h"

#include <zlib.h>

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "formats/tar_archive.h"

namespace transmomo::formats {
namespace {

uint32_t U16(std::string_view b, size_t at) {
  return static_cast<uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8;
}

uint32_t U32(std::string_view b, size_t at) { return U16(b, at) | U16(b, at + 2) << 16; }

absl::Status Bad(const std::string& where, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(where, ": ", what));
}

// Raw deflate data inflated to exactly `size` bytes.
absl::StatusOr<std::string> Inflate(std::string_view in, uint32_t size, const std::string& where) {
  std::string out(size, '\0');
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return Bad(where, "cannot start inflating");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_FINISH);
  const uLong produced = z.total_out;
  inflateEnd(&z);
  if (rc != Z_STREAM_END || produced != size) {
    return Bad(where, absl::StrCat("its deflate data does not inflate to its size of ", size,
                                   " bytes (a damaged archive)"));
  }
  return out;
}

}  // namespace

bool LooksLikeZip(std::string_view bytes) {
  return bytes.substr(0, 4) == std::string_view("PK\3\4", 4);
}

absl::StatusOr<std::vector<ZipFile>> ReadZipArchive(std::string_view bytes,
                                                    const std::string& origin) {
  // The end-of-central-directory record: the last "PK\5\6" within 22 + 65535 bytes of the end.
  if (bytes.size() < 22) return Bad(origin, "too short for a zip archive");
  size_t eocd = std::string_view::npos;
  const size_t lowest = bytes.size() > 22 + 65535 ? bytes.size() - 22 - 65535 : 0;
  for (size_t at = bytes.size() - 22 + 1; at-- > lowest;) {
    if (bytes.substr(at, 4) == std::string_view("PK\5\6", 4)) {
      eocd = at;
      break;
    }
  }
  if (eocd == std::string_view::npos) {
    return Bad(origin, "no end of the zip's central directory (a truncated or damaged archive)");
  }
  const uint32_t entries = U16(bytes, eocd + 10);
  const uint32_t dir_offset = U32(bytes, eocd + 16);
  if (entries == 0xFFFF || dir_offset == 0xFFFFFFFFu) {
    return Bad(origin, "a ZIP64 archive (not read; zip it without ZIP64, or send a tar)");
  }
  if (entries > static_cast<uint32_t>(kMaxArchiveFiles)) {
    return Bad(origin, absl::StrCat("more than ", kMaxArchiveFiles, " files in the archive"));
  }
  std::vector<ZipFile> files;
  int64_t inflated = 0;
  size_t at = dir_offset;
  for (uint32_t i = 0; i < entries; ++i) {
    const std::string where = absl::StrCat(origin, ": zip entry ", i);
    if (at > bytes.size() || bytes.size() - at < 46 ||
        bytes.substr(at, 4) != std::string_view("PK\1\2", 4)) {
      return Bad(where, "its central-directory record is missing (a damaged archive)");
    }
    const uint32_t flags = U16(bytes, at + 8), method = U16(bytes, at + 10);
    const uint32_t crc = U32(bytes, at + 16), packed = U32(bytes, at + 20),
                   size = U32(bytes, at + 24);
    const size_t name_len = U16(bytes, at + 28), extra_len = U16(bytes, at + 30),
                 comment_len = U16(bytes, at + 32);
    const size_t local = U32(bytes, at + 42);
    if (bytes.size() - at - 46 < name_len + extra_len + comment_len) {
      return Bad(where, "its name runs past the end (a damaged archive)");
    }
    std::string name(bytes.substr(at + 46, name_len));
    at += 46 + name_len + extra_len + comment_len;
    if (!name.empty() && name.back() == '/') continue;  // a directory
    const std::string file_where = absl::StrCat(origin, ":", name);
    if (flags & 1) return Bad(file_where, "an encrypted entry (not read)");
    if (packed == 0xFFFFFFFFu || size == 0xFFFFFFFFu) {
      return Bad(file_where, "a ZIP64 entry (not read)");
    }
    if (method != 0 && method != 8) {
      return Bad(file_where, absl::StrCat("compression method ", method,
                                          " (only stored and deflate are read)"));
    }
    inflated += size;
    if (inflated > kMaxZipInflatedBytes) {
      return Bad(origin, absl::StrCat("the archive inflates to more than ", kMaxZipInflatedBytes,
                                      " bytes"));
    }
    if (local > bytes.size() || bytes.size() - local < 30 ||
        bytes.substr(local, 4) != std::string_view("PK\3\4", 4)) {
      return Bad(file_where, "its local header is missing (a damaged archive)");
    }
    const size_t data_at = local + 30 + U16(bytes, local + 26) + U16(bytes, local + 28);
    if (data_at > bytes.size() || bytes.size() - data_at < packed) {
      return Bad(file_where, "its data runs past the end (a truncated archive)");
    }
    const std::string_view data = bytes.substr(data_at, packed);
    ZipFile f;
    f.name = std::move(name);
    if (method == 0) {
      if (packed != size) return Bad(file_where, "a stored entry whose sizes differ");
      f.data = std::string(data);
    } else {
      absl::StatusOr<std::string> out = Inflate(data, size, file_where);
      if (!out.ok()) return out.status();
      f.data = *std::move(out);
    }
    const uLong got =
        crc32(0L, reinterpret_cast<const Bytef*>(f.data.data()), static_cast<uInt>(f.data.size()));
    if (got != crc) return Bad(file_where, "bad CRC-32 (a damaged archive)");
    files.push_back(std::move(f));
  }
  return files;
}

}  // namespace transmomo::formats
