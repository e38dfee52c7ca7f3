// PNG encoding / decoding; see png.h. The run-length encoder follows the PNG specification
// (ISO/IEC 15948: signature, IHDR, one IDAT, IEND; filter None on every row), RFC 1950 (zlib
// stream, Adler-32) and RFC 1951 (deflate, dynamic Huffman blocks).
#include "render/png.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <queue>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"

namespace transmomo::render {
namespace {

// ---- Checksums --------------------------------------------------------------------------

constexpr uint32_t kAdlerMod = 65521;

uint32_t Crc32(const uint8_t* data, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Adler-32 sums of a byte string appended after others: for bytes c_1..c_n,
// a = sum c_i and b = sum (n - i + 1) c_i (both mod 65521). Appending (a2, b2) of n2 bytes
// to (a, b) gives (a + a2, b + n2 * a + b2), so a row, a run or the whole stream are all such
// pairs (the stream's checksum starts from (1, 0)).
struct AdlerSums {
  uint64_t a = 0, b = 0;
  void Append(uint64_t n, uint64_t a2, uint64_t b2) {
    b = (b + n % kAdlerMod * a + b2) % kAdlerMod;
    a = (a + a2) % kAdlerMod;
  }
  void AppendByte(uint8_t c) {
    a = (a + c) % kAdlerMod;
    b = (b + a) % kAdlerMod;
  }
  // k copies of the m-byte pattern p: n = k m bytes, a2 = k sum p_t,
  // b2 = sum_t p_t sum_j (n - j m - t + 1) = sum_t p_t (k (n - t + 1) - m k (k - 1) / 2).
  void AppendRun(const uint8_t* p, int m, uint64_t k) {
    const uint64_t n = k * m, tri = m * (k * (k - 1) / 2);
    uint64_t a2 = 0, b2 = 0;
    for (int t = 0; t < m; ++t) {
      a2 += k * p[t];
      b2 += p[t] * (k * (n - t) - tri);  // t is 0-based here: n - (t + 1) + 1
    }
    Append(n, a2 % kAdlerMod, b2 % kAdlerMod);
  }
};

// ---- Deflate (RFC 1951) -----------------------------------------------------------------

constexpr int kMinMatch = 3, kMaxMatch = 258, kMaxDistance = 32768;
constexpr int kLitLenCodes = 286, kDistCodes = 30, kCodeLenCodes = 19, kEndOfBlock = 256;
constexpr int kMaxBits = 15, kMaxCodeLenBits = 7;
constexpr size_t kBlockSymbols = 1 << 15;  // symbols per Huffman block

constexpr std::array<int, 29> kLenBase = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                          15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                          67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<int, 29> kLenExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                           2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::array<int, 30> kDistBase = {
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<int, 30> kDistExtra = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                            6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
constexpr std::array<int, kCodeLenCodes> kCodeLenOrder = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                          11, 4,  12, 3, 13, 2, 14, 1, 15};

// A symbol of the block: bits 0-8 the literal/length code, 9-13 the distance code, 14-18 the
// length's extra bits, 19-31 the distance's extra bits.
uint32_t LiteralSymbol(uint8_t c) { return c; }

uint32_t MatchSymbol(int length, int distance) {
  static const std::array<uint8_t, kMaxMatch + 1> len_code = [] {
    std::array<uint8_t, kMaxMatch + 1> t{};
    for (int c = 0; c < 29; ++c) {
      const int last = c == 28 ? kMaxMatch : kLenBase[c] + (1 << kLenExtra[c]) - 1;
      for (int l = kLenBase[c]; l <= last && l <= kMaxMatch; ++l) t[l] = static_cast<uint8_t>(c);
    }
    t[kMaxMatch] = 28;  // 258 is code 285 (no extra bits), not 284 + 31
    return t;
  }();
  const int lc = len_code[length];
  const int dc = static_cast<int>(std::upper_bound(kDistBase.begin(), kDistBase.end(), distance) -
                                  kDistBase.begin()) -
                 1;
  return static_cast<uint32_t>(257 + lc) | static_cast<uint32_t>(dc) << 9 |
         static_cast<uint32_t>(length - kLenBase[lc]) << 14 |
         static_cast<uint32_t>(distance - kDistBase[dc]) << 19;
}

// Huffman code lengths of `n` symbols, at most `max_bits` each, for a complete code (at least
// two symbols get a length, so every decoder accepts it). Lengths of unused symbols are 0.
void HuffmanLengths(const uint32_t* freq, int n, int max_bits, uint8_t* lengths) {
  std::vector<uint64_t> f(freq, freq + n);
  int used = static_cast<int>(std::count_if(f.begin(), f.end(), [](uint64_t v) { return v > 0; }));
  for (int i = 0; used < 2 && i < n; ++i) {
    if (f[i] == 0) f[i] = 1, ++used;
  }
  std::vector<int> parent(2 * n);
  std::vector<uint8_t> depth(2 * n);
  for (;;) {
    using Node = std::pair<uint64_t, int>;  // (weight, node), smallest first
    std::priority_queue<Node, std::vector<Node>, std::greater<Node>> heap;
    for (int i = 0; i < n; ++i) {
      if (f[i] > 0) heap.push({f[i], i});
    }
    int next = n;
    while (heap.size() > 1) {
      const Node x = heap.top();
      heap.pop();
      const Node y = heap.top();
      heap.pop();
      parent[x.second] = parent[y.second] = next;
      heap.push({x.first + y.first, next++});
    }
    // Internal nodes are numbered after their children: the root is next - 1.
    depth[next - 1] = 0;
    for (int v = next - 2; v >= n; --v) depth[v] = depth[parent[v]] + 1;
    int longest = 0;
    for (int i = 0; i < n; ++i) {
      lengths[i] = f[i] > 0 ? static_cast<uint8_t>(depth[parent[i]] + 1) : 0;
      longest = std::max<int>(longest, lengths[i]);
    }
    if (longest <= max_bits) return;
    // Flatten the distribution and retry; all weights reach 1 (a balanced tree) eventually.
    for (uint64_t& v : f) v = v > 0 ? (v + 1) / 2 : 0;
  }
}

// Canonical codes (RFC 1951 3.2.2), bit-reversed for the LSB-first bit stream.
void CanonicalCodes(const uint8_t* lengths, int n, uint16_t* codes) {
  std::array<int, kMaxBits + 2> count{}, next{};
  for (int i = 0; i < n; ++i) ++count[lengths[i]];
  count[0] = 0;
  int code = 0;
  for (int bits = 1; bits <= kMaxBits; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  for (int i = 0; i < n; ++i) {
    const int len = lengths[i];
    if (len == 0) continue;
    int c = next[len]++, r = 0;
    for (int k = 0; k < len; ++k, c >>= 1) r = (r << 1) | (c & 1);
    codes[i] = static_cast<uint16_t>(r);
  }
}

class BitWriter {
 public:
  explicit BitWriter(std::string* out) : out_(out) {}
  void Put(uint32_t value, int bits) {  // bits <= 32
    acc_ |= static_cast<uint64_t>(value) << count_;
    count_ += bits;
    if (count_ >= 32) {
      const char word[4] = {static_cast<char>(acc_), static_cast<char>(acc_ >> 8),
                            static_cast<char>(acc_ >> 16), static_cast<char>(acc_ >> 24)};
      out_->append(word, 4);
      acc_ >>= 32;
      count_ -= 32;
    }
  }
  void AlignToByte() {
    for (; count_ > 0; count_ -= 8, acc_ >>= 8) out_->push_back(static_cast<char>(acc_));
    count_ = 0;
    acc_ = 0;
  }

 private:
  std::string* out_;
  uint64_t acc_ = 0;
  int count_ = 0;
};

// Per-thread scratch of the encoder, reused from frame to frame.
struct DeflateScratch {
  std::vector<uint32_t> symbols;
  std::array<uint32_t, kLitLenCodes> lit_freq{};
  std::array<uint32_t, kDistCodes> dist_freq{};
};

void AddLiteral(DeflateScratch* s, uint8_t c) {
  s->symbols.push_back(LiteralSymbol(c));
  ++s->lit_freq[c];
}

// A match of any length >= 3, split into deflate matches of at most 258 (each >= 3).
void AddMatch(DeflateScratch* s, int length, int distance) {
  while (length > 0) {
    const int l = length <= kMaxMatch               ? length
                  : length - kMaxMatch >= kMinMatch ? kMaxMatch
                                                    : length - kMinMatch;
    const uint32_t sym = MatchSymbol(l, distance);
    s->symbols.push_back(sym);
    ++s->lit_freq[sym & 0x1FF];
    ++s->dist_freq[(sym >> 9) & 0x1F];
    length -= l;
  }
}

// Writes s->symbols as one dynamic-Huffman block and clears them.
void WriteBlock(DeflateScratch* s, bool final, BitWriter* bits) {
  ++s->lit_freq[kEndOfBlock];
  std::array<uint8_t, kLitLenCodes> lit_len{};
  std::array<uint8_t, kDistCodes> dist_len{};
  HuffmanLengths(s->lit_freq.data(), kLitLenCodes, kMaxBits, lit_len.data());
  HuffmanLengths(s->dist_freq.data(), kDistCodes, kMaxBits, dist_len.data());
  int hlit = kLitLenCodes, hdist = kDistCodes;
  while (hlit > 257 && lit_len[hlit - 1] == 0) --hlit;
  while (hdist > 1 && dist_len[hdist - 1] == 0) --hdist;
  // Both tables' lengths as one sequence.
  std::array<uint8_t, kLitLenCodes + kDistCodes> lengths{};
  std::copy(lit_len.begin(), lit_len.begin() + hlit, lengths.begin());
  std::copy(dist_len.begin(), dist_len.begin() + hdist, lengths.begin() + hlit);
  const int total = hlit + hdist;

  // The code lengths, run-length coded (16: repeat the previous 3-6 times, 17: 3-10 zeros,
  // 18: 11-138 zeros); one sequence over both tables, as RFC 1951 allows.
  std::vector<std::pair<uint8_t, uint8_t>> cl;  // (symbol, extra bits value)
  std::array<uint32_t, kCodeLenCodes> cl_freq{};
  for (int i = 0; i < total;) {
    const uint8_t v = lengths[i];
    int run = 1;
    while (i + run < total && lengths[i + run] == v) ++run;
    i += run;
    if (v == 0) {
      while (run >= 11) {
        const int r = std::min(run, 138);
        cl.push_back({18, static_cast<uint8_t>(r - 11)});
        run -= r;
      }
      if (run >= 3) {
        cl.push_back({17, static_cast<uint8_t>(run - 3)});
        run = 0;
      }
    } else {
      cl.push_back({v, 0});
      --run;
      while (run >= 3) {
        const int r = std::min(run, 6);
        cl.push_back({16, static_cast<uint8_t>(r - 3)});
        run -= r;
      }
    }
    for (; run > 0; --run) cl.push_back({v, 0});
  }
  for (const auto& [sym, extra] : cl) ++cl_freq[sym];
  std::array<uint8_t, kCodeLenCodes> cl_len{};
  HuffmanLengths(cl_freq.data(), kCodeLenCodes, kMaxCodeLenBits, cl_len.data());
  std::array<uint16_t, kCodeLenCodes> cl_code{};
  CanonicalCodes(cl_len.data(), kCodeLenCodes, cl_code.data());
  int hclen = kCodeLenCodes;
  while (hclen > 4 && cl_len[kCodeLenOrder[hclen - 1]] == 0) --hclen;

  bits->Put(final ? 1 : 0, 1);
  bits->Put(2, 2);  // BTYPE 10: dynamic Huffman codes
  bits->Put(hlit - 257, 5);
  bits->Put(hdist - 1, 5);
  bits->Put(hclen - 4, 4);
  for (int i = 0; i < hclen; ++i) bits->Put(cl_len[kCodeLenOrder[i]], 3);
  for (const auto& [sym, extra] : cl) {
    bits->Put(cl_code[sym], cl_len[sym]);
    if (sym == 16) bits->Put(extra, 2);
    if (sym == 17) bits->Put(extra, 3);
    if (sym == 18) bits->Put(extra, 7);
  }

  std::array<uint16_t, kLitLenCodes> lit_code{};
  std::array<uint16_t, kDistCodes> dist_code{};
  CanonicalCodes(lit_len.data(), kLitLenCodes, lit_code.data());
  CanonicalCodes(dist_len.data(), kDistCodes, dist_code.data());
  for (const uint32_t sym : s->symbols) {
    const uint32_t ll = sym & 0x1FF;
    if (ll < 256) {
      bits->Put(lit_code[ll], lit_len[ll]);
      continue;
    }
    const int lc = static_cast<int>(ll) - 257, dc = (sym >> 9) & 0x1F;
    bits->Put(lit_code[ll], lit_len[ll]);
    if (kLenExtra[lc] > 0) bits->Put((sym >> 14) & 0x1F, kLenExtra[lc]);
    bits->Put(dist_code[dc], dist_len[dc]);
    if (kDistExtra[dc] > 0) bits->Put(sym >> 19, kDistExtra[dc]);
  }
  bits->Put(lit_code[kEndOfBlock], lit_len[kEndOfBlock]);
  s->symbols.clear();
  s->lit_freq.fill(0);
  s->dist_freq.fill(0);
}

// Length of the common prefix of a[0..n) and b[0..n) (the ranges may overlap).
size_t CommonPrefix(const uint8_t* a, const uint8_t* b, size_t n) {
  size_t i = 0;
  const auto load = [](const uint8_t* p) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
  };
  for (; i + 32 <= n; i += 32) {
    if ((load(a + i) ^ load(b + i)) | (load(a + i + 8) ^ load(b + i + 8)) |
        (load(a + i + 16) ^ load(b + i + 16)) | (load(a + i + 24) ^ load(b + i + 24))) {
      break;
    }
  }
  for (; i + 8 <= n; i += 8) {
    const uint64_t x = load(a + i) ^ load(b + i);
    if (x != 0) {
      if constexpr (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__) {
        return i + static_cast<size_t>(__builtin_ctzll(x)) / 8;
      }
      break;
    }
  }
  for (; i < n; ++i) {
    if (a[i] != b[i]) return i;
  }
  return n;
}

void PutBigEndian32(std::string* out, uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                     static_cast<char>(v >> 8), static_cast<char>(v)};
  out->append(b, 4);
}

void PutChunk(std::string* out, const char* type, const uint8_t* data, uint32_t n) {
  PutBigEndian32(out, n);
  const size_t start = out->size();
  out->append(type, 4);
  if (n > 0) out->append(reinterpret_cast<const char*>(data), n);
  PutBigEndian32(out, Crc32(reinterpret_cast<const uint8_t*>(out->data()) + start, n + 4));
}

// The run-length label-map encoder of png.h, for CV_8UC1 and CV_8UC3 images.
void EncodeRunLengthPng(const cv::Mat& image, std::string* out) {
  const int w = image.cols, h = image.rows, m = image.channels();
  const size_t row_bytes = static_cast<size_t>(w) * m;
  const size_t stride = row_bytes + 1;  // the filter byte, then the row
  const bool row_matches = stride >= kMinMatch && stride <= static_cast<size_t>(kMaxDistance);

  out->clear();
  out->append("\x89PNG\r\n\x1a\n", 8);
  // Width, height, then bit depth 8, RGB (2) or grey (0), deflate, filter method 0 (every
  // row here uses filter None), no interlace.
  uint8_t ihdr[13] = {0, 0, 0, 0, 0, 0, 0, 0, 8, static_cast<uint8_t>(m == 3 ? 2 : 0), 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    ihdr[k] = static_cast<uint8_t>(static_cast<uint32_t>(w) >> (24 - 8 * k));
    ihdr[4 + k] = static_cast<uint8_t>(static_cast<uint32_t>(h) >> (24 - 8 * k));
  }
  PutChunk(out, "IHDR", ihdr, 13);
  const size_t idat = out->size();
  out->append("\0\0\0\0IDAT\x78\x01", 10);  // length (patched below), type, zlib header

  thread_local DeflateScratch scratch;
  DeflateScratch* s = &scratch;
  s->symbols.clear();
  s->lit_freq.fill(0);
  s->dist_freq.fill(0);
  BitWriter bits(out);
  AdlerSums adler;
  adler.a = 1;
  AdlerSums row_sums;  // of the row being coded; a repeated row keeps the previous row's
  const uint8_t* prev = nullptr;
  uint8_t pattern[3];
  for (int y = 0; y < h; ++y) {
    const uint8_t* r = image.ptr<uint8_t>(y);
    if (prev != nullptr && row_matches && std::memcmp(r, prev, row_bytes) == 0) {
      AddMatch(s, static_cast<int>(stride), static_cast<int>(stride));  // filter byte + row
    } else {
      AddLiteral(s, 0);  // filter None; a 0 byte adds nothing to the row's sums
      row_sums = AdlerSums();
      for (int x = 0; x < w;) {
        if (x > 0) {
          // Pixels equal to pixel x - 1: a match at the pixel's distance (m bytes back).
          const size_t off = static_cast<size_t>(x) * m;
          const int run = static_cast<int>(CommonPrefix(r + off, r + off - m, row_bytes - off) / m);
          if (run * m >= kMinMatch) {
            AddMatch(s, run * m, m);
            for (int c = 0; c < m; ++c) pattern[c] = r[off - m + (m == 3 ? 2 - c : c)];
            row_sums.AppendRun(pattern, m, run);
            x += run;
            continue;
          }
        }
        const uint8_t* px = r + static_cast<size_t>(x) * m;
        for (int c = 0; c < m; ++c) {
          const uint8_t v = px[m == 3 ? 2 - c : c];  // BGR -> RGB
          AddLiteral(s, v);
          row_sums.AppendByte(v);
        }
        ++x;
      }
    }
    adler.Append(stride, row_sums.a, row_sums.b);
    prev = r;
    if (s->symbols.size() >= kBlockSymbols) WriteBlock(s, /*final=*/false, &bits);
  }
  WriteBlock(s, /*final=*/true, &bits);
  bits.AlignToByte();
  PutBigEndian32(out, static_cast<uint32_t>(adler.b << 16 | adler.a));
  const uint32_t idat_len = static_cast<uint32_t>(out->size() - idat - 8);
  for (int k = 0; k < 4; ++k) (*out)[idat + k] = static_cast<char>(idat_len >> (24 - 8 * k));
  PutBigEndian32(out,
                 Crc32(reinterpret_cast<const uint8_t*>(out->data()) + idat + 4, idat_len + 4));
  PutChunk(out, "IEND", nullptr, 0);
}

}  // namespace

absl::Status EncodePngTo(const cv::Mat& image, std::string* png, int compression_level) {
  if (image.empty()) return absl::InvalidArgumentError("EncodePng: empty image");
  if (compression_level == kLabelMapPng && image.depth() == CV_8U &&
      (image.channels() == 1 || image.channels() == 3) && image.cols < (1 << 24)) {
    EncodeRunLengthPng(image, png);
    return absl::OkStatus();
  }
  if (compression_level != kLabelMapPng && (compression_level < 0 || compression_level > 9)) {
    return absl::InvalidArgumentError(
        absl::StrCat("EncodePng: compression level ", compression_level, " is not 0-9"));
  }
  std::vector<uchar> buf;
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION,
                                   compression_level == kLabelMapPng ? 1 : compression_level};
  if (!cv::imencode(".png", image, buf, params)) {
    return absl::InternalError("EncodePng: cv::imencode failed");
  }
  png->assign(buf.begin(), buf.end());
  return absl::OkStatus();
}

absl::StatusOr<std::string> EncodePng(const cv::Mat& image, int compression_level) {
  std::string png;
  if (auto s = EncodePngTo(image, &png, compression_level); !s.ok()) return s;
  return png;
}

absl::StatusOr<cv::Mat> DecodePng(const std::string& bytes) {
  std::vector<uchar> buf(bytes.begin(), bytes.end());
  cv::Mat img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  if (img.empty()) return absl::InvalidArgumentError("DecodePng: not a decodable PNG");
  return img;
}

}  // namespace transmomo::render
