#include "regolith/inversion/joint_model.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double at(const double* theta, int index, double mean, double sigma) {
  return index < 0 ? mean : mean + sigma * theta[index];
}
}  // namespace

const char* free_set_name(FreeSet f) {
  switch (f) {
    case FreeSet::friction_angle: return "friction-angle";
    case FreeSet::bulk_density: return "bulk-density";
    case FreeSet::both: return "both";
  }
  return "?";
}

JointModel::JointModel(SiteProblem p) : p_(std::move(p)) {
  if (p_.impacts.empty()) throw std::invalid_argument("a site needs at least one impact");
  auto add = [&](const std::string& name, double lo, double hi) {
    coords_.push_back({name, lo, hi});
    return static_cast<int>(coords_.size()) - 1;
  };
  const bool angle_free = p_.solve_for != FreeSet::bulk_density;
  const bool density_free = p_.solve_for != FreeSet::friction_angle;
  if (angle_free) add("friction_angle_deg", p_.friction_angle_prior.lo, p_.friction_angle_prior.hi);
  if (density_free) add("bulk_density_kgpm3", p_.bulk_density_prior.lo, p_.bulk_density_prior.hi);
  n_free_ = dimension();
  if (!angle_free && p_.friction_angle_deg.sigma > 0.0)
    property_.index = add("u_friction_angle", -kInf, kInf);
  if (!density_free && p_.bulk_density_kgpm3.sigma > 0.0)
    property_.index = add("u_bulk_density", -kInf, kInf);
  if (p_.gravity_mps2.sigma > 0.0) gravity_.index = add("u_gravity", -kInf, kInf);

  // Constants with a variance: the Cholesky factor of their sub-covariance.
  const char* cname[3] = {"u_alpha", "u_eta", "u_z1_ratio"};
  for (int a = 0; a < 3; ++a)
    if (p_.constants.covariance[a][a] > 0.0) constants_axes_.push_back(a);
  constants_count_ = static_cast<int>(constants_axes_.size());
  if (constants_count_ > 0) {
    Eigen::MatrixXd c(constants_count_, constants_count_);
    for (int i = 0; i < constants_count_; ++i)
      for (int j = 0; j < constants_count_; ++j)
        c(i, j) = p_.constants.covariance[constants_axes_[i]][constants_axes_[j]];
    const Eigen::LLT<Eigen::MatrixXd> llt(c);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("the constants' covariance is not positive definite");
    const Eigen::MatrixXd l = llt.matrixL();
    for (int i = 0; i < constants_count_; ++i)
      for (int j = 0; j < constants_count_; ++j) chol_[i][j] = l(i, j);
    constants_first_ = dimension();
    for (int i = 0; i < constants_count_; ++i) add(cname[constants_axes_[i]], -kInf, kInf);
  }

  n_residuals_ = nuisance_dimension();
  for (std::size_t i = 0; i < p_.impacts.size(); ++i) {
    const Impact& im = p_.impacts[i];
    const std::string tag = "[" + std::to_string(i) + "]";
    ImpactSlots s;
    if (im.velocity_mps.sigma > 0.0) s.velocity.index = add("u_velocity" + tag, -kInf, kInf);
    if (im.mass_kg.sigma > 0.0) s.mass.index = add("u_mass" + tag, -kInf, kInf);
    if (im.diameter_m.sigma > 0.0) s.diameter.index = add("u_diameter" + tag, -kInf, kInf);
    n_residuals_ += (s.velocity.index >= 0) + (s.mass.index >= 0) + (s.diameter.index >= 0);
    n_residuals_ += 1 + (im.obs.duration_s ? 1 : 0);
    slots_.push_back(s);
    whitening_.push_back(whitening_of(im, s.velocity.index >= 0));
    uniform_.push_back(uniform_correction(im, s.velocity.index >= 0));
  }
}

