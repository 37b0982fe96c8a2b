#include "regolith/model/prediction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "regolith/model/eq12_duration.h"

namespace regolith::model {

const char* regime_name(PredictedRegime r) {
  switch (r) {
    case PredictedRegime::I: return "I";
    case PredictedRegime::II: return "II";
    case PredictedRegime::no_arrest: return "no_arrest";
    case PredictedRegime::arrest: return "arrest";
  }
  return "?";
}

namespace {

PredictedRegime predicted(Regime r) {
  switch (r) {
    case Regime::I: return PredictedRegime::I;
    case Regime::II: return PredictedRegime::II;
    case Regime::no_arrest: return PredictedRegime::no_arrest;
  }
  return PredictedRegime::no_arrest;
}
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) { return message_number(v, 4); }

// Scales between SI and the integrator's units for one projectile at one gravity.
struct Units {
  double length_m, time_s, speed_mps, accel_mps2;
  Units(double diameter_m, double gravity_mps2)
      : length_m(diameter_m),
        time_s(std::sqrt(diameter_m / gravity_mps2)),
        speed_mps(std::sqrt(gravity_mps2 * diameter_m)),
        accel_mps2(gravity_mps2) {}
  integrate::Sample to_si(const integrate::Sample& s) const {
    return {s.t * time_s, s.z * length_m, s.v * speed_mps, s.a * accel_mps2};
  }
};

// Watched functions shared by every ODE run: [0] deceleration (its upward crossing is the speed
// peak), [1] vstar - v (its upward crossing is the t_stop_vstar end), [2] f - h v^2 (z_h).
template <class Accel, class FrictionMinusInertia>
struct Watch3 {
  const Accel& accel;
  FrictionMinusInertia fmi;
  double vstar;
  std::array<double, 3> operator()(double z, double v) const {
    return {-accel(z, v), vstar - v, fmi(z, v)};
  }
};

template <class Accel, class FMI>
void fill_from_ode(Prediction& p, const Accel& accel, const FMI& fmi, double v0,
                   const std::vector<double>& kinks, const Units& u, const PredictOptions& opt,
                   double depth_limit, bool never_arrests = false) {
  integrate::Options o = opt.ode;
  o.z_max = std::min(o.z_max, depth_limit);
  o.track_peak_deceleration = true;
  const Watch3<Accel, FMI> watch{accel, fmi, opt.vstar_threshold};
  const auto r = integrate::trajectory(accel, v0, kinks, o, watch, std::vector<double>{},
                                       [](const integrate::Sample&) {});
  p.method = "ode";
  using integrate::Termination;
  if (r.status == Termination::never_moved) {
    p.z_stop_m = p.t_stop_s = p.t_stop_vstar_s = 0.0;
    p.a_peak_mps2 = -accel(0.0, 0.0) * u.accel_mps2;
    p.z_h_m = 0.0;
    p.caveats.warnings.push_back("released at rest where friction already holds the weight: no motion");
    return;
  }
  if (r.status == Termination::stopped && never_arrests) {
    // The law's own condition says it never stops: a stop found by the integrator is the speed
    // creeping to zero at the asymptote (e.g. Bingham friction equal to the weight).
    p.regime = PredictedRegime::no_arrest;
    p.z_stop_m = p.t_stop_s = p.t_stop_vstar_s = kInf;
    p.a_peak_mps2 = std::max(r.peak_deceleration, 0.0) * u.accel_mps2;
    p.z_h_m = fmi(0.0, v0) >= 0.0 ? 0.0 : r.watch_z[2] * u.length_m;
    p.caveats.warnings.push_back("the law's no-arrest condition holds; the integrator's apparent stop at " +
                         num(r.z_end) + " D is the asymptote");
    return;
  }
  if (r.status != Termination::stopped) {
    if (r.status != Termination::depth_limit && r.status != Termination::time_limit)
      throw NumericalLimit(std::string("the ODE could not finish this case (") +
                           integrate::termination_name(r.status) + " at " + num(r.z_end) + " D)");
    p.regime = PredictedRegime::no_arrest;
    p.z_stop_m = p.t_stop_s = p.t_stop_vstar_s = kInf;
    p.a_peak_mps2 = std::max(r.peak_deceleration, 0.0) * u.accel_mps2;
    p.z_h_m = fmi(0.0, v0) >= 0.0 ? 0.0 : r.watch_z[2] * u.length_m;
    p.caveats.warnings.push_back("no arrest within " + num(r.z_end) + " D (ODE " +
                         integrate::termination_name(r.status) + ")");
    return;
  }
  if (!(std::isfinite(r.z_end) && std::isfinite(r.t_end)))
    throw NumericalLimit("the ODE could not finish this case (non-finite stop)");
  p.z_stop_m = r.z_end * u.length_m;
  p.t_stop_s = r.t_end * u.time_s;
  const double t_peak = -accel(0.0, v0) >= 0.0 ? 0.0 : r.watch_t[0];
  const double t_vstar = std::isfinite(r.watch_t[1]) ? r.watch_t[1] : t_peak;
  p.t_stop_vstar_s = t_vstar * u.time_s;
  p.a_peak_mps2 = r.peak_deceleration * u.accel_mps2;
  p.z_h_m = fmi(0.0, v0) >= 0.0 ? 0.0 : r.watch_z[2] * u.length_m;
}

void finish(Prediction& p, const Units& u) {
  p.z_stop_over_d = p.z_stop_m / u.length_m;
  p.t_stop_scaled = p.t_stop_s / u.time_s;
}
}  // namespace

