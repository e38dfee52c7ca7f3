// safetensors encoding/decoding with full validation; see safetensors.h.
#include "model/safetensors.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"

namespace transmomo {
namespace {

constexpr uint64_t kMaxHeaderBytes = 100u << 20;

struct DtypeInfo {
  const char* name;
  torch::ScalarType type;
  size_t bytes;
};
constexpr DtypeInfo kDtypes[] = {{"F32", torch::kFloat32, 4}, {"F64", torch::kFloat64, 8},
                                 {"I64", torch::kInt64, 8},   {"I32", torch::kInt32, 4},
                                 {"U8", torch::kUInt8, 1}};

const DtypeInfo* FindDtype(torch::ScalarType t) {
  for (const auto& d : kDtypes) if (d.type == t) return &d;
  return nullptr;
}
const DtypeInfo* FindDtype(const std::string& name) {
  for (const auto& d : kDtypes) if (name == d.name) return &d;
  return nullptr;
}

}  // namespace

absl::StatusOr<std::string> EncodeSafetensors(const TensorFile& file) {
  nlohmann::json header = nlohmann::json::object();
  std::string data;
  for (const auto& [name, tensor] : file.tensors) {
    if (name == "__metadata__") return absl::InvalidArgumentError("reserved tensor name");
    const DtypeInfo* dtype = FindDtype(tensor.scalar_type());
    if (dtype == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("tensor '", name, "' has an unsupported dtype ",
                       std::string(c10::toString(tensor.scalar_type()))));
    }
    auto t = tensor.detach().to(torch::kCPU).contiguous();
    const size_t begin = data.size();
    data.append(static_cast<const char*>(t.data_ptr()), t.numel() * dtype->bytes);
    header[name] = {{"dtype", dtype->name},
                    {"shape", t.sizes().vec()},
                    {"data_offsets", {begin, data.size()}}};
  }
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  std::string json = header.dump();
  while (json.size() % 8 != 0) json.push_back(' ');  // keep the data 8-byte aligned
  std::string out(8, '\0');
  uint64_t n = json.size();
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((n >> (8 * i)) & 0xff);
  out += json;
  out += data;
  return out;
}

absl::StatusOr<TensorFile> DecodeSafetensors(const std::string& bytes) {
  if (bytes.size() < 8) {
    return absl::DataLossError(
        absl::StrCat("not a safetensors file: ", bytes.size(), " bytes, need at least 8"));
  }
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<uint64_t>(static_cast<uint8_t>(bytes[i])) << (8 * i);
  if (n > kMaxHeaderBytes || n > bytes.size() - 8) {
    return absl::DataLossError(absl::StrCat("corrupt safetensors header: it claims ", n,
                                            " bytes but the file has ", bytes.size() - 8,
                                            " after the length field"));
  }
  nlohmann::json header = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + n,
                                                /*cb=*/nullptr, /*allow_exceptions=*/false);
  if (header.is_discarded() || !header.is_object()) {
    return absl::DataLossError("corrupt safetensors header: not a JSON object");
  }
  const size_t data_begin = 8 + n;
  const size_t data_size = bytes.size() - data_begin;
  TensorFile file;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) return absl::DataLossError("__metadata__ is not an object");
      for (const auto& [k, v] : entry.items()) {
        if (!v.is_string()) return absl::DataLossError("__metadata__ values must be strings");
        file.metadata[k] = v.get<std::string>();
      }
      continue;
    }
    if (!entry.is_object() || !entry.contains("dtype") || !entry.contains("shape") ||
        !entry.contains("data_offsets") || !entry["dtype"].is_string() ||
        !entry["shape"].is_array() || !entry["data_offsets"].is_array() ||
        entry["data_offsets"].size() != 2) {
      return absl::DataLossError(absl::StrCat("tensor '", name, "': malformed header entry"));
    }
    const DtypeInfo* dtype = FindDtype(entry["dtype"].get<std::string>());
    if (dtype == nullptr) {
      return absl::DataLossError(absl::StrCat("tensor '", name, "': unsupported dtype ",
                                              entry["dtype"].get<std::string>()));
    }
    std::vector<int64_t> shape;
    uint64_t numel = 1;
    for (const auto& d : entry["shape"]) {
      if (!d.is_number_unsigned()) {
        return absl::DataLossError(absl::StrCat("tensor '", name, "': bad shape"));
      }
      shape.push_back(d.get<int64_t>());
      numel *= d.get<uint64_t>();
    }
    const auto& off = entry["data_offsets"];
    if (!off[0].is_number_unsigned() || !off[1].is_number_unsigned()) {
      return absl::DataLossError(absl::StrCat("tensor '", name, "': bad data_offsets"));
    }
    const uint64_t begin = off[0].get<uint64_t>(), end = off[1].get<uint64_t>();
    if (begin > end || end > data_size) {
      return absl::DataLossError(absl::StrCat("tensor '", name, "': data_offsets [", begin, ", ",
                                              end, ") outside the ", data_size,
                                              "-byte data section (file truncated?)"));
    }
    if (end - begin != numel * dtype->bytes) {
      return absl::DataLossError(absl::StrCat("tensor '", name, "': ", end - begin,
                                              " bytes do not match its shape and dtype (",
                                              numel * dtype->bytes, " expected)"));
    }
    auto t = torch::empty(shape, torch::TensorOptions().dtype(dtype->type));
    std::memcpy(t.data_ptr(), bytes.data() + data_begin + begin, end - begin);
    file.tensors.emplace(name, std::move(t));
  }
  return file;
}

absl::Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = absl::StrCat(path, ".tmp.", ::getpid());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    return absl::UnavailableError(absl::StrCat("cannot create ", tmp, ": ", std::strerror(errno)));
  }
  size_t written = 0;
  while (written < bytes.size()) {
    ssize_t w = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return absl::UnavailableError(absl::StrCat("cannot write ", tmp, ": ", std::strerror(err)));
    }
    written += static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return absl::UnavailableError(absl::StrCat("cannot flush ", tmp, ": ", std::strerror(err)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return absl::UnavailableError(
        absl::StrCat("cannot rename ", tmp, " to ", path, ": ", std::strerror(err)));
  }
  return absl::OkStatus();
}

absl::Status WriteSafetensors(const std::string& path, const TensorFile& file) {
  auto bytes = EncodeSafetensors(file);
  if (!bytes.ok()) return bytes.status();
  return WriteFileAtomically(path, *bytes);
}

absl::StatusOr<TensorFile> ReadSafetensors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open ", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  auto file = DecodeSafetensors(ss.str());
  if (!file.ok()) {
    return absl::Status(file.status().code(), absl::StrCat(path, ": ", file.status().message()));
  }
  return file;
}

}  // namespace transmomo