UniformErrorCorrection JointModel::uniform_correction(const Impact& im, bool speed_nuisance) {
  if (im.uniform_errors.empty()) return {};
  // The observed components: the depth, the duration when observed, the speed when uncertain;
  // their full covariance from the sigmas and correlations, as the whitening takes them.
  const bool with_t = im.obs.duration_s.has_value();
  std::vector<int> comp{0};
  std::vector<double> sd{im.obs.depth_sigma_m};
  if (with_t) {
    comp.push_back(1);
    sd.push_back(*im.obs.duration_sigma_s);
  }
  if (speed_nuisance) {
    comp.push_back(2);
    sd.push_back(im.velocity_mps.sigma);
  }
  const ErrorCorrelation& c = im.correlation;
  const double rho[3][3] = {{1.0, c.depth_duration, c.depth_velocity},
                            {c.depth_duration, 1.0, c.duration_velocity},
                            {c.depth_velocity, c.duration_velocity, 1.0}};
  const int k = static_cast<int>(comp.size());
  std::vector<double> cov(static_cast<std::size_t>(k * k));
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) cov[a * k + b] = rho[comp[a]][comp[b]] * sd[a] * sd[b];
  std::vector<UniformError> terms;
  for (const UniformError& u : im.uniform_errors) {
    if (u.coefficients.size() != 3)
      throw std::invalid_argument(im.label + ": a uniform error needs 3 coefficients (depth, duration, speed)");
    UniformError t{u.half_width, {}};
    for (int a : comp) t.coefficients.push_back(u.coefficients[a]);
    terms.push_back(std::move(t));
  }
  return UniformErrorCorrection(cov, k, std::move(terms));
}

JointModel::Whitening JointModel::whitening_of(const Impact& im, bool speed_nuisance) {
  const ErrorCorrelation& c = im.correlation;
  const bool with_t = im.obs.duration_s.has_value();
  // Correlations with the speed only where the speed is uncertain; with the duration only where
  // it is observed.
  const double rzv = speed_nuisance ? c.depth_velocity : 0.0;
  const double rtv = speed_nuisance && with_t ? c.duration_velocity : 0.0;
  const double rzt = with_t ? c.depth_duration : 0.0;
  for (double r : {rzv, rtv, rzt})
    if (!(std::abs(r) < 1.0))
      throw std::invalid_argument(im.label + ": an observation error correlation of " +
                                  model::message_number(r) + " is not inside (-1, 1)");
  // The 3 x 3 correlation matrix must be positive definite.
  const double det = 1.0 - rzv * rzv - rtv * rtv - rzt * rzt + 2.0 * rzv * rtv * rzt;
  if (!(det > 0.0))
    throw std::invalid_argument(im.label + ": the observation error correlations (depth-duration " +
                                model::message_number(rzt) + ", depth-speed " + model::message_number(rzv) +
                                ", duration-speed " + model::message_number(rtv) +
                                ") are not positive definite");
  Whitening w;
  w.z_shift = rzv * im.obs.depth_sigma_m;
  w.z_sd = im.obs.depth_sigma_m * std::sqrt(1.0 - rzv * rzv);
  if (with_t) {
    w.t_shift = rtv * *im.obs.duration_sigma_s;
    w.t_sd = *im.obs.duration_sigma_s * std::sqrt(1.0 - rtv * rtv);
    w.rho = (rzt - rzv * rtv) / std::sqrt((1.0 - rzv * rzv) * (1.0 - rtv * rtv));
    w.rho_c = std::sqrt(1.0 - w.rho * w.rho);
  }
  return w;
}

void JointModel::observation_residuals(const double* theta, std::size_t i, double z, double t,
                                       double* r) const {
  const Impact& im = p_.impacts[i];
  const Whitening& w = whitening_[i];
  const int vi = slots_[i].velocity.index;
  const double u = vi >= 0 ? theta[vi] : 0.0;
  // E[obs | speed error] = model - rho sigma u: the residual of the conditional Gaussian.
  const double a = (z - w.z_shift * u - im.obs.depth_m) / w.z_sd;
  r[0] = a;
  if (im.obs.duration_s) {
    const double b = (t - w.t_shift * u - *im.obs.duration_s) / w.t_sd;
    r[1] = (b - w.rho * a) / w.rho_c;
  }
}

