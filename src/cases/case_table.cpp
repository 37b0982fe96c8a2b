#include "regolith/cases/case_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::cases {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool any_assumption(const MissionCase& c) {
  const ProjectileCase& p = c.projectile;
  bool a = p.mass_kg.assumption || c.impact_speed_mps.assumption || c.gravity_mps2.assumption ||
           c.material.bulk_density_kgpm3.assumption || c.material.friction_angle_deg.assumption;
  for (const auto* q : {&p.area_m2, &p.effective_diameter_m, &p.density_kgpm3, &p.volume_m3})
    if (*q) a = a || (*q)->assumption;
  return a;
}
}  // namespace

const char* validity_of(double froude) {
  return froude <= kTestedFroudeMax ? "tested" : "extrapolated";
}

CaseRow evaluate_case(const MissionCase& c, const TableOptions& opt) {
  CaseRow r;
  r.file = c.file;
  r.mission = c.mission;
  r.event = c.event;
  r.target = c.target;
  r.material = c.material.name;
  r.v_c_mps = c.impact_speed_mps.value;
  r.gravity_mps2 = c.gravity_mps2.value;
  r.d_eff_m = c.projectile.effective_diameter();
  r.mass_kg = c.projectile.mass_kg.value;
  r.projectile_density_kgpm3 = c.projectile.density();
  r.bulk_density_kgpm3 = c.material.bulk_density_kgpm3.value;
  r.phi_lo_deg = c.material.friction_angle_deg.min;
  r.phi_hi_deg = c.material.friction_angle_deg.max;
  r.froude = model::froude_number(r.v_c_mps, r.gravity_mps2, r.d_eff_m);
  r.validity = validity_of(r.froude);
  r.method = "closed";
  r.has_assumption = any_assumption(c);

  model::Projectile proj;
  proj.mass_kg = r.mass_kg;
  proj.diameter_m = r.d_eff_m;
  proj.area_m2 = c.projectile.area();
  proj.density_kgpm3 = r.projectile_density_kgpm3;

  const int n = r.phi_lo_deg == r.phi_hi_deg ? 1 : std::max(2, opt.angle_samples);
  std::vector<std::string> regimes;
  r.z_stop_lo_m = r.t_stop_lo_s = kInf;
  r.z_stop_hi_m = r.t_stop_hi_s = 0.0;
  const double length = r.d_eff_m, time = std::sqrt(r.d_eff_m / r.gravity_mps2);
  for (int i = 0; i < n; ++i) {
    const double phi = n == 1 ? r.phi_lo_deg
                              : r.phi_lo_deg + (r.phi_hi_deg - r.phi_lo_deg) * i / (n - 1);
    model::Material m{phi * kPi / 180.0, r.bulk_density_kgpm3};
    const model::ScaledDrag s =
        model::scaled(model::physical_drag(proj, m, r.gravity_mps2, opt.constants));
    const model::Regime reg = model::regime_of(s, r.froude);
    const std::string name = model::regime_name(reg);
    if (regimes.empty() || regimes.back() != name) regimes.push_back(name);
    const double z = model::depth_scaled(s, r.froude) * length;      // inf for no arrest
    const double t = model::duration_scaled(s, r.froude) * time;
    r.z_stop_lo_m = std::min(r.z_stop_lo_m, z);
    r.z_stop_hi_m = std::max(r.z_stop_hi_m, z);
    r.t_stop_lo_s = std::min(r.t_stop_lo_s, t);
    r.t_stop_hi_s = std::max(r.t_stop_hi_s, t);
  }
  for (std::size_t i = 0; i < regimes.size(); ++i) r.regime += (i ? "-" : "") + regimes[i];
  return r;
}

}  // namespace regolith::cases
