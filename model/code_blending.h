// Blending codes: one sequence's motion, body or view code moved toward another's, (1 - w) a +
// w b element by element (the interpolations of the paper's Fig. 1 and of the Decode RPC).
// Plain C++ (no LibTorch), so that the server's plain layers use the model's one definition.
#ifndef TRANSMOMO_MODEL_CODE_BLENDING_H_
#define TRANSMOMO_MODEL_CODE_BLENDING_H_

#include <cstddef>
#include <vector>

namespace transmomo {

// How far each code moves toward the other sequence's, in [0, 1]: 0 keeps the first's.
struct CodeWeights {
  double motion = 0, body = 0, view = 0;
};

// (1 - w) a + w b, computed in double and rounded to float; `a` itself when w is 0 or `b` is
// empty (nothing to blend with). Otherwise `b` has a's size.
inline std::vector<float> BlendCodes(const std::vector<float>& a, const std::vector<float>& b,
                                     double w) {
  std::vector<float> out = a;
  if (w == 0 || b.empty()) return out;
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<float>((1 - w) * a[i] + w * b[i]);
  }
  return out;
}

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_CODE_BLENDING_H_
