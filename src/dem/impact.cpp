#include "regolith/dem/impact.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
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

namespace {

SimulationOptions simulation_options(const Scene& s, double g, double dt, const ImpactOptions& opt) {
  SimulationOptions so;
  so.gravity_mps2 = g;
  so.time_step_s = dt;
  so.skin_m = s.skin_ratio * s.bead_diameter_m;
  so.threads = opt.threads;
  so.parallel_min_beads = opt.parallel_min_beads;
  return so;
}

// The sampling loop of a new impact (m.trace empty) and of a resumed one (m as checkpointed at a
// sample): the checkpoint is taken where the loop tests its end, so entering the loop again
// continues the run that was never stopped.
ImpactResult sample_until_end(const Bed& bed, ImpactProgress m, Simulation& sim, const ImpactOptions& opt) {
  const Scene& s = bed.scene;
  const double g = bed.gravity_mps2, D = s.projectile_diameter_m;
  ImpactResult r;
  r.velocity_mps = m.velocity_mps;
  r.gravity_mps2 = g, r.diameter_m = D, r.mass_kg = s.projectile_mass_kg;
  r.froude = m.velocity_mps / std::sqrt(g * D);
  r.surface_mean_m = bed.measures.surface_mean_m;
  r.impact_x_m = m.impact_x_m, r.impact_y_m = m.impact_y_m;
  r.first_contact_z_m = m.release_z_m - 0.5 * D;
  r.time_step_s = m.time_step_s, r.time_cap_s = m.time_cap_s;
  const std::int64_t per_sample =
      std::max<std::int64_t>(1, std::llround(1.0 / (m.sample_rate_hz * m.time_step_s)));
  const double z0 = m.release_z_m;
  r.trace = std::move(m.trace);
  // Sample times as k / rate (not an accumulated sum of steps, which drifts in the last digits).
  auto sample = [&]() {
    const Body& q = *sim.projectile();
    const auto k = static_cast<std::int64_t>(r.trace.size());
    r.trace.push_back({static_cast<double>(k) / m.sample_rate_hz, z0 - q.pos.z, -q.vel.z,
                       -sim.projectile_force().z / q.mass_kg});
  };
  const auto wall0 = std::chrono::steady_clock::now();
  if (r.trace.empty()) sample();   // the release, t = 0
  const double scale = std::sqrt(g * D);
  double v_peak = m.v_peak_mps;
  // A checkpoint of a finished impact resumes to that impact's end: nothing is stepped.
  const bool finished = m.status == ImpactStatus::stopped || m.status == ImpactStatus::time_cap;
  r.status = finished ? m.status : ImpactStatus::time_cap;
  while (!finished && sim.time_s() < r.time_cap_s) {
    sim.run(per_sample);
    sample();
    const double v = r.trace.back().v;   // downward positive: a rebound is below any threshold
    v_peak = std::max(v_peak, v);
    if (opt.progress) opt.progress(sim.time_s(), r.time_cap_s, r.trace.back().z, r.trace.back().v);
    // The paper's end: v* below the threshold after the speed has peaked.
    if (v / scale < m.vstar_stop && v < v_peak) {
      r.status = ImpactStatus::stopped;
      break;
    }
    if (opt.interrupt && opt.interrupt->load()) {
      r.status = ImpactStatus::interrupted;
      break;
    }
  }
  r.wall_s = m.wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.steps = sim.steps();
  r.particles = bed.beads.size() + 1;
  r.particle_steps_per_s = r.wall_s > 0.0 ? static_cast<double>(r.steps) * r.particles / r.wall_s : 0.0;
  r.summary = summarize_trace(r.trace, g, D, m.vstar_stop);
  SimulationState st = sim.export_state();
  ImpactCheckpoint& cp = r.checkpoint.emplace();
  cp.bed = bed;
  cp.bed.beads = std::move(st.beads);
  cp.projectile = *st.projectile;
  cp.time_s = st.time_s;
  cp.contacts = std::move(st.contacts);
  m.v_peak_mps = v_peak;
  m.wall_s = r.wall_s;
  m.status = r.status;
  m.trace = r.trace;
  cp.impact = std::move(m);
  return r;
}

}  // namespace

