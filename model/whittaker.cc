// The Whittaker smoother; see whittaker.h.
#include "model/whittaker.h"

#include <algorithm>
#include <cmath>

namespace transmomo {

void WhittakerSmoother::Factor(const double* w, int64_t n, const double* lambda_per_frame,
                               double lambda) {
  n_ = n;
  w_.assign(w, w + n);
  l1_.resize(n);
  l2_.resize(n);
  inv_d_.resize(n);
  if (n <= 2) return;
  // A = W + D' diag(lambda) D is pentadiagonal. Row r of D is (1, -2, 1) at r .. r + 2, weighed
  // by the lambda of its centre c = r + 1 in [1, n - 2]; with L(c) that lambda (0 outside):
  //   A(i, i) = w_i + L(i-1) + 4 L(i) + L(i+1), A(i, i+1) = -2 (L(i) + L(i+1)),
  //   A(i, i+2) = L(i+1).
  auto at = [&](int64_t c) {
    return c < 1 || c > n - 2 ? 0.0 : (lambda_per_frame != nullptr ? lambda_per_frame[c] : lambda);
  };
  // A = L D L' (no square roots): L(i, i-2) = A(i-2, i) / D(i-2);
  // L(i, i-1) = (A(i-1, i) - L(i, i-2) D(i-2) L(i-1, i-2)) / D(i-1);
  // D(i) = A(i, i) - L(i, i-1)^2 D(i-1) - L(i, i-2)^2 D(i-2).
  double d1 = 0, d2 = 0;                    // D(i-1), D(i-2)
  double lm1 = 0, l0 = at(0), lp1 = at(1);  // L(i-1), L(i), L(i+1)
  double inv1 = 0, inv2 = 0, prev_l1 = 0;   // 1 / D(i-1), 1 / D(i-2), L(i-1, i-2)
  for (int64_t i = 0; i < n; ++i) {
    const double li2 = lm1 * inv2;                                     // A(i-2, i) = L(i-1)
    const double li1 = (-2 * (lm1 + l0) - li2 * d2 * prev_l1) * inv1;  // A(i-1, i)
    const double di =
        std::max(w[i] + 1e-12 + lm1 + 4 * l0 + lp1 - li1 * li1 * d1 - li2 * li2 * d2, 1e-12);
    l1_[i] = li1;
    l2_[i] = li2;
    inv_d_[i] = 1.0 / di;
    prev_l1 = li1;
    d2 = d1;
    d1 = di;
    inv2 = inv1;
    inv1 = inv_d_[i];
    lm1 = l0;
    l0 = lp1;
    lp1 = at(i + 2);
  }
}

void WhittakerSmoother::Smooth(const double* y, double* z) const {
  const int64_t n = n_;
  if (n <= 2) {
    std::copy(y, y + n, z);
    return;
  }
  z[0] = w_[0] * y[0];  // L u = W y
  z[1] = w_[1] * y[1] - l1_[1] * z[0];
  for (int64_t i = 2; i < n; ++i) z[i] = w_[i] * y[i] - l1_[i] * z[i - 1] - l2_[i] * z[i - 2];
  for (int64_t i = 0; i < n; ++i) z[i] *= inv_d_[i];  // D v = u
  // L' z = v
  z[n - 2] -= l1_[n - 1] * z[n - 1];
  for (int64_t i = n - 3; i >= 0; --i) z[i] -= l1_[i + 1] * z[i + 1] + l2_[i + 2] * z[i + 2];
}

void WhittakerSmoother::Smooth(const double* y0, const double* y1, double* z0, double* z1) const {
  const int64_t n = n_;
  if (n <= 2) {
    std::copy(y0, y0 + n, z0);
    std::copy(y1, y1 + n, z1);
    return;
  }
  const double* w = w_.data();
  const double* l1 = l1_.data();
  const double* l2 = l2_.data();
  const double* inv = inv_d_.data();
  z0[0] = w[0] * y0[0];
  z1[0] = w[0] * y1[0];
  z0[1] = w[1] * y0[1] - l1[1] * z0[0];
  z1[1] = w[1] * y1[1] - l1[1] * z1[0];
  for (int64_t i = 2; i < n; ++i) {
    z0[i] = w[i] * y0[i] - l1[i] * z0[i - 1] - l2[i] * z0[i - 2];
    z1[i] = w[i] * y1[i] - l1[i] * z1[i - 1] - l2[i] * z1[i - 2];
  }
  for (int64_t i = 0; i < n; ++i) {
    z0[i] *= inv[i];
    z1[i] *= inv[i];
  }
  z0[n - 2] -= l1[n - 1] * z0[n - 1];
  z1[n - 2] -= l1[n - 1] * z1[n - 1];
  for (int64_t i = n - 3; i >= 0; --i) {
    z0[i] -= l1[i + 1] * z0[i + 1] + l2[i + 2] * z0[i + 2];
    z1[i] -= l1[i + 1] * z1[i + 1] + l2[i + 2] * z1[i + 2];
  }
}

std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w,
                                    double lambda, int order) {
  return WhittakerSmooth(y, w, std::vector<double>(y.size(), lambda), order);
}

