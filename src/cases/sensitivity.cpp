#include "regolith/cases/sensitivity.h"

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/eq12_closed_form.h"

namespace regolith::cases {

namespace {
constexpr double kPi = 3.14159265358979323846;

model::ScaledDrag drag(const SensitivitySetup& s, double phi_deg, double rho_g) {
  return model::scaled(model::physical_drag(s.projectile, model::Material{phi_deg * kPi / 180.0, rho_g},
                                            1.0, s.constants));   // z / D is independent of g at fixed Fr
}

double depth_m(const SensitivitySetup& s, double phi_deg, double rho_g, double froude) {
  return model::depth_scaled(drag(s, phi_deg, rho_g), froude) * s.projectile.diameter_m;
}

double lerp(double lo, double hi, int i, int n) { return lo + (hi - lo) * i / (n - 1); }

// Root of f (decreasing) on [lo, hi] when f(lo) >= 0 >= f(hi).
template <class F>
std::optional<double> decreasing_root(F f, double lo, double hi) {
  const double f_lo = f(lo), f_hi = f(hi);
  if (!(f_lo >= 0.0 && f_hi <= 0.0)) return std::nullopt;
  if (f_lo == 0.0) return lo;
  if (f_hi == 0.0) return hi;
  boost::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(50), iters);
  return 0.5 * (r.first + r.second);
}
}  // namespace

std::vector<CurvePoint> depth_vs_friction_angle(const SensitivitySetup& s) {
  std::vector<CurvePoint> out;
  for (double fr : s.froude)
    for (int i = 0; i < s.samples; ++i) {
      const double phi = lerp(s.phi_lo_deg, s.phi_hi_deg, i, s.samples);
      const model::ScaledDrag d = drag(s, phi, s.fixed_bulk_density_kgpm3);
      out.push_back({fr, phi, model::depth_scaled(d, fr) * s.projectile.diameter_m,
                     model::regime_name(model::regime_of(d, fr))});
    }
  return out;
}

std::vector<CurvePoint> depth_vs_bulk_density(const SensitivitySetup& s) {
  std::vector<CurvePoint> out;
  for (double fr : s.froude)
    for (int i = 0; i < s.samples; ++i) {
      const double rho = lerp(s.rho_lo_kgpm3, s.rho_hi_kgpm3, i, s.samples);
      const model::ScaledDrag d = drag(s, s.fixed_friction_angle_deg, rho);
      out.push_back({fr, rho, model::depth_scaled(d, fr) * s.projectile.diameter_m,
                     model::regime_name(model::regime_of(d, fr))});
    }
  return out;
}

std::vector<FroudePoint> depth_vs_froude(const SensitivitySetup& s,
                                         const std::vector<MaterialCase>& materials,
                                         double fr_max, int samples) {
  std::vector<FroudePoint> out;
  for (const auto& m : materials) {
    const double rho = m.bulk_density_kgpm3.value;
    const model::ScaledDrag lo = drag(s, m.friction_angle_deg.max, rho);
    const model::ScaledDrag hi = drag(s, m.friction_angle_deg.min, rho);
    for (int i = 0; i < samples; ++i) {
      const double fr = lerp(0.0, fr_max, i, samples);
      out.push_back({m.name, fr, model::depth_scaled(lo, fr), model::depth_scaled(hi, fr)});
    }
  }
  return out;
}

std::vector<MaterialTransition> transitions(const SensitivitySetup& s,
                                            const std::vector<MaterialCase>& materials) {
  std::vector<MaterialTransition> out;
  for (const auto& m : materials) {
    const double rho = m.bulk_density_kgpm3.value;
    const model::ScaledDrag d_min = drag(s, m.friction_angle_deg.min, rho);
    const model::ScaledDrag d_max = drag(s, m.friction_angle_deg.max, rho);
    const double a = model::fr_transition(d_min), b = model::fr_transition(d_max);
    const bool none_min = model::regime_of(d_min, 0.0) == model::Regime::no_arrest;
    const bool none_max = model::regime_of(d_max, 0.0) == model::Regime::no_arrest;
    out.push_back({m.name, std::min(a, b), std::max(a, b), none_min, none_min && none_max});
  }
  return out;
}

std::optional<double> friction_angle_for_depth(const SensitivitySetup& s, double froude,
                                               double depth) {
  return decreasing_root(
      [&](double phi) { return depth_m(s, phi, s.fixed_bulk_density_kgpm3, froude) - depth; },
      s.phi_lo_deg, s.phi_hi_deg);
}

std::optional<double> bulk_density_for_depth(const SensitivitySetup& s, double froude,
                                             double depth) {
  return decreasing_root(
      [&](double rho) { return depth_m(s, s.fixed_friction_angle_deg, rho, froude) - depth; },
      s.rho_lo_kgpm3, s.rho_hi_kgpm3);
}

}  // namespace regolith::cases
