// The weighted Whittaker smoother (Whittaker 1923; Eilers 2003, "A perfect smoother") of a
// track y [n] with weights w [n] >= 0: the z [n] minimizing
//   sum_t w_t (y_t - z_t)^2 + sum_r lambda_r (D z)_r^2,
// D the differences of `order` (2: second differences), each difference weighed by the lambda
// of its centre frame. Points of weight 0 are interpolated (order 2: as a cubic spline would);
// larger lambdas smooth more (order 2: a low-pass of half-power frequency about lambda^(-1/4)
// radians per frame). The normal equations (W + D' diag(lambda) D) z = W y are banded: O(n).
// Plain C++, doubles.
#ifndef TRANSMOMO_MODEL_WHITTAKER_H_
#define TRANSMOMO_MODEL_WHITTAKER_H_

#include <cstdint>
#include <vector>

namespace transmomo {

// Order 2, factored once for given weights and lambdas: Smooth() then costs O(n) per track, so
// the x and y of a joint (or every joint of a clip with the same weights) share one
// factorization. Needs at least two positive weights where n > 2 (else the interpolation is
// undetermined and the result meaningless, though finite).
class WhittakerSmoother {
 public:
  WhittakerSmoother() = default;
  // Factor(w, n, lambda_per_frame, lambda).
  WhittakerSmoother(const double* w, int64_t n, const double* lambda_per_frame, double lambda) {
    Factor(w, n, lambda_per_frame, lambda);
  }
  // w [n]; lambda [n] per frame, or a single lambda for all. Reuses the storage of an earlier
  // factorization.
  void Factor(const double* w, int64_t n, const double* lambda_per_frame, double lambda);
  // z [n] of y [n] (z may not alias y).
  void Smooth(const double* y, double* z) const;
  // Two tracks at once (their solves interleaved: about the time of one).
  void Smooth(const double* y0, const double* y1, double* z0, double* z1) const;

 private:
  int64_t n_ = 0;
  // W, and A = L D L' with L unit lower triangular: its two subdiagonals l1 (i, i-1) and
  // l2 (i, i-2), and 1 / D.
  std::vector<double> w_, l1_, l2_, inv_d_;
};

// Any order (1 to 4), one track: the reference the factored smoother is tested against, and
// for callers of other orders. O(n order^2).
std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w,
                                    const std::vector<double>& lambda, int order = 2);
std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w,
                                    double lambda, int order = 2);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_WHITTAKER_H_
