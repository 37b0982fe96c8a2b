// Observation errors that are a Gaussian plus one or two uniform terms: e = g + sum_j a_j d_j,
// g ~ N(0, S_g), d_j uniform on [-h_j, h_j]. A trace's onset and arrest are such terms: a sharp
// step is equally likely anywhere inside the sample interval it falls in, so its timing error is
// uniform, and it moves the depth, the duration and the speed together (a_j). A Gaussian of the
// same covariance has heavier tails than this sum: intervals from it come out too wide at 95 %
// and too narrow at 68 % once the uniform part is a large share of the variance
// (docs/telemetry.md, "End-to-end calibration").
//
// The exact log-likelihood is log N(e; S_g) + log F(b), b = A^T S_g^-1 e, with
// F(b) = E_d[exp(b.d - d.M d / 2)], M = A^T S_g^-1 A, the mean over the uniform box; it is
// returned as the correction to the Gaussian of the full covariance S = S_g + A diag(h^2/3) A^T,
// which the least-squares residuals keep.
#pragma once

#include <vector>

namespace regolith::inversion {

struct UniformError {
  double half_width = 0.0;   // h: the error's own unit (s for a timing)
  // What one unit of it adds to each observed error, in the order the caller's full covariance
  // uses (e.g. depth [m/s], duration [s/s], speed [m/s^2]).
  std::vector<double> coefficients;
};

class UniformErrorCorrection {
 public:
  UniformErrorCorrection() = default;
  // `full_covariance` (k x k, row-major) includes the uniform terms' variances h^2/3 a a^T. At
  // most two terms. If the Gaussian rest is not positive definite (a covariance floored or
  // shrunk after the fact can leave less than the uniform terms need), the correction is
  // disabled: active() is false and the full Gaussian stands.
  UniformErrorCorrection(const std::vector<double>& full_covariance, int k,
                         std::vector<UniformError> terms);

  bool active() const { return m_ > 0; }
  // log of the exact likelihood less log N(e; S) for the error vector e (k values), both with
  // their normalizations: 0 where the uniform terms vanish.
  double operator()(const double* e) const;

 private:
  double log_box_mean(const double* b) const;   // log F(b)

  int k_ = 0, m_ = 0;
  std::vector<double> p_;       // S_g^-1 - S^-1, k x k
  std::vector<double> bmat_;    // A^T S_g^-1, m x k
  double mm_[2][2] = {{0, 0}, {0, 0}};   // M
  double h_[2] = {0, 0};
  double log_det_ratio_ = 0.0;  // (log det S - log det S_g) / 2
};

}  // namespace regolith::inversion
