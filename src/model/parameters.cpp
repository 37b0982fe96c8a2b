#include "regolith/model/parameters.h"

#include <cmath>
#include <cstdio>

namespace regolith::model {

namespace {
constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::string message_number(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

Eq12Drag physical_drag(const Projectile& p, const Material& mat, double gravity_mps2,
                       const ScalingConstants& c) {
  const double mu = std::tan(mat.friction_angle_rad);
  const double area = p.area();
  const double z1 = c.z1_ratio * p.diameter_m;
  Eq12Drag d;
  d.mass_kg = p.mass_kg;
  d.diameter_m = p.diameter_m;
  d.gravity_mps2 = gravity_mps2;
  d.z_1_m = z1;
  d.f_o_N = c.alpha * mu * std::sqrt(p.density() * mat.bulk_density_kgpm3) * gravity_mps2 * area * z1;
  d.h_kgpm = c.eta * mu * mat.bulk_density_kgpm3 * area;
  return d;
}

AlphaEta alpha_eta_from_drag(const Eq12Drag& d, const Projectile& p, const Material& mat) {
  const double mu = std::tan(mat.friction_angle_rad);
  const double area = p.area();
  AlphaEta r;
  r.alpha = d.f_o_N / (mu * std::sqrt(p.density() * mat.bulk_density_kgpm3) * d.gravity_mps2 *
                       area * d.z_1_m);
  r.eta = d.h_kgpm / (mu * mat.bulk_density_kgpm3 * area);
  return r;
}

std::optional<std::string> check_positive_finite(const std::string& field, double value,
                                                 const std::string& unit) {
  if (std::isfinite(value) && value > 0.0) return std::nullopt;
  return field + " = " + message_number(value) + " is out of range: must be a finite number > 0" +
         (unit.empty() ? "" : " (" + unit + ")");
}

std::optional<std::string> check_non_negative_finite(const std::string& field, double value,
                                                     const std::string& unit) {
  if (std::isfinite(value) && value >= 0.0) return std::nullopt;
  return field + " = " + message_number(value) + " is out of range: must be a finite number >= 0" +
         (unit.empty() ? "" : " (" + unit + ")");
}

std::optional<std::string> check_friction_angle_deg(const std::string& field, double value_deg) {
  if (std::isfinite(value_deg) && value_deg > 0.0 && value_deg < 90.0) return std::nullopt;
  return field + " = " + message_number(value_deg) +
         " is out of range: must lie in (0, 90) degrees";
}

std::optional<std::string> check_projectile(const Projectile& p) {
  if (auto e = check_positive_finite("mass", p.mass_kg, "kg")) return e;
  if (auto e = check_positive_finite("diameter", p.diameter_m, "m")) return e;
  if (p.area_m2)
    if (auto e = check_positive_finite("area", *p.area_m2, "m^2")) return e;
  if (p.density_kgpm3)
    if (auto e = check_positive_finite("projectile-density", *p.density_kgpm3, "kg/m^3")) return e;
  return std::nullopt;
}

}  // namespace regolith::model
