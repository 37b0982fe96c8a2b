#include "regolith/inversion/coverage.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "regolith/inversion/solve.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Observables {
  double depth_m, duration_s;
};

// The forward model straight from the model layer (not through Likelihood), so that the check
// does not test the inversion against itself.
Observables observe(const Problem& p, double x, double fr) {
  model::Material m;
  const bool phi = p.target == Target::friction_angle;
  m.friction_angle_rad = (phi ? x : p.known.property) * kPi / 180.0;
  m.bulk_density_kgpm3 = phi ? p.known.property : x;
  const auto d = model::physical_drag(p.known.projectile, m, p.known.gravity_mps2);
  const auto s = model::scaled(d);
  return {model::depth_scaled(s, fr) * d.diameter_m,
          model::duration_vstar_scaled(s, fr) * std::sqrt(d.diameter_m / d.gravity_mps2)};
}

}  // namespace

std::string describe(const CoverageSetting& s) {
  std::string d = std::string(target_name(s.target)) + ", g " + model::message_number(s.gravity_mps2) +
                  " m/s^2, Fr " + model::message_number(s.froude) +
                  (s.with_duration ? ", depth + duration" : ", depth");
  if (s.velocity_rel_sigma > 0.0)
    d += ", speed +/- " + model::message_number(100.0 * s.velocity_rel_sigma) + " %";
  return d;
}

CoverageResult coverage_check(const CoverageSetting& s, int draws, std::uint64_t seed,
                              int threads, const std::function<void()>& on_draw) {
  Problem p;
  p.target = s.target;
  p.known.projectile.mass_kg = 1.0;
  p.known.projectile.diameter_m = 0.1;
  p.known.gravity_mps2 = s.gravity_mps2;
  p.known.froude = s.froude;
  p.known.froude_sigma = s.velocity_rel_sigma * s.froude;
  p.known.property = s.target == Target::friction_angle ? 1400.0 : 30.0;
  p.prior = default_prior(s.target);
  const Observables mid = observe(p, 0.5 * (p.prior.lo + p.prior.hi), s.froude);
  const double sz = 0.05 * mid.depth_m, st = 0.05 * mid.duration_s;

  // All random numbers first, in a fixed order.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> prior(p.prior.lo, p.prior.hi);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> truth(draws);
  std::vector<Problem> problems(draws, p);
  for (int i = 0; i < draws; ++i) {
    truth[i] = prior(rng);
    double fr = s.froude;
    if (p.known.froude_sigma > 0.0) fr = std::max(0.0, s.froude + p.known.froude_sigma * normal(rng));
    const Observables o = observe(p, truth[i], fr);
    problems[i].obs.depth_m = o.depth_m + sz * normal(rng);
    problems[i].obs.depth_sigma_m = sz;
    if (s.with_duration) {
      problems[i].obs.duration_s = o.duration_s + st * normal(rng);
      problems[i].obs.duration_sigma_s = st;
    }
  }
  // Each draw is solved as `regolith invert` solves it: by the front door, as a one-impact site
  // (which routes it to the single-impact grid), without the figure's density curve.
  SolveOptions opt;
  opt.grid.grid.curve_points = 0;
  std::vector<char> in68(draws, 0), in95(draws, 0), flagged(draws, 0);
  auto work = [&](int first, int step) {
    for (int i = first; i < draws; i += step) {
      SitePosterior post;
      try {
        post = solve(site_of(problems[i]), opt);
      } catch (const NoPosterior&) {
        if (on_draw) on_draw();
        continue;   // counts as not covered: a calibrated method must not do this
      }
      const ParameterSummary& q = post.parameters.at(0);
      flagged[i] = post.caveats.has(util::Flag::observations_inconsistent);
      in68[i] = q.ci68_lo <= truth[i] && truth[i] <= q.ci68_hi;
      in95[i] = q.ci95_lo <= truth[i] && truth[i] <= q.ci95_hi;
      if (on_draw) on_draw();
    }
  };
  threads = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t, threads);
  work(0, threads);
  for (auto& t : pool) t.join();
  CoverageResult r;
  r.setting = s;
  r.draws = draws;
  for (int i = 0; i < draws; ++i) {
    r.in68 += in68[i];
    r.in95 += in95[i];
    r.inconsistent += flagged[i];
  }
  return r;
}

std::vector<CoverageSetting> standard_coverage_settings() {
  std::vector<CoverageSetting> out;
  for (double g : {9.81, 0.006})
    for (double fr : {0.5, 3.0, 10.0})
      for (bool dur : {false, true}) out.push_back({Target::friction_angle, g, fr, dur, 0.0});
  for (double g : {9.81, 0.006})
    for (double fr : {0.5, 3.0, 10.0}) out.push_back({Target::bulk_density, g, fr, false, 0.0});
  out.push_back({Target::friction_angle, 9.81, 3.0, false, 0.05});
  out.push_back({Target::friction_angle, 9.81, 3.0, true, 0.05});
  return out;
}

}  // namespace regolith::inversion
