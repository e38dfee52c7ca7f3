// SplitMix64 dropout masks; see fast_dropout.h.
#include "model/fast_dropout.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>

namespace transmomo {
namespace {

uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint64_t DrawSeed() {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  return gen.get<at::CPUGeneratorImpl>()->random64();
}

}  // namespace

torch::Tensor FastDropout(const torch::Tensor& x, double p) {
  TORCH_CHECK(p >= 0 && p < 1, "FastDropout: p must lie in [0, 1), got ", p);
  TORCH_CHECK(x.scalar_type() == torch::kFloat32, "FastDropout: float tensors only");
  if (p == 0) return x;
  const uint64_t seed = DrawSeed();
  auto mask = torch::empty(x.sizes(), torch::TensorOptions().dtype(torch::kFloat32));
  float* m = mask.data_ptr<float>();
  const int64_t n = mask.numel();
  const uint32_t threshold = static_cast<uint32_t>(std::lround(p * 65536.0));
  const float keep = static_cast<float>(1.0 / (1.0 - p));
  constexpr int64_t kChunk = int64_t{1} << 16;
  at::parallel_for(0, (n + kChunk - 1) / kChunk, 1, [&](int64_t first, int64_t last) {
    for (int64_t c = first; c < last; ++c) {
      uint64_t state = seed ^ (0xD1B54A32D192ED03ULL * static_cast<uint64_t>(c + 1));
      const int64_t begin = c * kChunk, end = std::min(n, begin + kChunk);
      for (int64_t i = begin; i < end; i += 4) {
        const uint64_t r = SplitMix64(&state);
        for (int k = 0; k < 4 && i + k < end; ++k) {
          m[i + k] = ((r >> (16 * k)) & 0xFFFF) < threshold ? 0.0f : keep;
        }
      }
    }
  });
  return x * mask;
}

}  // namespace transmomo