std::vector<std::string> calibration_warnings(const Projectile& proj,
                                              const std::optional<Material>& mat, double froude) {
  std::vector<std::string> w;
  if (froude > kTestedFroudeMax)
    w.push_back("Fr = " + num(froude) +
                " > 10: beyond the range the model was tested on (paper Sect. 4.3); extrapolated");
  const double rho_p = proj.density();
  if (rho_p < kSolidDensityMin || rho_p > kSolidDensityMax)
    w.push_back("projectile density " + num(rho_p) +
                " kg/m^3 is far from any solid material (tested: 1910 kg/m^3)");
  if (mat && (mat->bulk_density_kgpm3 < kRegolithDensityMin || mat->bulk_density_kgpm3 > kRegolithDensityMax))
    w.push_back("bulk density " + num(mat->bulk_density_kgpm3) +
                " kg/m^3 is outside 300-3500 kg/m^3, the range of planetary regoliths");
  return w;
}

std::string PredictOptions::check() const {
  if (std::string bad = ode.check(); !bad.empty()) return "ode: " + bad;
  if (!(vstar_threshold > 0.0 && vstar_threshold < 1.0)) return "vstar_threshold must lie in (0, 1)";
  if (!(no_arrest_depth_limit > 0.0 && std::isfinite(no_arrest_depth_limit)))
    return "no_arrest_depth_limit must be a finite number > 0";
  return "";
}

Prediction predict_eq12(const Eq12Drag& d, double froude, const PredictOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("predict options: " + bad);
  const ScaledDrag s = scaled(d);
  const Units u(d.diameter_m, d.gravity_mps2);
  Prediction p;
  p.froude = froude;
  p.law = "sunday2022";
  p.f_o_N = d.f_o_N;
  p.h_kgpm = d.h_kgpm;
  p.z_1_m = d.z_1_m;
  const Regime regime = regime_of(s, froude);
  // No arrest at this F means no arrest at any Fr: there is no transition to report.
  if (regime != Regime::no_arrest) p.fr_transition = fr_transition(s);
  if (p.fr_transition && std::isinf(*p.fr_transition))
    p.caveats.warnings.push_back("fr_transition = 10^" + num(log10_fr_transition(s)) +
                         " exceeds the double range");
  p.regime = predicted(regime);
  if (regime == Regime::no_arrest)
    p.caveats.warnings.push_back("f_o <= m g: saturated friction never exceeds the weight, the projectile "
                         "does not stop (terminal speed " +
                         num(std::sqrt((1.0 - s.F) / s.H) * u.speed_mps) + " m/s)");

  if (opt.method == Method::ode) {
    const double F = s.F, H = s.H, Z1 = s.Z1;
    auto accel = [F, H, Z1](double z, double v) {
      return 1.0 - F * std::min(z / Z1, 1.0) - H * v * v;
    };
    auto fmi = [F, H, Z1](double z, double v) { return F * std::min(z / Z1, 1.0) - H * v * v; };
    fill_from_ode(p, accel, fmi, froude, {Z1}, u, opt, opt.no_arrest_depth_limit);
    p.regime = predicted(regime);   // the law's regimes are defined by its closed form
    finish(p, u);
    return p;
  }
  p.method = "closed";
  p.z_stop_m = depth_scaled_lanes(s, froude) * u.length_m;   // as a column of cases gives it
  const Durations t = durations_scaled(s, froude, opt.vstar_threshold);
  p.t_stop_s = t.t_stop * u.time_s;
  p.t_stop_vstar_s = t.t_vstar * u.time_s;
  p.a_peak_mps2 = peak_deceleration_scaled(s, froude) * u.accel_mps2;
  p.z_h_m = inertial_crossover_depth_scaled(s, froude) * u.length_m;
  finish(p, u);
  return p;
}

namespace {
// A Table 1 law in the integrator's units.
struct ScaledLaw {
  const DragLaw& law;
  double m, g, D, sqrt_gD;
  double friction(double z) const { return law.friction_N(z * D) / (m * g); }
  double operator()(double z, double v) const {
    const double zs = z * D;
    return 1.0 - (law.friction_N(zs) + law.viscous_kgps(zs) * sqrt_gD * v +
                  law.inertial_kgpm(zs) * g * D * v * v) /
                     (m * g);
  }
};
}  // namespace

