#include "regolith/cases/case_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"
#include "regolith/model/input_ranges.h"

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

// Every number of the case inside the model's accepted ranges (model/input_ranges.h), so that
// an accepted case gives a finite table row. Names follow the case file's keys.
void check_case_ranges(const MissionCase& c) {
  const std::string& f = c.file;
  auto check = [&](const char* range, double v, const std::string& key, const std::string& file) {
    if (auto problem = model::range_problem(range, v, key)) throw CaseFileError(file + ": " + *problem);
  };
  const ProjectileCase& p = c.projectile;
  check("mass", p.mass_kg.value, "projectile.mass", f);
  if (p.area_m2) check("area", p.area_m2->value, "projectile.area", f);
  if (p.effective_diameter_m)
    check("diameter", p.effective_diameter_m->value, "projectile.effective_diameter", f);
  check("diameter", p.effective_diameter(), "projectile effective diameter D'", f);
  if (p.density_kgpm3) check("projectile-density", p.density_kgpm3->value, "projectile.density", f);
  else if (p.volume_m3)
    check("projectile-density", p.density(), "projectile density mass / volume", f);
  check("velocity", c.impact_speed_mps.value, "impact.speed", f);
  check("gravity", c.gravity_mps2.value, "impact.gravity", f);
  const MaterialCase& m = c.material;
  check("bulk-density", m.bulk_density_kgpm3.value, "bulk_density", m.file);
  check("friction-angle", m.friction_angle_deg.min, "friction_angle.min", m.file);
  check("friction-angle", m.friction_angle_deg.max, "friction_angle.max", m.file);
}

void check_constants(const TableOptions& opt) {
  for (const auto& [range, value] :
       {std::pair<const char*, double>{"alpha", opt.constants.alpha},
        {"eta", opt.constants.eta}, {"z1-ratio", opt.constants.z1_ratio}})
    if (auto problem = model::range_problem(range, value, std::string("constants ") + range))
      throw CaseFileError(*problem);
}
}  // namespace

const char* validity_of(double froude) {
  return froude <= kTestedFroudeMax ? "tested" : "extrapolated";
}

CaseRow evaluate_case(const MissionCase& c, const TableOptions& opt) {
  check_case_ranges(c);
  check_constants(opt);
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
  if (c.outside_model) r.outside_model = c.outside_model->reason;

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