std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w,
                                    const std::vector<double>& lambda, int order) {
  const int64_t n = static_cast<int64_t>(y.size());
  const int p = order;
  if (n <= p) return y;
  // The difference operator's coefficients: binomial with alternating signs.
  std::vector<double> c(p + 1);
  for (int k = 0; k <= p; ++k) {
    double binomial = 1;
    for (int i = 0; i < k; ++i) binomial = binomial * (p - i) / (i + 1);
    c[k] = ((p - k) % 2 ? -1.0 : 1.0) * binomial;
  }
  // A = W + D' diag(lambda) D, symmetric with p bands: band[k][i] = A(i, i + k).
  std::vector<std::vector<double>> band(p + 1, std::vector<double>(n, 0.0));
  std::vector<double> b(n);
  for (int64_t i = 0; i < n; ++i) {
    band[0][i] = w[i] + 1e-12;
    b[i] = w[i] * y[i];
  }
  for (int64_t r = 0; r + p < n; ++r) {
    // Row r of D covers points r .. r + p; its weight is lambda at its centre.
    const double l = lambda[r + p / 2];
    for (int a = 0; a <= p; ++a)
      for (int k = 0; a + k <= p; ++k) band[k][r + a] += l * c[a] * c[a + k];
  }
  // Banded Cholesky A = L L': low[k][i] = L(i, i - k).
  std::vector<std::vector<double>> low(p + 1, std::vector<double>(n, 0.0));
  for (int64_t i = 0; i < n; ++i) {
    for (int k = std::min<int64_t>(p, i); k >= 1; --k) {
      const int64_t j = i - k;  // L(i, j) = (A(j, i) - sum_m L(i, m) L(j, m)) / L(j, j)
      double sum = band[k][j];
      for (int m = k + 1; m <= p && i - m >= 0; ++m) sum -= low[m][i] * low[m - k][j];
      low[k][i] = sum / low[0][j];
    }
    double d = band[0][i];
    for (int k = 1; k <= p && k <= i; ++k) d -= low[k][i] * low[k][i];
    low[0][i] = std::sqrt(std::max(d, 1e-12));
  }
  std::vector<double> z(n);
  for (int64_t i = 0; i < n; ++i) {  // L u = b
    double sum = b[i];
    for (int k = 1; k <= p && k <= i; ++k) sum -= low[k][i] * z[i - k];
    z[i] = sum / low[0][i];
  }
  for (int64_t i = n - 1; i >= 0; --i) {  // L' z = u
    double sum = z[i];
    for (int k = 1; k <= p && i + k < n; ++k) sum -= low[k][i + k] * z[i + k];
    z[i] = sum / low[0][i];
  }
  return z;
}

}  // namespace transmomo