ImpactSetup impact_setup(const Bed& bed, const ImpactOptions& opt) {
  const Scene& s = bed.scene;
  const double g = bed.gravity_mps2, D = s.projectile_diameter_m, R = 0.5 * D;
  ImpactSetup u;
  u.velocity_mps = opt.velocity_mps;
  u.gravity_mps2 = g;
  u.sample_rate_hz = opt.sample_rate_hz;
  u.vstar_stop = opt.vstar_stop;
  // Impact point: uniform in a disc of two bead diameters about the axis (seeded).
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double rho = 2.0 * s.bead_diameter_m * std::sqrt(uni(rng)), phi = 2.0 * kPi * uni(rng);
  u.impact_x_m = rho * std::cos(phi), u.impact_y_m = rho * std::sin(phi);
  // First contact of a sphere moving straight down: the highest centre height at which it
  // touches a bead.
  const Beads& b = bed.beads;
  double zc = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double dx = b.x[i] - u.impact_x_m, dy = b.y[i] - u.impact_y_m;
    const double reach = R + b.r[i];
    const double h2 = reach * reach - dx * dx - dy * dy;
    if (h2 > 0.0) zc = std::max(zc, b.z[i] + std::sqrt(h2));
  }
  if (!std::isfinite(zc)) throw std::invalid_argument("bed has no bead under the impact point");
  u.centre_z_m = zc;
  u.time_step_s = time_step_s(s, opt.velocity_mps, opt.sample_rate_hz);
  if (opt.time_cap_s > 0.0) {
    u.time_cap_s = opt.time_cap_s;
  } else {
    const double fr = opt.velocity_mps / std::sqrt(g * D);
    const SceneSizing pred = size_scene(s, g, fr);
    const double t_pred = std::isfinite(pred.t_stop_pred_s) ? pred.t_stop_pred_s : 0.0;
    u.time_cap_s = std::max(10.0 * std::sqrt(D / g), 3.0 * t_pred);
  }
  u.steps_per_sample = std::max<std::int64_t>(1, std::llround(1.0 / (opt.sample_rate_hz * u.time_step_s)));
  return u;
}

std::string ImpactOptions::check() const {
  if (!(velocity_mps >= 0.0 && std::isfinite(velocity_mps))) return "velocity_mps must be finite and >= 0";
  if (!(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz))) return "sample_rate_hz must be finite and > 0";
  if (!(vstar_stop > 0.0 && vstar_stop < 1.0)) return "vstar_stop must lie in (0, 1)";
  if (!(time_cap_s >= 0.0 && std::isfinite(time_cap_s))) return "time_cap_s must be finite and >= 0";
  if (threads < 0) return "threads must be >= 0";
  return "";
}

ImpactResult run_impact(const Bed& bed, const ImpactOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("impact options: " + bad);
  const Scene& s = bed.scene;
  const ImpactSetup u = impact_setup(bed, opt);
  ImpactProgress m;
  m.velocity_mps = opt.velocity_mps;
  m.seed = opt.seed;
  m.sample_rate_hz = opt.sample_rate_hz;
  m.vstar_stop = opt.vstar_stop;
  m.v_peak_mps = opt.velocity_mps;
  m.impact_x_m = u.impact_x_m, m.impact_y_m = u.impact_y_m;
  m.release_z_m = u.centre_z_m;
  m.time_step_s = u.time_step_s;
  m.time_cap_s = u.time_cap_s;

  Body p;
  p.pos = {u.impact_x_m, u.impact_y_m, u.centre_z_m};
  p.vel = {0.0, 0.0, -opt.velocity_mps};
  p.radius_m = 0.5 * s.projectile_diameter_m;
  p.mass_kg = s.projectile_mass_kg;
  Simulation sim(s.contact, Container{0.5 * s.container_diameter_m, true}, bed.beads, p,
                 simulation_options(s, bed.gravity_mps2, m.time_step_s, opt));
  return sample_until_end(bed, std::move(m), sim, opt);
}

ImpactResult resume_impact(const ImpactCheckpoint& checkpoint, const ImpactOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("impact options: " + bad);
  const SimulationState st = checkpoint_state(checkpoint);
  const ImpactProgress& m = checkpoint.impact;
  const Scene& s = checkpoint.bed.scene;
  // The step is the scene's for v_c: a checkpoint whose step was changed would run another physics.
  const double dt = time_step_s(s, m.velocity_mps, m.sample_rate_hz);
  if (m.time_step_s != dt)
    throw std::invalid_argument("checkpoint: impact_time_step_s = " + shortest_number(m.time_step_s) +
                                " is not the scene's step " + shortest_number(dt) + " s for v_c " +
                                shortest_number(m.velocity_mps) + " m/s");
  if (m.trace.empty()) throw std::invalid_argument("checkpoint: the trace has no rows");
  Simulation sim(s.contact, Container{0.5 * s.container_diameter_m, true}, st,
                 simulation_options(s, checkpoint.bed.gravity_mps2, dt, opt));
  return sample_until_end(checkpoint.bed, m, sim, opt);
}

std::string trace_csv(const ImpactResult& r) {
  return trace_csv(r, "regolith dem impact (embedded DEM, " + std::to_string(r.particles - 1) +
                          " beads, dt " + shortest_number(r.time_step_s) + " s, " + status_name(r.status) + ")");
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
