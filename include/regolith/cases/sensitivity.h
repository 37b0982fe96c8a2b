// Sensitivity curves (paper Figs. 11 and 12): penetration depth against friction angle at a fixed
// bulk density and against bulk density at a fixed angle for a list of Froude numbers, and
// z_stop / D against Fr for several materials. Eq. 12 closed forms, physical path. Read
// backwards, the first two are the inversion: the angle or density at which a curve meets an
// observed depth.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "regolith/cases/case_file.h"
#include "regolith/model/parameters.h"

namespace regolith::cases {

struct SensitivitySetup {
  model::Projectile projectile{1.0, 0.1, std::nullopt, std::nullopt};   // paper Fig. 11
  model::ScalingConstants constants;                // paper Eq. 12 by default
  std::vector<double> froude{0.0, 3.0, 10.0};       // paper Fig. 11
  double fixed_bulk_density_kgpm3 = 1400.0;         // while phi varies (Fig. 11)
  double fixed_friction_angle_deg = 22.0;           // while rho_g varies (Fig. 11)
  double phi_lo_deg = 10.0, phi_hi_deg = 50.0;      // range of the angle curves
  double rho_lo_kgpm3 = 1000.0, rho_hi_kgpm3 = 2500.0;
  int samples = 161;                                // points per curve
};

struct CurvePoint {
  double froude = 0.0;
  double x = 0.0;          // friction angle [deg] or bulk density [kg/m^3]
  double z_stop_m = 0.0;   // +infinity for no arrest
  std::string regime;
};

std::vector<CurvePoint> depth_vs_friction_angle(const SensitivitySetup& s);
std::vector<CurvePoint> depth_vs_bulk_density(const SensitivitySetup& s);

// z_stop / D against Fr for one material, as a band over its friction-angle range.
struct FroudePoint {
  std::string material;
  double froude = 0.0;
  double z_over_d_lo = 0.0;   // at the largest angle
  double z_over_d_hi = 0.0;   // at the smallest angle (+infinity: no arrest)
};
struct MaterialTransition {
  std::string material;
  double fr_transition_lo = 0.0, fr_transition_hi = 0.0;   // Fr_t over the angle range
  // The smallest (largest) angle gives no arrest at any Fr (f_o <= m g): there is no transition
  // there, and fr_transition_lo (both) above is a placeholder 0, not a value. Friction grows with
  // the angle, so the largest angle loses its arrest only after the smallest.
  bool no_arrest_lo = false, no_arrest_hi = false;
};
std::vector<FroudePoint> depth_vs_froude(const SensitivitySetup& s,
                                         const std::vector<MaterialCase>& materials,
                                         double fr_max, int samples);
std::vector<MaterialTransition> transitions(const SensitivitySetup& s,
                                            const std::vector<MaterialCase>& materials);

// The friction angle [deg] (at the fixed density) or the bulk density [kg/m^3] (at the fixed
// angle) at which the depth at `froude` equals `depth_m`: the unique root (the depth falls
// monotonically with both) inside the setup's range, or nothing when the depth lies outside what
// that range produces.
std::optional<double> friction_angle_for_depth(const SensitivitySetup& s, double froude,
                                               double depth_m);
std::optional<double> bulk_density_for_depth(const SensitivitySetup& s, double froude,
                                             double depth_m);

}  // namespace regolith::cases
