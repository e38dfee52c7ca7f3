// NumPy .npy parsing and the joint-array shapes; see npy_reader.h.
#include "formats/npy_reader.h"

#include <cmath>
#include <cstring>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "formats/file_io.h"

namespace transmomo::formats {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicSize = 6;

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

uint64_t LittleEndian(const char* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// The text after `'key':` in a Python dict literal, up to the end; empty when absent.
absl::string_view ValueOf(absl::string_view header, absl::string_view key) {
  for (const char quote : {'\'', '"'}) {
    const std::string quoted = absl::StrCat(std::string(1, quote), key, std::string(1, quote));
    size_t at = header.find(quoted);
    if (at == absl::string_view::npos) continue;
    at = header.find(':', at + quoted.size());
    if (at == absl::string_view::npos) return {};
    return absl::StripLeadingAsciiWhitespace(header.substr(at + 1));
  }
  return {};
}

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<int64_t> shape;
};

absl::StatusOr<Header> ParseHeader(absl::string_view text, const std::string& origin) {
  Header h;
  absl::string_view descr = ValueOf(text, "descr");
  if (descr.empty() || (descr[0] != '\'' && descr[0] != '"')) {
    return Bad(origin, "the .npy header has no 'descr' string");
  }
  const size_t end = descr.find(descr[0], 1);
  if (end == absl::string_view::npos) {
    return Bad(origin, "the .npy header's 'descr' is unterminated");
  }
  h.descr = std::string(descr.substr(1, end - 1));

  const absl::string_view order = ValueOf(text, "fortran_order");
  if (absl::StartsWith(order, "True")) {
    h.fortran_order = true;
  } else if (!absl::StartsWith(order, "False")) {
    return Bad(origin, "the .npy header has no 'fortran_order' True or False");
  }

  absl::string_view shape = ValueOf(text, "shape");
  if (shape.empty() || shape[0] != '(' || shape.find(')') == absl::string_view::npos) {
    return Bad(origin, "the .npy header has no 'shape' tuple");
  }
  shape = shape.substr(1, shape.find(')') - 1);
  for (absl::string_view part : absl::StrSplit(shape, ',')) {
    part = absl::StripAsciiWhitespace(part);
    if (part.empty()) continue;  // "(5,)"
    int64_t n = 0;
    if (!absl::SimpleAtoi(part, &n) || n < 0) {
      return Bad(origin, absl::StrCat("the .npy shape has a bad dimension \"", part, "\""));
    }
    h.shape.push_back(n);
  }
  return h;
}

std::string ShapeText(const std::vector<int64_t>& shape) {
  return absl::StrCat("[", absl::StrJoin(shape, ", "), "]");
}

}  // namespace

