// The joint posterior of the free material parameters and every nuisance parameter, for one or
// several impacts on the same surface (a "site"). This is the one posterior all three methods
// work on: the grid integrates the nuisances out, the ensemble sampler walks them, least squares
// maximizes over them (docs/inversion.md).
//
// Coordinates: the free parameters in their own units (friction angle in degrees, bulk density in
// kg/m^3), each nuisance standardized, u = (value - mean) / sigma, so that its prior is N(0, 1)
// (truncated to the physical range) and every coordinate has a scale the samplers can use.
// Correlated constants (alpha, eta, z1' with a covariance) are standardized through the Cholesky
// factor of their covariance: (alpha, eta, z1') = mean + L u.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/uniform_errors.h"
#include "regolith/model/parameters.h"

namespace regolith::inversion {

enum class FreeSet { friction_angle, bulk_density, both };
const char* free_set_name(FreeSet f);   // "friction-angle", "bulk-density", "both"

// A Gaussian quantity; sigma 0 means exactly known.
struct Measured {
  double value = 0.0;
  double sigma = 0.0;
};

// Correlation coefficients of one impact's observation errors: depth, duration and speed, as a
// trace measures them (they share the onset's timing, the bias estimate and the noise's walk).
// The sigmas are the impact's obs.depth_sigma_m, obs.duration_sigma_s and velocity_mps.sigma.
// With a speed sigma, the speed's prior N(velocity, sigma) is the measurement's own and the
// depth and duration are compared with the model through their Gaussian conditional on the
// speed's error, so that no error is counted twice (docs/telemetry.md,
// "--invert"). All zero: independent, as `regolith invert` takes them.
struct ErrorCorrelation {
  double depth_duration = 0.0;
  double depth_velocity = 0.0;
  double duration_velocity = 0.0;
};

// One impact: its projectile, speed and what was observed.
struct Impact {
  std::string label;                          // for messages ("row 3", "impact 1")
  Measured mass_kg;
  Measured diameter_m;
  std::optional<double> area_m2;              // explicit cross-section (else a sphere's)
  std::optional<double> projectile_density_kgpm3;   // explicit rho_p (else m / sphere volume)
  Measured velocity_mps;
  Observation obs;
  ErrorCorrelation correlation;               // of the errors of obs and velocity_mps
  // Errors of obs and velocity_mps that are uniform, not Gaussian (a trace's onset and arrest
  // fall anywhere inside a sample interval), coefficients {depth, duration, speed}; their
  // variances are inside the sigmas and correlations above. The posterior's density (the grids'
  // quadrature, the sampler) takes them exactly; least squares and the consistency check keep
  // the Gaussian of the sigmas (uniform_errors.h).
  std::vector<UniformError> uniform_errors;
};

struct SiteProblem {
  FreeSet solve_for = FreeSet::friction_angle;
  Prior friction_angle_prior{10.0, 60.0};     // deg, used when the angle is free
  Prior bulk_density_prior{300.0, 3500.0};    // kg/m^3, used when the density is free
  Measured friction_angle_deg;                // the known angle when only the density is free
  Measured bulk_density_kgpm3;                // the known density when only the angle is free
  Measured gravity_mps2;
  model::ScalingConstantsWithCovariance constants;
  std::vector<Impact> impacts;                // at least one
};

// What a coordinate is, for names in output and samples files.
struct Coordinate {
  std::string name;     // "friction_angle_deg", "bulk_density_kgpm3", "u_velocity[0]", ...
  double lo = 0.0;      // bounds of the coordinate (free: the prior; nuisance: -inf, +inf)
  double hi = 0.0;
};

class JointModel {
 public:
  // Throws std::invalid_argument for a problem the model cannot be built from (no impacts, a
  // covariance that is not positive semi-definite, ...).
  explicit JointModel(SiteProblem p);

  const SiteProblem& problem() const { return p_; }
  int dimension() const { return static_cast<int>(coords_.size()); }
  int free_dimension() const { return n_free_; }
  int nuisance_dimension() const { return dimension() - n_free_; }
  const std::vector<Coordinate>& coordinates() const { return coords_; }

