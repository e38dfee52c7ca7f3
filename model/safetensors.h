// Reading and writing the safetensors format (https://github.com/huggingface/safetensors):
// an 8-byte little-endian header length N, N bytes of JSON
// {"name": {"dtype": "F32", "shape": [...], "data_offsets": [begin, end]}, ...,
//  "__metadata__": {"key": "value"}}, then the raw little-endian tensor bytes.
// It does not depend on the LibTorch version, unlike torch::save archives.
#ifndef TRANSMOMO_MODEL_SAFETENSORS_H_
#define TRANSMOMO_MODEL_SAFETENSORS_H_

#include <map>
#include <string>

#include <torch/torch.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace transmomo {

struct TensorFile {
  std::map<std::string, torch::Tensor> tensors;       // CPU tensors (F32, F64, I64, I32, U8)
  std::map<std::string, std::string> metadata;        // free-form string pairs
};

// Serializes to bytes (for tests and in-memory use).
absl::StatusOr<std::string> EncodeSafetensors(const TensorFile& file);
absl::StatusOr<TensorFile> DecodeSafetensors(const std::string& bytes);

// Writes atomically: to `path`.tmp, flushed and fsync'ed, then renamed over `path`, so a crash
// never leaves a half-written file under `path`.
absl::Status WriteSafetensors(const std::string& path, const TensorFile& file);
absl::StatusOr<TensorFile> ReadSafetensors(const std::string& path);

// Writes bytes to `path` atomically (temp file, fsync, rename). Shared by every writer that
// must never leave a partial file behind.
absl::Status WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_SAFETENSORS_H_
