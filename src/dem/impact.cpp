#include "regolith/dem/impact.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "regolith/model/prediction.h"

namespace regolith::dem {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TraceSummary summarize_trace(const std::vector<TraceRow>& tr, double g, double D, double vstar) {
  TraceSummary s;
  if (tr.empty()) return s;
  const double scale = std::sqrt(g * D);
  std::size_t peak = 0;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    if (tr[i].v > tr[peak].v) peak = i;
    s.a_peak_mps2 = std::max(s.a_peak_mps2, -tr[i].a);
  }
  // Signed, downward positive: a sphere that turns between two samples (from v* above the
  // threshold straight to a rebound) stops at the turn, not at the top of its rebound.
  for (std::size_t i = peak; i < tr.size(); ++i)
    if (tr[i].v / scale < vstar) {
      s.z_stop_m = tr[i].z, s.t_stop_s = tr[i].t, s.stopped = true;
      return s;
    }
  s.z_stop_m = tr.back().z, s.t_stop_s = tr.back().t;
  return s;
}

ImpactResult run_impact(const Bed& bed, const ImpactOptions& opt) {
  const Scene& s = bed.scene;
  const double g = bed.gravity_mps2, D = s.projectile_diameter_m, R = 0.5 * D;
  ImpactResult r;
  r.velocity_mps = opt.velocity_mps;
  r.gravity_mps2 = g, r.diameter_m = D, r.mass_kg = s.projectile_mass_kg;
  r.froude = opt.velocity_mps / std::sqrt(g * D);
  r.surface_mean_m = bed.measures.surface_mean_m;

  // Impact point: uniform in a disc of two bead diameters about the axis (seeded).
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double rho = 2.0 * s.bead_diameter_m * std::sqrt(u(rng)), phi = 2.0 * kPi * u(rng);
  r.impact_x_m = rho * std::cos(phi), r.impact_y_m = rho * std::sin(phi);
  // First contact of a sphere moving straight down: the highest centre height at which it
  // touches a bead.
  const Beads& b = bed.beads;
  double zc = -1e300;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double dx = b.x[i] - r.impact_x_m, dy = b.y[i] - r.impact_y_m;
    const double reach = R + b.r[i];
    const double h2 = reach * reach - dx * dx - dy * dy;
    if (h2 > 0.0) zc = std::max(zc, b.z[i] + std::sqrt(h2));
  }
  if (zc < -1e299) throw std::invalid_argument("bed has no bead under the impact point");
  r.first_contact_z_m = zc - R;

  Body p;
  p.pos = {r.impact_x_m, r.impact_y_m, zc};
  p.vel = {0.0, 0.0, -opt.velocity_mps};
  p.radius_m = R;
  p.mass_kg = s.projectile_mass_kg;

  SimulationOptions so;
  so.gravity_mps2 = g;
  so.time_step_s = time_step_s(s, opt.velocity_mps, opt.sample_rate_hz);
  so.skin_m = s.skin_ratio * s.bead_diameter_m;
  so.threads = opt.threads;
  r.time_step_s = so.time_step_s;
  if (opt.time_cap_s > 0.0) {
    r.time_cap_s = opt.time_cap_s;
  } else {
    const SceneSizing pred = size_scene(s, g, r.froude);
    const double t_pred = std::isfinite(pred.t_stop_pred_s) ? pred.t_stop_pred_s : 0.0;
    r.time_cap_s = std::max(10.0 * std::sqrt(D / g), 3.0 * t_pred);
  }
  Simulation sim(s.contact, Container{0.5 * s.container_diameter_m, true}, b, p, so);
  const std::int64_t per_sample =
      std::max<std::int64_t>(1, std::llround(1.0 / (opt.sample_rate_hz * so.time_step_s)));
  const double z0 = zc;
  // Sample times as k / rate (not an accumulated sum of steps, which drifts in the last digits).
  std::int64_t k = 0;
  auto sample = [&]() {
    const Body& q = *sim.projectile();
    r.trace.push_back({static_cast<double>(k++) / opt.sample_rate_hz, z0 - q.pos.z, -q.vel.z,
                       -sim.projectile_force().z / q.mass_kg});
  };
  const auto wall0 = std::chrono::steady_clock::now();
  sample();
  const double scale = std::sqrt(g * D);
  double v_peak = opt.velocity_mps;
  r.status = "time_cap";
  while (sim.time_s() < r.time_cap_s) {
    sim.run(per_sample);
    sample();
    const double v = r.trace.back().v;   // downward positive: a rebound is below any threshold
    v_peak = std::max(v_peak, v);
    if (opt.progress) opt.progress(sim.time_s(), r.time_cap_s, r.trace.back().z, r.trace.back().v);
    // The paper's end: v* below the threshold after the speed has peaked.
    if (v / scale < opt.vstar_stop && v < v_peak) {
      r.status = "stopped";
      break;
    }
    if (opt.interrupt && opt.interrupt->load()) {
      r.status = "interrupted";
      break;
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.steps = sim.steps();
  r.particles = b.size() + 1;
  r.particle_steps_per_s = r.wall_s > 0.0 ? static_cast<double>(r.steps) * r.particles / r.wall_s : 0.0;
  r.summary = summarize_trace(r.trace, g, D, opt.vstar_stop);
  r.checkpoint = bed;
  r.checkpoint.beads = sim.beads();
  r.checkpoint.projectile = *sim.projectile();
  r.checkpoint.time_s = sim.time_s();
  return r;
}

std::string trace_csv(const ImpactResult& r) {
  return trace_csv(r, "regolith dem impact (embedded DEM, " + std::to_string(r.particles - 1) +
                          " beads, dt " + shortest_number(r.time_step_s) + " s, " + r.status + ")");
}

std::string trace_csv(const ImpactResult& r, const std::string& source) {
  std::string out = "# regolith trace v1\n";
  out += "# source = " + source + "\n";
  out += "# gravity_mps2 = " + shortest_number(r.gravity_mps2) + "\n";
  out += "# diameter_m = " + shortest_number(r.diameter_m) + "\n";
  out += "# mass_kg = " + shortest_number(r.mass_kg) + "\n";
  out += "# froude = " + shortest_number(r.froude) + "\n";
  out += "# signal = kinematic; z, v, a positive downward; z from first contact\n";
  out += "t,z,v,a\n";
  for (const TraceRow& row : r.trace) {
    out += shortest_number(row.t) + "," + shortest_number(row.z) + "," + shortest_number(row.v) + "," +
           shortest_number(row.a) + "\n";
  }
  return out;
}

}  // namespace regolith::dem