  // Residuals r such that log posterior = -|r|^2 / 2 + const inside the prior: one per nuisance
  // (its u) and one per observed quantity ((model - obs) / sigma). False, with r untouched beyond
  // what was written, where the posterior is zero: outside the prior, a nuisance outside its
  // physical range, or a parameter set that does not arrest the projectile.
  int residual_count() const { return n_residuals_; }
  bool residuals(const double* theta, double* r) const;
  // The same, and the exact log-likelihood less the Gaussian one of the residuals (the impacts'
  // uniform errors; 0 without any): log density = -|r|^2 / 2 + *log_correction.
  bool residuals(const double* theta, double* r, double* log_correction) const;

  // log posterior up to a constant; -inf where residuals() is false.
  double log_density(const double* theta) const;
  // log likelihood (observations only, nuisance prior terms excluded); -inf as above.
  double log_likelihood(const double* theta) const;

  // Noise-free forward model of impact i at coordinates theta: depth [m] and duration to v* <
  // 1e-2 [s]; +inf when it does not arrest.
  struct Forward {
    double depth_m = 0.0;
    double duration_s = 0.0;
  };
  Forward forward(const double* theta, std::size_t impact) const;

  // The free parameters' values in a coordinate vector: friction angle [deg], bulk density
  // [kg/m^3] (the known one filled in from its nuisance when only one is free).
  void material(const double* theta, double& friction_angle_deg, double& bulk_density_kgpm3) const;

  // Observation chi^2 of impact i alone (depth and duration terms, no prior terms); false where
  // the posterior is zero as for residuals(). With log_correction, also the impact's exact
  // log-likelihood less its Gaussian one (uniform errors; 0 without any).
  bool impact_chi2(const double* theta, std::size_t i, double& chi2,
                   double* log_correction = nullptr) const;

  // Coordinate indices of the nuisances every impact shares (known property, gravity,
  // constants), and of impact i's own (velocity, mass, diameter): given the shared ones, the
  // impacts are independent, which the grid uses to integrate them one impact at a time.
  std::vector<int> shared_nuisances() const;
  std::vector<int> impact_nuisances(std::size_t i) const;

  long evaluations() const { return evaluations_; }

 private:
  struct Slot {   // where a nuisance sits in theta; -1 when it is exact
    int index = -1;
  };
  struct ImpactSlots {
    Slot mass, diameter, velocity;
  };
  // Whitening of one impact's observation residuals given its speed nuisance u: depth and
  // duration residuals less rho sigma u, over their conditional sigmas, then decorrelated.
  struct Whitening {
    double z_shift = 0.0, t_shift = 0.0;   // rho_zv sigma_z, rho_tv sigma_t (per unit u)
    double z_sd = 1.0, t_sd = 1.0;         // conditional sigmas given u
    double rho = 0.0, rho_c = 1.0;         // conditional depth-duration correlation, sqrt(1 - rho^2)
  };
  // The observation residuals of impact i (one, or two with a duration) from the model's depth
  // and duration at theta.
  void observation_residuals(const double* theta, std::size_t i, double z, double t,
                             double* r) const;
  // Throws std::invalid_argument for correlations that are not a valid correlation matrix.
  static Whitening whitening_of(const Impact& im, bool speed_nuisance);
  static UniformErrorCorrection uniform_correction(const Impact& im, bool speed_nuisance);
  bool physical(const double* theta, std::size_t i, model::ScaledDrag& d, double& fr,
                double& time_scale_s) const;
  // Impact i's uniform-error correction at its model depth z and duration t.
  double uniform_term(const double* theta, std::size_t i, double z, double t) const;

  SiteProblem p_;
  int n_free_ = 1;
  int n_residuals_ = 0;
  std::vector<Coordinate> coords_;
  Slot property_, gravity_;
  int constants_first_ = -1;                 // first of the constants' u, or -1
  int constants_count_ = 0;
  std::vector<int> constants_axes_;          // which of alpha, eta, z1' each u drives
  double chol_[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};   // Cholesky factor of the covariance
  std::vector<ImpactSlots> slots_;
  std::vector<Whitening> whitening_;
  std::vector<UniformErrorCorrection> uniform_;   // per impact; inactive without uniform errors
  mutable long evaluations_ = 0;
};

}  // namespace regolith::inversion
