// Calibration of the collision model from (Fr, z_stop / D) data (docs/calibration.md): the
// Froude-form constants f'_o, h', z'_1 by nonlinear least squares, as the paper did for its
// glass-bead DEM data (Sect. 3.1, regime II data with 3 < Fr < 10), with their covariance; the
// Eq. 12 scaling constants alpha and eta derived from them for a given material (Sect. 4.1); and
// the other Table 1 laws fitted to the same data and ranked by AIC and BIC.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "regolith/model/drag_law.h"
#include "regolith/model/parameters.h"

namespace regolith::inversion {

struct DepthPoint {
  double froude = 0.0;          // v_c / sqrt(g D)
  double depth_over_d = 0.0;    // z_stop / D
};

struct CalibrationOptions {
  double fr_min = 3.0;          // points with fr_min <= Fr <= fr_max are fitted
  double fr_max = 10.0;
  double mass_kg = 1.0;         // projectile of the data: f'_o and h' are in its units [kg]
  int starts_per_axis = 3;      // multi-start grid (log-spaced) per parameter
  // The fitted points are taken to lie in regime II (paper Sect. 3.1: "assumed to take place
  // completely within regime II"): z'_1 is bounded by the smallest depth fitted. Without the
  // bound, regime II data also admit a regime I reading (z'_1 beyond every depth, friction
  // f'_o / z'_1 per D of depth, z'_1 itself undetermined), often with a smaller sum of squares.
  bool regime2_bound = true;
};

// One least-squares fit. Covariance in the order of `names`, scaled by the residual variance
// s^2 = SSR / (n - k): the points carry no individual sigmas, so s^2 is the noise estimate.
struct LawFitResult {
  std::string law;                      // "sunday2022" or a Table 1 law
  std::vector<std::string> names;       // parameter keys
  std::vector<std::string> units;
  std::vector<double> values;
  std::vector<std::vector<double>> covariance;
  bool covariance_ok = false;           // false: Jacobian rank-deficient at the optimum
  int points = 0;
  double ssr = 0.0;                     // sum of squared residuals [D^2]
  double residual_sigma = 0.0;          // sqrt(SSR / (n - k)) [D]
  double aic = 0.0;                     // n ln(SSR / n) + 2 k
  double bic = 0.0;                     // n ln(SSR / n) + k ln n
  int local_minima = 0;                 // distinct local minima the multi-start found
  bool converged = false;
  std::string method;
  std::string note;                     // why a law could not be fitted, or empty
};

// The points inside [fr_min, fr_max]. Throws std::invalid_argument (naming the range) when fewer
// than 4 remain or a point is not finite and positive.
std::vector<DepthPoint> select_points(const std::vector<DepthPoint>& data,
                                      const CalibrationOptions& opt);

// f'_o [kg], h' [kg], z'_1 of Eq. 7-8 (the full model, regime I and II, so that a --fr-range
// reaching into regime I is fitted with the right branch), by an NLopt multi-start (BOBYQA in
// log parameters from a log-spaced grid) polished by Ceres (Levenberg-Marquardt), with the
// Ceres covariance.
LawFitResult fit_eq12(const std::vector<DepthPoint>& data, const CalibrationOptions& opt);

// The fitted constants as a FitConstants (values of fit_eq12 in their order).
model::FitConstants fit_constants(const LawFitResult& eq12);

// alpha, eta (paper Eqs. 10-11 solved for them) and z1' from the fit, for the projectile and the
// material the data belong to, with their covariance propagated by the Jacobian of that map
// (exact here: alpha is linear in f'_o / z'_1, eta in h').
model::ScalingConstantsWithCovariance derive_scaling(const LawFitResult& eq12,
                                                     const model::Projectile& p,
                                                     const model::Material& m);

// Every Table 1 law with its parameters fitted (in log space, so they stay positive) to the same
// points, at the projectile, material and gravity given (the depths are compared as z_stop / D
// at v = Fr sqrt(g D)). A law whose depth has no closed form or which cannot reach the data is
// returned with converged = false and a note.
std::vector<LawFitResult> fit_table1_laws(const std::vector<DepthPoint>& data,
                                          const CalibrationOptions& opt,
                                          const model::LawContext& ctx);

// Sorts by AIC, best first (laws that did not converge last).
void rank_by_aic(std::vector<LawFitResult>& fits);

}  // namespace regolith::inversion
