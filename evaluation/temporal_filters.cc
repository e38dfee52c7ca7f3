// Savitzky-Golay and One-Euro filters; see temporal_filters.h.
#include "evaluation/temporal_filters.h"

#include <algorithm>
#include <cmath>

namespace transmomo {
namespace {

// Weights [window] of the least-squares polynomial of `order` through positions 0..window-1,
// evaluated at `at`.
std::vector<double> PolynomialWeights(int64_t window, int64_t order, double at) {
  auto v = torch::empty({window, order + 1}, torch::kFloat64);
  for (int64_t i = 0; i < window; ++i)
    for (int64_t k = 0; k <= order; ++k) v[i][k] = std::pow(static_cast<double>(i), k);
  auto e = torch::empty({1, order + 1}, torch::kFloat64);
  for (int64_t k = 0; k <= order; ++k) e[0][k] = std::pow(at, k);
  auto w = torch::matmul(torch::matmul(e, torch::inverse(torch::matmul(v.t(), v))), v.t());
  w = w.contiguous();
  return std::vector<double>(w.data_ptr<double>(), w.data_ptr<double>() + window);
}

}  // namespace

torch::Tensor SavitzkyGolay(const torch::Tensor& joints, int64_t window, int64_t order) {
  const int64_t t = joints.size(0);
  window = std::min(window, t % 2 == 1 ? t : t - 1);
  order = std::min(order, window - 1);
  if (window < 3) return joints;
  auto x = joints.reshape({t, -1}).to(torch::kFloat64).contiguous();
  auto out = torch::empty_like(x);
  const int64_t width = x.size(1), half = window / 2;
  const double* in = x.data_ptr<double>();
  double* o = out.data_ptr<double>();
  auto apply = [&](int64_t start, const std::vector<double>& w, int64_t frame) {
    for (int64_t c = 0; c < width; ++c) {
      double s = 0;
      for (int64_t i = 0; i < window; ++i) s += w[i] * in[(start + i) * width + c];
      o[frame * width + c] = s;
    }
  };
  const auto centre = PolynomialWeights(window, order, static_cast<double>(half));
  for (int64_t f = half; f + half < t; ++f) apply(f - half, centre, f);
  for (int64_t f = 0; f < half; ++f) {
    apply(0, PolynomialWeights(window, order, static_cast<double>(f)), f);
    apply(t - window, PolynomialWeights(window, order, static_cast<double>(window - half + f)),
          t - half + f);
  }
  return out.to(joints.scalar_type()).view(joints.sizes());
}

torch::Tensor OneEuro(const torch::Tensor& joints, double height, const OneEuroOptions& options) {
  const int64_t t = joints.size(0);
  const double scale = options.pixels_per_height / std::max(height, 1e-9);
  auto x = (joints.reshape({t, -1}).to(torch::kFloat64) * scale).contiguous();
  auto out = x.clone();
  const int64_t width = x.size(1);
  const double* in = x.data_ptr<double>();
  double* o = out.data_ptr<double>();
  auto alpha = [&](double cutoff) {
    return 1.0 / (1.0 + options.fps / (2 * 3.14159265358979323846 * cutoff));
  };
  const double a_d = alpha(options.d_cutoff);
  for (int64_t c = 0; c < width; ++c) {
    double prev = in[c], speed = 0;
    for (int64_t f = 1; f < t; ++f) {
      const double value = in[f * width + c];
      speed = a_d * (value - prev) * options.fps + (1 - a_d) * speed;
      const double a = alpha(options.min_cutoff + options.beta * std::abs(speed));
      prev = a * value + (1 - a) * prev;
      o[f * width + c] = prev;
    }
  }
  return (out / scale).to(joints.scalar_type()).view(joints.sizes());
}

}  // namespace transmomo