void JointModel::material(const double* theta, double& phi_deg, double& rho) const {
  switch (p_.solve_for) {
    case FreeSet::friction_angle:
      phi_deg = theta[0];
      rho = at(theta, property_.index, p_.bulk_density_kgpm3.value, p_.bulk_density_kgpm3.sigma);
      break;
    case FreeSet::bulk_density:
      phi_deg = at(theta, property_.index, p_.friction_angle_deg.value, p_.friction_angle_deg.sigma);
      rho = theta[0];
      break;
    case FreeSet::both:
      phi_deg = theta[0];
      rho = theta[1];
      break;
  }
}

bool JointModel::physical(const double* theta, std::size_t i, model::ScaledDrag& d, double& fr,
                          double& time_scale_s) const {
  double phi_deg = 0.0, rho = 0.0;
  material(theta, phi_deg, rho);
  if (!(phi_deg > 0.0 && phi_deg < 90.0 && rho > 0.0)) return false;
  const double g = at(theta, gravity_.index, p_.gravity_mps2.value, p_.gravity_mps2.sigma);
  if (!(g > 0.0)) return false;
  model::ScalingConstants c = p_.constants.value;
  if (constants_count_ > 0) {
    double* axis[3] = {&c.alpha, &c.eta, &c.z1_ratio};
    for (int r = 0; r < constants_count_; ++r) {
      double shift = 0.0;
      for (int k = 0; k <= r; ++k) shift += chol_[r][k] * theta[constants_first_ + k];
      *axis[constants_axes_[r]] += shift;
    }
    if (!(c.alpha > 0.0 && c.eta > 0.0 && c.z1_ratio > 0.0)) return false;
  }
  const Impact& im = p_.impacts[i];
  const ImpactSlots& s = slots_[i];
  model::Projectile proj;
  proj.mass_kg = at(theta, s.mass.index, im.mass_kg.value, im.mass_kg.sigma);
  proj.diameter_m = at(theta, s.diameter.index, im.diameter_m.value, im.diameter_m.sigma);
  proj.area_m2 = im.area_m2;
  proj.density_kgpm3 = im.projectile_density_kgpm3;
  const double v = at(theta, s.velocity.index, im.velocity_mps.value, im.velocity_mps.sigma);
  if (!(proj.mass_kg > 0.0 && proj.diameter_m > 0.0 && v >= 0.0)) return false;
  model::Material m;
  m.friction_angle_rad = phi_deg * kPi / 180.0;
  m.bulk_density_kgpm3 = rho;
  d = model::scaled(model::physical_drag(proj, m, g, c));
  fr = model::froude_number(v, g, proj.diameter_m);
  time_scale_s = std::sqrt(proj.diameter_m / g);
  return true;
}

JointModel::Forward JointModel::forward(const double* theta, std::size_t i) const {
  model::ScaledDrag d;
  double fr, ts;
  if (!physical(theta, i, d, fr, ts)) return {kInf, kInf};
  const double D = at(theta, slots_[i].diameter.index, p_.impacts[i].diameter_m.value,
                      p_.impacts[i].diameter_m.sigma);
  return {model::depth_scaled(d, fr) * D, model::duration_vstar_scaled(d, fr) * ts};
}

double JointModel::uniform_term(const double* theta, std::size_t i, double z, double t) const {
  if (!uniform_[i].active()) return 0.0;
  const Impact& im = p_.impacts[i];
  // The errors, observed less true, in the correction's order; the speed's is the measured speed
  // less the coordinate's, -sigma u.
  double e[3];
  int k = 0;
  e[k++] = im.obs.depth_m - z;
  if (im.obs.duration_s) e[k++] = *im.obs.duration_s - t;
  if (slots_[i].velocity.index >= 0) e[k++] = -im.velocity_mps.sigma * theta[slots_[i].velocity.index];
  return uniform_[i](e);
}