absl::StatusOr<NpyArray> ParseNpyArray(std::string_view bytes, const std::string& origin) {
  if (bytes.size() < kMagicSize + 4 ||
      bytes.substr(0, kMagicSize) != std::string_view(kMagic, kMagicSize)) {
    return Bad(origin, "not a NumPy .npy file (no \\x93NUMPY magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_start = 0, header_size = 0;
  if (major == 1) {
    header_start = 10;
    header_size = LittleEndian(bytes.data() + 8, 2);
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) return Bad(origin, "truncated .npy header");
    header_start = 12;
    header_size = LittleEndian(bytes.data() + 8, 4);
  } else {
    return Bad(origin, absl::StrCat(".npy format version ", major, ".",
                                    static_cast<unsigned char>(bytes[7]),
                                    " is not supported (1.0, 2.0, 3.0 are)"));
  }
  if (bytes.size() < header_start + header_size) return Bad(origin, "truncated .npy header");
  absl::StatusOr<Header> h =
      ParseHeader(absl::string_view(bytes.data() + header_start, header_size), origin);
  if (!h.ok()) return h.status();

  int item = 0;
  if (h->descr == "<f4") {
    item = 4;
  } else if (h->descr == "<f8") {
    item = 8;
  } else {
    return Bad(origin, absl::StrCat("dtype '", h->descr,
                                    "' is not supported; little-endian float32 '<f4' or float64 "
                                    "'<f8' is needed"));
  }
  const size_t data_start = header_start + header_size;
  int64_t count = 1;
  for (int64_t n : h->shape) {
    if (n > 0 && count > static_cast<int64_t>(bytes.size()) / n) {  // also avoids overflow
      return Bad(origin, absl::StrCat("truncated: shape ", ShapeText(h->shape),
                                      " needs more data than the file's ", bytes.size(), " bytes"));
    }
    count *= n;
  }
  const size_t needed = static_cast<size_t>(count) * item;
  if (bytes.size() - data_start < needed) {
    return Bad(origin, absl::StrCat("truncated: shape ", ShapeText(h->shape), " needs ", needed,
                                    " data bytes, the file has ", bytes.size() - data_start));
  }
  NpyArray a;
  a.shape = h->shape;
  a.values.resize(count);
  const char* data = bytes.data() + data_start;
  const int rank = static_cast<int>(a.shape.size());
  std::vector<int64_t> index(rank, 0);  // C-order index of element i
  for (int64_t i = 0; i < count; ++i) {
    // Offset of the element in the file's order.
    int64_t offset = 0;
    if (h->fortran_order) {
      for (int d = rank - 1; d >= 0; --d) offset = offset * a.shape[d] + index[d];
    } else {
      offset = i;
    }
    const uint64_t raw = LittleEndian(data + offset * item, item);
    if (item == 4) {
      const uint32_t bits = static_cast<uint32_t>(raw);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      a.values[i] = f;
    } else {
      double v;
      std::memcpy(&v, &raw, sizeof v);
      a.values[i] = v;
    }
    for (int d = rank - 1; d >= 0; --d) {  // next C-order index
      if (++index[d] < a.shape[d]) break;
      index[d] = 0;
    }
  }
  return a;
}

absl::StatusOr<KeypointClip> ParseNpyClip(std::string_view bytes, const std::string& origin,
                                          const ReadOptions& options) {
  if (options.layout && *options.layout != KeypointLayout::kTransmomo15) {
    return Bad(origin, absl::StrCat(".npy joint arrays are transmomo15, not ",
                                    LayoutName(*options.layout)));
  }
  absl::StatusOr<NpyArray> a = ParseNpyArray(bytes, origin);
  if (!a.ok()) return a.status();
  const std::vector<int64_t>& s = a->shape;
  const bool joints_first = s.size() == 3 && s[0] == kOurJoints && s[1] == 2;
  const bool frames_first = s.size() == 3 && s[1] == kOurJoints && (s[2] == 2 || s[2] == 3);
  if (!joints_first && !frames_first) {
    return Bad(origin, absl::StrCat("shape ", ShapeText(s),
                                    " is not [15, 2, T], [T, 15, 2] or [T, 15, 3]"));
  }
  const int64_t frames = joints_first ? s[2] : s[0];
  if (frames == 0) return Bad(origin, absl::StrCat("shape ", ShapeText(s), " has no frames"));
  KeypointClip clip;
  clip.layout = KeypointLayout::kTransmomo15;
  clip.frames = frames;
  clip.data.assign(frames * kOurJoints * 3, 0.f);
  const std::vector<double>& v = a->values;
  for (int64_t t = 0; t < frames; ++t) {
    for (int j = 0; j < kOurJoints; ++j) {
      double x, y, c = 1;
      if (joints_first) {
        x = v[(j * 2 + 0) * frames + t];
        y = v[(j * 2 + 1) * frames + t];
      } else {
        const int64_t base = (t * kOurJoints + j) * s[2];
        x = v[base], y = v[base + 1];
        if (s[2] == 3) c = v[base + 2];
      }
      if (std::isnan(x) || std::isnan(y) || std::isnan(c) || (x == 0 && y == 0)) continue;
      float* p = &clip.data[(t * kOurJoints + j) * 3];
      p[0] = static_cast<float>(x), p[1] = static_cast<float>(y), p[2] = static_cast<float>(c);
    }
  }
  SetRateAndFrameSize(options, &clip);
  for (int64_t t = 0; t < frames; ++t) {
    bool any = false;
    for (int j = 0; j < kOurJoints && !any; ++j) {
      const float* p = &clip.data[(t * kOurJoints + j) * 3];
      any = !IsMissing(p[0], p[1], p[2]);
    }
    if (!any) ++clip.untracked_frames;
  }
  return clip;
}

absl::StatusOr<KeypointClip> ReadNpy(const std::string& path, const ReadOptions& options) {
  absl::StatusOr<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ParseNpyClip(*bytes, path, options);
}

}  // namespace transmomo::formats
