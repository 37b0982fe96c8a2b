#include "regolith/dem/contact.h"

#include <boost/math/special_functions/beta.hpp>
#include <boost/math/tools/roots.hpp>
#include <boost/numeric/odeint.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <sstream>

namespace regolith::dem {

namespace {

std::string bad(const std::string& field, double v, const std::string& range) {
  std::ostringstream os;
  os << field << " = " << v << " is out of range; accepted: " << range;
  return os.str();
}

std::string check_material(const std::string& name, const Material& m) {
  if (!(m.density_kgpm3 > 0.0) || !std::isfinite(m.density_kgpm3))
    return bad(name + ".density_kgpm3", m.density_kgpm3, "> 0, finite");
  if (!(m.youngs_modulus_Pa > 0.0) || !std::isfinite(m.youngs_modulus_Pa))
    return bad(name + ".youngs_modulus_Pa", m.youngs_modulus_Pa, "> 0, finite");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    return bad(name + ".poisson_ratio", m.poisson_ratio, "-1 < nu < 0.5");
  return {};
}

std::string check_law(const std::string& name, const PairLaw& l) {
  if (!(l.restitution >= 0.05 && l.restitution <= 1.0))
    return bad(name + ".restitution", l.restitution, "0.05 to 1");
  if (!(l.friction >= 0.0) || !std::isfinite(l.friction))
    return bad(name + ".friction", l.friction, ">= 0, finite");
  if (!(l.rolling_friction >= 0.0) || !std::isfinite(l.rolling_friction))
    return bad(name + ".rolling_friction", l.rolling_friction, ">= 0, finite");
  return {};
}

}  // namespace

std::string ContactParameters::check() const {
  for (const auto& [n, m] : {std::pair{"bead", &bead}, {"projectile", &projectile}, {"wall", &wall}})
    if (auto e = check_material(n, *m); !e.empty()) return e;
  for (const auto& [n, l] : {std::pair{"bead_bead", &bead_bead}, {"bead_wall", &bead_wall},
                             {"bead_projectile", &bead_projectile}})
    if (auto e = check_law(n, *l); !e.empty()) return e;
  return {};
}

PairCoefficients pair_coefficients(const Material& a, const Material& b, const PairLaw& law) {
  PairCoefficients pc;
  pc.e_eff_Pa = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                       (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
  pc.g_eff_Pa = 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus_Pa +
                       2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus_Pa);
  pc.damping = damping_for_restitution(law.restitution);
  pc.friction = law.friction;
  pc.rolling_friction = law.rolling_friction;
  pc.kt_over_kn = 6.0 * pc.g_eff_Pa / pc.e_eff_Pa;
  // gamma_t = c sqrt(2/3) sqrt(m* k_t): with k_t = (6 G*/E*) k_n that is c sqrt(4 G*/E*) sqrt(m* k_n).
  pc.tangential_damping = pc.damping * std::sqrt(4.0 * pc.g_eff_Pa / pc.e_eff_Pa);
  return pc;
}

namespace {
DimensionlessCollision integrate_collision(double c);
}

DimensionlessCollision dimensionless_collision(double c) {
  // Memoized: scenes ask for the same few dampings again and again.
  static std::mutex mutex;
  static std::map<double, DimensionlessCollision> memo;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = memo.find(c); it != memo.end()) return it->second;
  }
  const DimensionlessCollision r = integrate_collision(c);
  std::lock_guard<std::mutex> lock(mutex);
  memo[c] = r;
  return r;
}

namespace {
DimensionlessCollision integrate_collision(double c) {
  // Fixed-step RK4 (Boost.Odeint) with the contact end located by linear interpolation between
  // steps: with h = 5e-5 the restitution and duration are good to about 1e-8, far below what any
  // test or run needs, and one call costs about a millisecond.
  using State = std::array<double, 2>;
  auto force = [c](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double f = x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * v;
    return f > 0.0 ? f : 0.0;
  };
  auto rhs = [&](const State& s, State& d, double) {
    d[0] = s[1];
    d[1] = -force(s[0], s[1]);
  };
  boost::numeric::odeint::runge_kutta4<State> stepper;
  State s{0.0, 1.0};
  const double h = 5e-5;
  double t = 0.0;
  for (std::int64_t i = 0; i < 50'000'000; ++i) {
    const State prev = s;
    stepper.do_step(rhs, s, t, h);
    t += h;
    if (s[1] >= 0.0) continue;   // still approaching: the contact cannot end yet
    // Unloading: the contact ends where the overlap closes or the clamped force reaches zero
    // (after which the bodies part at constant speed).
    const double f_prev = prev[0] > 0.0 ? prev[0] * std::sqrt(prev[0]) +
                                              c * std::sqrt(std::sqrt(prev[0])) * prev[1]
                                        : 0.0;
    const double f_now = s[0] > 0.0 ? s[0] * std::sqrt(s[0]) + c * std::sqrt(std::sqrt(s[0])) * s[1]
                                    : -1.0;
    if (s[0] > 0.0 && f_now > 0.0) continue;
    // Where in the step it ended: the overlap's zero, or the force's zero.
    const double frac = s[0] <= 0.0 ? prev[0] / (prev[0] - s[0]) : f_prev / (f_prev - f_now);
    const double v_end = prev[1] + frac * (s[1] - prev[1]);
    return {-v_end, t - h + frac * h};
  }
  return {0.0, t};
}
}  // namespace

double damping_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  // Memoized: a scene asks for the same two or three restitutions many times.
  static std::mutex mutex;
  static std::map<double, double> memo;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = memo.find(e); it != memo.end()) return it->second;
  }
  // The restitution falls monotonically with c; bracket and solve with TOMS 748.
  auto f = [e](double c) { return integrate_collision(c).restitution - e; };
  double hi = 1.0;
  while (f(hi) > 0.0) hi *= 2.0;
  boost::math::tools::eps_tolerance<double> tol(36);
  std::uintmax_t it = 100;
  const auto r = boost::math::tools::toms748_solve(f, 0.0, hi, 1.0 - e, f(hi), tol, it);
  const double c = 0.5 * (r.first + r.second);
  std::lock_guard<std::mutex> lock(mutex);
  memo[e] = c;
  return c;
}

double hertz_dimensionless_contact_time() {
  return 2.0 * std::pow(1.25, 0.4) * 0.4 * boost::math::beta(0.4, 0.5);
}

double contact_time_s(const PairCoefficients& pc, double r_eff, double m_eff, double v) {
  const double k = (4.0 / 3.0) * pc.e_eff_Pa * std::sqrt(r_eff);
  const double length = std::pow(m_eff * v * v / k, 0.4);
  return dimensionless_collision(pc.damping).contact_time * length / v;
}

double youngs_modulus_for_contact_time(double t_c, double e, double nu, double r_eff, double m_eff,
                                       double v) {
  const double tau = dimensionless_collision(damping_for_restitution(e)).contact_time;
  const double length = v * t_c / tau;
  const double k = m_eff * v * v / std::pow(length, 2.5);
  const double e_eff = 0.75 * k / std::sqrt(r_eff);
  return 2.0 * (1.0 - nu * nu) * e_eff;   // E* = E / (2 (1 - nu^2)) for two equal materials
}

double linear_spring_restitution(double c) {
  const double beta = c / std::sqrt(5.0);   // gamma_n = 2 sqrt(5/6) beta sqrt(1.5 k_n m*)
  if (beta >= 1.0) return 0.0;
  return std::exp(-M_PI * beta / std::sqrt(1.0 - beta * beta));
}

}  // namespace regolith::dem