bool JointModel::impact_chi2(const double* theta, std::size_t i, double& chi2,
                             double* log_correction) const {
  ++evaluations_;
  for (int k = 0; k < n_free_; ++k)
    if (!(theta[k] >= coords_[k].lo && theta[k] <= coords_[k].hi)) return false;
  const Impact& im = p_.impacts[i];
  model::ScaledDrag d;
  double fr, ts;
  if (!physical(theta, i, d, fr, ts)) return false;
  const double D = at(theta, slots_[i].diameter.index, im.diameter_m.value, im.diameter_m.sigma);
  const double z = model::depth_scaled(d, fr) * D;
  if (!std::isfinite(z)) return false;
  double t = 0.0;
  if (im.obs.duration_s) {
    t = model::duration_vstar_scaled(d, fr) * ts;
    if (!std::isfinite(t)) return false;
  }
  double r[2] = {0.0, 0.0};
  observation_residuals(theta, i, z, t, r);
  chi2 = r[0] * r[0] + r[1] * r[1];
  if (log_correction) *log_correction = uniform_term(theta, i, z, t);
  return true;
}

std::vector<int> JointModel::shared_nuisances() const {
  std::vector<int> out;
  if (property_.index >= 0) out.push_back(property_.index);
  if (gravity_.index >= 0) out.push_back(gravity_.index);
  for (int k = 0; k < constants_count_; ++k) out.push_back(constants_first_ + k);
  return out;
}

std::vector<int> JointModel::impact_nuisances(std::size_t i) const {
  std::vector<int> out;
  for (const Slot& s : {slots_[i].velocity, slots_[i].mass, slots_[i].diameter})
    if (s.index >= 0) out.push_back(s.index);
  return out;
}

bool JointModel::residuals(const double* theta, double* r) const {
  return residuals(theta, r, nullptr);
}

bool JointModel::residuals(const double* theta, double* r, double* log_correction) const {
  ++evaluations_;
  if (log_correction) *log_correction = 0.0;
  for (int k = 0; k < n_free_; ++k)
    if (!(theta[k] >= coords_[k].lo && theta[k] <= coords_[k].hi)) return false;
  int out = 0;
  for (int k = n_free_; k < dimension(); ++k) r[out++] = theta[k];
  for (std::size_t i = 0; i < p_.impacts.size(); ++i) {
    const Impact& im = p_.impacts[i];
    model::ScaledDrag d;
    double fr, ts;
    if (!physical(theta, i, d, fr, ts)) return false;
    const double D = at(theta, slots_[i].diameter.index, im.diameter_m.value, im.diameter_m.sigma);
    const double z = model::depth_scaled(d, fr) * D;
    if (!std::isfinite(z)) return false;   // no arrest: zero likelihood for a finite depth
    double t = 0.0;
    if (im.obs.duration_s) {
      t = model::duration_vstar_scaled(d, fr) * ts;
      if (!std::isfinite(t)) return false;
    }
    observation_residuals(theta, i, z, t, r + out);
    out += im.obs.duration_s ? 2 : 1;
    if (log_correction) *log_correction += uniform_term(theta, i, z, t);
  }
  return true;
}

double JointModel::log_density(const double* theta) const {
  double r[64];
  std::vector<double> big;
  double* rr = r;
  if (n_residuals_ > 64) {
    big.resize(n_residuals_);
    rr = big.data();
  }
  double correction = 0.0;
  if (!residuals(theta, rr, &correction)) return -kInf;
  double s = 0.0;
  for (int k = 0; k < n_residuals_; ++k) s += rr[k] * rr[k];
  return -0.5 * s + correction;
}

double JointModel::log_likelihood(const double* theta) const {
  const double lp = log_density(theta);
  if (lp == -kInf) return lp;
  double prior = 0.0;
  for (int k = n_free_; k < dimension(); ++k) prior += theta[k] * theta[k];
  return lp + 0.5 * prior;
}

}  // namespace regolith::inversion
