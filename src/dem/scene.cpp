#include "regolith/dem/scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "regolith/model/parameters.h"
#include "regolith/model/prediction.h"

namespace regolith::dem {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::vector<std::pair<std::string, double*>> scene_fields(Scene& s) {
  ContactParameters& c = s.contact;
  std::vector<std::pair<std::string, double*>> f{
      {"bead_diameter_m", &s.bead_diameter_m},
      {"bead_size_spread", &s.bead_size_spread},
      {"container_diameter_m", &s.container_diameter_m},
      {"bed_depth_m", &s.bed_depth_m},
      {"projectile_diameter_m", &s.projectile_diameter_m},
      {"projectile_mass_kg", &s.projectile_mass_kg},
      {"steps_per_contact", &s.steps_per_contact},
      {"skin_ratio", &s.skin_ratio},
      {"packing_fraction_guess", &s.packing_fraction_guess},
  };
  for (auto [n, m] : {std::pair{"bead", &c.bead}, {"projectile", &c.projectile}, {"wall", &c.wall}}) {
    f.push_back({std::string(n) + "_density_kgpm3", &m->density_kgpm3});
    f.push_back({std::string(n) + "_youngs_modulus_Pa", &m->youngs_modulus_Pa});
    f.push_back({std::string(n) + "_poisson_ratio", &m->poisson_ratio});
  }
  for (auto [n, l] : {std::pair{"bead_bead", &c.bead_bead}, {"bead_wall", &c.bead_wall},
                      {"bead_projectile", &c.bead_projectile}}) {
    f.push_back({std::string(n) + "_restitution", &l->restitution});
    f.push_back({std::string(n) + "_friction", &l->friction});
    f.push_back({std::string(n) + "_rolling_friction", &l->rolling_friction});
  }
  return f;
}

std::string Scene::check() const {
  auto bad = [](const char* field, double v, const char* range) {
    std::ostringstream os;
    os << field << " = " << v << " is out of range; accepted: " << range;
    return os.str();
  };
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(bead_diameter_m)) return bad("bead_diameter_m", bead_diameter_m, "> 0 m, finite");
  if (!(bead_size_spread >= 0.0 && bead_size_spread < 0.5))
    return bad("bead_size_spread", bead_size_spread, "0 to 0.5");
  if (!pos(projectile_diameter_m)) return bad("projectile_diameter_m", projectile_diameter_m, "> 0 m, finite");
  if (!pos(projectile_mass_kg)) return bad("projectile_mass_kg", projectile_mass_kg, "> 0 kg, finite");
  if (!(container_diameter_m > 3.0 * bead_diameter_m) || !std::isfinite(container_diameter_m))
    return bad("container_diameter_m", container_diameter_m, "> 3 bead diameters, finite");
  if (!(container_diameter_m > projectile_diameter_m))
    return bad("container_diameter_m", container_diameter_m, "> projectile_diameter_m");
  if (!(bed_depth_m >= 2.0 * bead_diameter_m) || !std::isfinite(bed_depth_m))
    return bad("bed_depth_m", bed_depth_m, ">= 2 bead diameters, finite");
  if (!(steps_per_contact >= 10.0 && steps_per_contact <= 1e4))
    return bad("steps_per_contact", steps_per_contact, "10 to 1e4");
  if (!(skin_ratio > 0.0 && skin_ratio <= 1.0)) return bad("skin_ratio", skin_ratio, "0 < skin_ratio <= 1");
  if (!(packing_fraction_guess > 0.3 && packing_fraction_guess < 0.74))
    return bad("packing_fraction_guess", packing_fraction_guess, "0.3 to 0.74");
  return contact.check();
}

std::size_t Scene::bead_count() const {
  const double rc = 0.5 * container_diameter_m;
  const double r = 0.5 * bead_diameter_m;
  // Mean bead volume of diameters uniform in d (1 +/- s): <d^3> = d^3 (1 + s^2).
  const double v_bead = 4.0 / 3.0 * kPi * r * r * r * (1.0 + bead_size_spread * bead_size_spread);
  return static_cast<std::size_t>(std::llround(packing_fraction_guess * kPi * rc * rc * bed_depth_m / v_bead));
}