Prediction predict_law(const DragLaw& law, const LawContext& ctx, double froude,
                       const PredictOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("predict options: " + bad);
  if (opt.method == Method::closed)
    throw std::invalid_argument("method = closed is only available for law sunday2022; use ode");
  const double D = ctx.projectile.diameter_m, g = ctx.gravity_mps2, m = ctx.projectile.mass_kg;
  const Units u(D, g);
  Prediction p;
  p.froude = froude;
  p.law = law.name();
  const ScaledLaw accel{law, m, g, D, std::sqrt(g * D)};
  auto fmi = [&accel, &law, m, D](double z, double v) {
    return accel.friction(z) - law.inertial_kgpm(z * D) * D * v * v / m;
  };
  std::vector<double> kinks;
  for (double k : law.kinks_m()) kinks.push_back(k / D);
  // A law that always stops may stop deeper than the no-arrest limit: extend it past its own
  // closed-form depth where it has one.
  double limit = opt.no_arrest_depth_limit;
  if (const auto z = law.closed_form_depth_m(froude * u.speed_mps); z && std::isfinite(*z))
    limit = std::max(limit, 2.0 * *z / D);
  fill_from_ode(p, accel, fmi, froude, kinks, u, opt, limit, law.never_arrests());
  // The ODE decides only no_arrest; otherwise the depth against the law's first kink does.
  if (p.regime != PredictedRegime::no_arrest) {
    if (kinks.empty())
      p.regime = PredictedRegime::arrest;
    else
      p.regime = p.z_stop_m <= kinks.front() * D ? PredictedRegime::I : PredictedRegime::II;
  }
  finish(p, u);
  return p;
}

namespace {
// The sample instants before the end (the end itself is the run's last row), scaled units.
std::vector<double> sample_times(double t_end, double v0, int n, SampleSpacing spacing) {
  std::vector<double> times;
  if (spacing == SampleSpacing::linear || !(t_end > 0.0)) {
    for (int i = 0; i + 1 < n; ++i) times.push_back(t_end * i / (n - 1));
    return times;
  }
  // Contact time D / v_c in units of sqrt(D / g) is 1 / Fr; a drop from rest (Fr = 0) has the
  // free-fall scale 1. A thousandth of it resolves the first deceleration; 1e-6 of the run keeps
  // the ratio between neighbours below 1 % at the default 2000 rows.
  const double t_contact = v0 > 1.0 ? 1.0 / v0 : 1.0;
  const double t_first = std::min(1e-3 * t_contact, 1e-6 * t_end);
  times.push_back(0.0);
  const double log_ratio = std::log(t_end / t_first);
  for (int i = 1; i + 1 < n; ++i)
    times.push_back(t_first * std::exp(log_ratio * (i - 1) / (n - 2)));
  return times;
}

template <class Accel>
Trajectory sampled_run(const Accel& accel, double v0, const std::vector<double>& kinks,
                       const Units& u, int samples, const PredictOptions& opt) {
  integrate::Options o = opt.ode;
  o.z_max = std::min(o.z_max, opt.no_arrest_depth_limit);
  // First pass finds the end; the second, with the same steps, samples up to it.
  const auto first = integrate::trajectory(accel, v0, kinks, o);
  const std::vector<double> times = sample_times(first.t_end, v0, std::max(samples, 2), opt.spacing);
  Trajectory tr;
  const auto second = integrate::trajectory(accel, v0, kinks, o, integrate::NoWatch{}, times,
                                            [&](const integrate::Sample& s) {
                                              tr.samples.push_back(u.to_si(s));
                                            });
  tr.status = second.status;
  // A history cut short by the integrator's limits is not the collision: no partial trace.
  using integrate::Termination;
  if (tr.status == Termination::step_cap || tr.status == Termination::step_failure ||
      tr.status == Termination::non_finite)
    throw NumericalLimit(std::string("the ODE could not finish this trajectory (") +
                         integrate::termination_name(tr.status) + " at " + num(second.z_end) +
                         " D)");
  for (const auto& x : tr.samples)
    if (!(std::isfinite(x.t) && std::isfinite(x.z) && std::isfinite(x.v) && std::isfinite(x.a)))
      throw NumericalLimit("the ODE could not finish this trajectory (a non-finite sample)");
  return tr;
}
}  // namespace

Trajectory trajectory_eq12(const Eq12Drag& d, double froude, int samples,
                           const PredictOptions& opt) {
  const ScaledDrag s = scaled(d);
  const double F = s.F, H = s.H, Z1 = s.Z1;
  auto accel = [F, H, Z1](double z, double v) {
    return 1.0 - F * std::min(z / Z1, 1.0) - H * v * v;
  };
  return sampled_run(accel, froude, {Z1}, Units(d.diameter_m, d.gravity_mps2), samples, opt);
}

Trajectory trajectory_law(const DragLaw& law, const LawContext& ctx, double froude, int samples,
                          const PredictOptions& opt) {
  const double D = ctx.projectile.diameter_m, g = ctx.gravity_mps2, m = ctx.projectile.mass_kg;
  const ScaledLaw accel{law, m, g, D, std::sqrt(g * D)};
  std::vector<double> kinks;
  for (double k : law.kinks_m()) kinks.push_back(k / D);
  return sampled_run(accel, froude, kinks, Units(D, g), samples, opt);
}

}  // namespace regolith::model