Scene paper_scene() {
  Scene s;
  s.name = "paper";
  s.container_diameter_m = 0.45;
  s.bed_depth_m = 0.22;
  s.projectile_diameter_m = 0.10;
  s.projectile_mass_kg = 1.0;
  return s;
}

Scene small_scene() {
  Scene s;
  s.name = "small";
  s.projectile_diameter_m = 0.04;
  // The paper's projectile density, 1 kg / (pi 0.1^3 / 6), at 4 cm.
  s.projectile_mass_kg = s.contact.projectile.density_kgpm3 * kPi / 6.0 * 0.04 * 0.04 * 0.04;
  s.container_diameter_m = 0.12;
  s.bed_depth_m = 0.06;
  return s;
}

SceneSizing size_scene(const Scene& base, double g, double fr_max) {
  model::Projectile p;
  p.mass_kg = base.projectile_mass_kg;
  p.diameter_m = base.projectile_diameter_m;
  model::Material m;
  m.friction_angle_rad = 22.0 * kPi / 180.0;
  m.bulk_density_kgpm3 = base.packing_fraction_guess * base.contact.bead.density_kgpm3;
  const model::Eq12Drag d = model::physical_drag(p, m, g);
  const model::Prediction pr = model::predict_eq12(d, fr_max);
  SceneSizing s;
  s.regime = model::regime_name(pr.regime);
  s.method = "regolith predict (sunday2022, physical path, phi 22 deg, rho_g " +
             std::to_string(static_cast<int>(m.bulk_density_kgpm3)) + " kg/m^3, " + pr.method + ")";
  const double D = base.projectile_diameter_m, d_b = base.bead_diameter_m;
  const double z = std::isfinite(pr.z_stop_m) ? pr.z_stop_m : 3.0 * D;
  s.z_stop_pred_m = pr.z_stop_m;
  s.t_stop_pred_s = pr.t_stop_vstar_s;
  s.container_diameter_m = (pr.regime == model::PredictedRegime::I ? 3.0 : 4.5) * D;
  // Below the deepest point of the projectile: half a diameter of beads (the floor must not be
  // felt) and at least five beads, plus the ~1 bead between first contact and the mean surface.
  s.bed_depth_m = z + std::max(0.5 * D, 5.0 * d_b) + d_b;
  return s;
}

double time_step_s(const Scene& s, double speed, double rate) {
  const double v = std::max(1.0, speed);
  const ContactParameters& c = s.contact;
  const double r = 0.5 * s.bead_diameter_m * (1.0 - s.bead_size_spread);   // smallest bead
  const double m = c.bead.density_kgpm3 * 4.0 / 3.0 * kPi * r * r * r;
  const double rp = 0.5 * s.projectile_diameter_m, mp = s.projectile_mass_kg;
  const double t_bb = contact_time_s(pair_coefficients(c.bead, c.bead, c.bead_bead), 0.5 * r, 0.5 * m, v);
  const double t_bw = contact_time_s(pair_coefficients(c.bead, c.wall, c.bead_wall), r, m, v);
  const double t_bp = contact_time_s(pair_coefficients(c.bead, c.projectile, c.bead_projectile),
                                     r * rp / (r + rp), m * mp / (m + mp), v);
  const double dt = std::min({t_bb, t_bw, t_bp}) / s.steps_per_contact;
  const double period = 1.0 / rate;
  return period / std::ceil(period / dt);
}

std::size_t memory_estimate_bytes(std::size_t beads) {
  // ~26 doubles of per-bead state and ~10 list entries of 124 bytes (neighbour and i 8, spring 24,
  // pair results 72, pair radius and mass 16, reverse index 4), with vector slack: 56 MiB for the
  // paper scene's 39,995 beads, whose preparation peaked at 59 MiB resident.
  return beads * (26 * 8 + 10 * 124) + (1u << 20);
}

double run_time_estimate_s(double particle_steps, int threads) {
  // Wall-clock throughput of impacts on the 2-core machine of docs/performance.md (section 7),
  // the slower of its two scenes, rounded down: 1.26e7 particle-steps/s on one thread and 1.99e7
  // on two. More threads are not measured there, so they get the two-thread figure. An estimate,
  // not a promise: a busy machine or another processor can be slower.
  return particle_steps / (threads >= 2 ? 1.9e7 : 1.2e7);
}

}  // namespace regolith::dem
