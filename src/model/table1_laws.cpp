// Table 1 laws: see drag_law.h, DRAG-LAWS.md and docs/drag-laws.md.
//
// Each law is m z'' = m g - f(z) - b z' - h z'^2 with its own f, b, h. With b = 0 the kinetic
// energy K = m v^2 / 2 obeys the linear equation dK/dz = m g - f(z) - beta K (beta = 2 h / m), so
//     K(z) = e^{-beta z} [ K0 + int_0^z (m g - f(s)) e^{beta s} ds ],
// and the depth of arrest is its first zero. Every depth below is that zero, written in closed
// form where one exists and otherwise found by a bracketed root, with the expressions arranged so
// that nothing cancels when a drag coefficient tends to zero.
#include "table1_laws.h"

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/scaled_kinetics.h"

namespace regolith::model::table1 {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// log1p(x) / x, exact at x = 0 (where a drag coefficient vanishes).
double log1p_over_x(double x) { return x == 0.0 ? 1.0 : std::log1p(x) / x; }

// (s - log1p(s)) / s^2: the direct form loses digits like 1 / s, so small s uses the series
// sum_{n>=2} (-s)^{n-2} / n (at s = 0.1 it has converged to 1e-17 after 16 terms).
double s_minus_log1p_over_s2(double s) {
  if (s < 0.1) {
    double sum = 0.0, power = 1.0;
    for (int n = 2; n < 40; ++n) {
      const double term = power / n;
      sum += term;
      if (std::fabs(term) < 1e-18) break;
      power *= -s;
    }
    return sum;
  }
  return (s - std::log1p(s)) / (s * s);
}

// (1 - x + x^2/2 - e^{-x}) / x^3 = sum_{j>=0} (-x)^j / (j+3)!, for x >= 0. The direct form
// subtracts O(1) terms from a result of order x^3 / 6, so below x = 1 the series is used.
double chi(double x) {
  if (x < 1.0) {
    double sum = 0.0, term = 1.0 / 6.0;
    for (int j = 0; j < 40; ++j) {
      sum += term;
      if (std::fabs(term) < 1e-18 * sum) break;
      term *= -x / (j + 4);
    }
    return sum;
  }
  return (1.0 - x + 0.5 * x * x - std::exp(-x)) / (x * x * x);
}

double phi1(double x) { return kinetics::phi1(x); }   // (1 - e^{-x}) / x
double phi2(double x) { return kinetics::phi2(x); }   // (e^{-x} - 1 + x) / x^2

// Root of f on [lo, hi] where f(lo) and f(hi) bracket zero. When rounding leaves both ends on
// one side, the root is within rounding of the end nearer zero, which is returned.
template <class F>
double bracketed_root(F f, double lo, double hi) {
  const double f_lo = f(lo), f_hi = f(hi);
  if (f_lo == 0.0) return lo;
  if (f_hi == 0.0) return hi;
  if ((f_lo > 0.0) == (f_hi > 0.0)) return std::fabs(f_lo) < std::fabs(f_hi) ? lo : hi;
  boost::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, lo, hi, f_lo, f_hi,
      boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 1), iters);
  return 0.5 * (r.first + r.second);
}

// The parts of every law that depend on the projectile and gravity only.
struct Body {
  double mass_kg, gravity_mps2;
  double weight_N() const { return mass_kg * gravity_mps2; }
  double kinetic_J(double speed_mps) const { return 0.5 * mass_kg * speed_mps * speed_mps; }
};

Body body_of(const LawContext& ctx) { return {ctx.projectile.mass_kg, ctx.gravity_mps2}; }
double mu_of(const LawContext& ctx) { return std::tan(ctx.material->friction_angle_rad); }
double rho_g_of(const LawContext& ctx) { return ctx.material->bulk_density_kgpm3; }

// ---------------------------------------------------------------------------------------------
// 1. Lohse et al. 2004: f = kappa z.
class Lohse2004 final : public DragLaw {
 public:
  Lohse2004(double kappa_Npm, Body body) : kappa_Npm_(kappa_Npm), body_(body) {}
  std::string name() const override { return "lohse2004"; }
  double friction_N(double z_m) const override { return kappa_Npm_ * z_m; }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    // kappa z^2 / 2 - m g z - K0 = 0; both terms of the positive root are positive.
    const double mg = body_.weight_N();
    return (mg + std::hypot(mg, std::sqrt(kappa_Npm_ * body_.mass_kg) * v_mps)) / kappa_Npm_;
  }

 private:
  double kappa_Npm_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 2. Kang et al. 2018: f = f0 + kappa rho_g g A z.
class Kang2018 final : public DragLaw {
 public:
  Kang2018(double f0_N, double stiffness_Npm, Body body)
      : f0_N_(f0_N), stiffness_Npm_(stiffness_Npm), body_(body) {}
  std::string name() const override { return "kang2018"; }
  double friction_N(double z_m) const override { return f0_N_ + stiffness_Npm_ * z_m; }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    // K z^2 / 2 - (m g - f0) z - K0 = 0. When f0 > m g the printed root subtracts two nearly
    // equal terms at low speed; its conjugate form m v^2 / ((f0 - m g) + sqrt(...)) does not.
    const double a = body_.weight_N() - f0_N_;
    const double r = std::hypot(a, std::sqrt(stiffness_Npm_ * body_.mass_kg) * v_mps);
    if (a >= 0.0) return (a + r) / stiffness_Npm_;
    return body_.mass_kg * v_mps * v_mps / (r - a);
  }

 private:
  double f0_N_, stiffness_Npm_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 3. Brzinski et al. 2013: f = c (D/2 - z/3) z^2 (c times the immersed cap volume) up to D/2,
// then c D^2 (z/4 - D/24), with c = alpha mu rho_g g pi. C^1 at D/2.
class Brzinski2013 final : public DragLaw {
 public:
  Brzinski2013(double c_Npm3, double diameter_m, Body body)
      : c_Npm3_(c_Npm3), d_m_(diameter_m), body_(body) {}
  std::string name() const override { return "brzinski2013"; }
  double friction_N(double z_m) const override {
    if (z_m <= 0.5 * d_m_) return c_Npm3_ * (0.5 * d_m_ - z_m / 3.0) * z_m * z_m;
    return c_Npm3_ * d_m_ * d_m_ * (0.25 * z_m - d_m_ / 24.0);
  }
  // The second derivative of f jumps where the sphere is half immersed.
  std::vector<double> kinks_m() const override { return {0.5 * d_m_}; }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    const double c = c_Npm3_, D = d_m_, mg = body_.weight_N(), K0 = body_.kinetic_J(v_mps);
    // Energy left at D/2: K(D/2) = K0 + m g D/2 - W(D/2), with W(D/2) = c D^4 / 64.
    const double E = K0 + 0.5 * mg * D - c * D * D * D * D / 64.0;
    if (E > 0.0) {
      // Past D/2, with u = z - D/2: (c D^2 / 8) u^2 + p u - E = 0, p = f(D/2) - m g. The
      // discriminant is a sum of positive terms; of the two forms of the root the one without
      // a difference is taken (the printed form in z cancels when the root is close to D/2).
      const double a = c * D * D / 8.0, p = c * D * D * D / 12.0 - mg;
      const double sq = std::sqrt(p * p + 4.0 * a * E);
      const double u = p >= 0.0 ? 2.0 * E / (p + sq) : (sq - p) / (2.0 * a);
      return 0.5 * D + u;
    }
    // Up to D/2 the work is W(z) = c z^3 (D/6 - z/12); W - m g z is convex, so the stop is its
    // one crossing of K0 (the quartic of DRAG-LAWS.md), found by a bracketed root. From rest
    // the trivial root z = 0 is divided out.
    if (K0 > 0.0)
      return bracketed_root(
          [&](double z) { return c * z * z * z * (D / 6.0 - z / 12.0) - mg * z - K0; }, 0.0,
          0.5 * D);
    return bracketed_root([&](double z) { return c * z * z * (D / 6.0 - z / 12.0) - mg; }, 0.0,
                          0.5 * D);
  }

 private:
  double c_Npm3_, d_m_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 4. de Bruyn & Walsh 2004 (Bingham): f = f0, b constant.
class DeBruynWalsh2004 final : public DragLaw {
 public:
  DeBruynWalsh2004(double f0_N, double b_kgps, Body body)
      : f0_N_(f0_N), b_kgps_(b_kgps), body_(body) {}
  std::string name() const override { return "de_bruyn_walsh2004"; }
  double friction_N(double) const override { return f0_N_; }
  double viscous_kgps(double) const override { return b_kgps_; }
  // f0 <= m g: the speed tends to (m g - f0) / b (at f0 = m g it decays exponentially and the
  // depth tends to m v_c / b, but no finite time brings it to rest).
  bool never_arrests() const override { return f0_N_ <= body_.weight_N(); }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    if (never_arrests()) return kInf;
    // z = (m a / b^2)(s - ln(1 + s)), s = b v / a, written as (m v^2 / a) (s - ln(1+s)) / s^2,
    // which holds down to b = 0 (constant friction: m v^2 / 2a).
    const double a = f0_N_ - body_.weight_N();
    const double s = b_kgps_ * v_mps / a;
    return body_.mass_kg * v_mps * v_mps / a * s_minus_log1p_over_s2(s);
  }

 private:
  double f0_N_, b_kgps_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 5. Clark & Behringer 2013: f = f0 (= f0_prime g, so that z / D depends on Fr only), h constant.
class ClarkBehringer2013 final : public DragLaw {
 public:
  ClarkBehringer2013(double f0_N, double h_kgpm, Body body)
      : f0_N_(f0_N), h_kgpm_(h_kgpm), body_(body) {}
  std::string name() const override { return "clark_behringer2013"; }
  double friction_N(double) const override { return f0_N_; }
  double inertial_kgpm(double) const override { return h_kgpm_; }
  bool never_arrests() const override { return f0_N_ <= body_.weight_N(); }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    if (never_arrests()) return kInf;
    // z = (m / 2h) ln(1 + h v^2 / a) = (m v^2 / 2a) log1p(x) / x, x = h v^2 / a: no 1/h blow-up.
    const double a = f0_N_ - body_.weight_N();
    return body_.mass_kg * v_mps * v_mps / (2.0 * a) * log1p_over_x(h_kgpm_ * v_mps * v_mps / a);
  }

 private:
  double f0_N_, h_kgpm_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 6. Katsuragi & Durian 2013: f = k z, k = alpha mu sqrt(rho_g rho_p) g A; h = eta mu rho_g A.
class KatsuragiDurian2013 final : public DragLaw {
 public:
  KatsuragiDurian2013(double k_Npm, double h_kgpm, double diameter_m, Body body)
      : k_Npm_(k_Npm), h_kgpm_(h_kgpm), d_m_(diameter_m), body_(body) {}
  std::string name() const override { return "katsuragi_durian2013"; }
  double friction_N(double z_m) const override { return k_Npm_ * z_m; }
  double inertial_kgpm(double) const override { return h_kgpm_; }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    // This is the Eq. 12 law's linear branch with no saturation, so its regime I depth (Lambert
    // W0, written without the cancellation of the printed form as h -> 0) applies. It is
    // evaluated in units of D; Z1 only has to lie beyond the stop, and the depth without
    // inertial drag (f = k z alone) bounds it.
    const double g = body_.gravity_mps2, D = d_m_;
    const double k_scaled = k_Npm_ * D / body_.weight_N();
    const double froude = v_mps / std::sqrt(g * D);
    const double no_drag_depth = (1.0 + std::sqrt(1.0 + k_scaled * froude * froude)) / k_scaled;
    const double Z1 = 2.0 * no_drag_depth;
    const ScaledDrag s{k_scaled * Z1, h_kgpm_ * D / body_.mass_kg, Z1};
    return depth_regime1_scaled(s, froude) * D;
  }

 private:
  double k_Npm_, h_kgpm_, d_m_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 7. Tsimring & Volfson 2005: Table 1 gives c z^2 for z << D and c z1^2 for z >> D, with
// c = alpha mu rho_g g D. Joined here as f = c min(z, z1)^2, continuous like Sunday's Eq. 2 (an
// interpolation chosen for this implementation, not the source's).
class TsimringVolfson2005 final : public DragLaw {
 public:
  TsimringVolfson2005(double c_Npm2, double z1_m, double h_kgpm, Body body)
      : c_Npm2_(c_Npm2), z1_m_(z1_m), h_kgpm_(h_kgpm), body_(body) {}
  std::string name() const override { return "tsimring_volfson2005"; }
  double friction_N(double z_m) const override {
    const double zc = std::min(z_m, z1_m_);
    return c_Npm2_ * zc * zc;
  }
  double inertial_kgpm(double) const override { return h_kgpm_; }
  std::vector<double> kinks_m() const override { return {z1_m_}; }
  bool never_arrests() const override { return saturated_N() <= body_.weight_N(); }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    if (never_arrests()) return kInf;
    const double mg = body_.weight_N(), K0 = body_.kinetic_J(v_mps);
    const double beta = 2.0 * h_kgpm_ / body_.mass_kg;
    // Regime I, x = beta z: K = K0 e^{-x} + m g z phi1(x) - 2 c z^3 chi(x), the DRAG-LAWS.md
    // expression with its 1/beta^3 terms summed into chi (finite at h = 0).
    auto K = [&](double z) {
      const double x = beta * z;
      return K0 * std::exp(-x) + mg * z * phi1(x) - 2.0 * c_Npm2_ * z * z * z * chi(x);
    };
    const double K1 = K(z1_m_);
    if (K1 <= 0.0) {
      // The stop lies where f >= m g, i.e. beyond sqrt(m g / c), and K > 0 before it.
      return bracketed_root(K, std::sqrt(mg / c_Npm2_), z1_m_);
    }
    // Past z1 the friction is constant: the Clark-Behringer depth from z1 with K(z1).
    const double a = saturated_N() - mg;
    const double v1_sq = 2.0 * K1 / body_.mass_kg;
    return z1_m_ + body_.mass_kg * v1_sq / (2.0 * a) * log1p_over_x(h_kgpm_ * v1_sq / a);
  }

 private:
  double saturated_N() const { return c_Npm2_ * z1_m_ * z1_m_; }
  double c_Npm2_, z1_m_, h_kgpm_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 8. Ambroso et al. 2005: Table 1's expression is taken as f(z) and used with + h v^2:
// f = m g {[3 (z/z0)^2 - 1] e^{-beta z} + 1}. Then e^{beta z} K = K0 + m g z - m g z^3 / z0^2,
// so the stop obeys z^3 = z0^2 (z + v^2 / 2g) whatever h (Uehara's d ~ H^{1/3}).
class Ambroso2005 final : public DragLaw {
 public:
  Ambroso2005(double z0_m, double h_kgpm, Body body)
      : z0_m_(z0_m), h_kgpm_(h_kgpm), body_(body) {}
  std::string name() const override { return "ambroso2005"; }
  double friction_N(double z_m) const override {
    // 1 - e^{-beta z} by expm1, so that f(0) = 0 and f is accurate near the surface.
    const double x = 2.0 * h_kgpm_ / body_.mass_kg * z_m;
    const double r = z_m / z0_m_;
    return body_.weight_N() * (-std::expm1(-x) + 3.0 * r * r * std::exp(-x));
  }
  double inertial_kgpm(double) const override { return h_kgpm_; }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    // The cubic's one positive root, trigonometric below r = 1 and hyperbolic above.
    const double drop_height_m = v_mps * v_mps / (2.0 * body_.gravity_mps2);
    const double r = 1.5 * std::sqrt(3.0) * drop_height_m / z0_m_;
    const double scale = 2.0 * z0_m_ / std::sqrt(3.0);
    return r <= 1.0 ? scale * std::cos(std::acos(r) / 3.0) : scale * std::cosh(std::acosh(r) / 3.0);
  }

 private:
  double z0_m_, h_kgpm_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// 9. Pacheco-Vazquez et al. 2011: f = kappa lambda (1 - e^{-z/lambda}), saturating at the
// Janssen-limited kappa lambda.
class PachecoVazquez2011 final : public DragLaw {
 public:
  PachecoVazquez2011(double kappa_Npm, double lambda_m, double h_kgpm, Body body)
      : kappa_Npm_(kappa_Npm), lambda_m_(lambda_m), h_kgpm_(h_kgpm), body_(body) {}
  std::string name() const override { return "pacheco_vazquez2011"; }
  double friction_N(double z_m) const override {
    return -saturated_N() * std::expm1(-z_m / lambda_m_);
  }
  double inertial_kgpm(double) const override { return h_kgpm_; }
  // m g >= kappa lambda: "infinite penetration" (the critical mass of the source).
  bool never_arrests() const override { return body_.weight_N() >= saturated_N(); }
  std::optional<double> closed_form_depth_m(double v_mps) const override {
    if (never_arrests()) return kInf;
    const double mg = body_.weight_N(), K0 = body_.kinetic_J(v_mps), lam = lambda_m_;
    const double beta = 2.0 * h_kgpm_ / body_.mass_kg, nu = 1.0 / lam;
    const double kl = saturated_N();
    // K(z) = K0 e^{-beta z} + m g z phi1(beta z) - kappa lambda J(z), J = int_0^z (1 - e^{-s/lam})
    // e^{-beta (z - s)} ds. At h = 0, J = lam u^2 phi2(u) (u = z / lam) and nothing cancels: that
    // is the root the W0 closed form of DRAG-LAWS.md expresses. At h > 0 J is the difference of
    // two exponential integrals, each scaled so that nothing overflows; they cancel to about
    // lam / z relative, the price of having no closed form.
    auto K = [&](double z) {
      double J;
      if (beta == 0.0) {
        const double u = z * nu;
        J = lam * u * u * phi2(u);
      } else {
        J = z * phi1(beta * z) -
            std::exp(-std::min(beta, nu) * z) * z * phi1(std::fabs(beta - nu) * z);
      }
      return K0 * std::exp(-beta * z) + mg * z * phi1(beta * z) - kl * J;
    };
    // f reaches m g at z* = lam ln(kappa lambda / (kappa lambda - m g)); the stop lies beyond
    // it. Without drag the stop is below lam r (1 + K0 / (kappa lambda^2)), r = kappa lambda /
    // (kappa lambda - m g) (from e^{-u} > 0), and drag only makes it shallower.
    const double a = kl - mg;
    const double z_star = -lam * std::log1p(-mg / kl);
    double z_hi = lam * (kl / a) * (1.0 + K0 / (kl * lam));
    for (int i = 0; i < 8 && K(z_hi) > 0.0; ++i) z_hi *= 2.0;   // rounding at the bound only
    return bracketed_root(K, z_star, z_hi);
  }

 private:
  double saturated_N() const { return kappa_Npm_ * lambda_m_; }
  double kappa_Npm_, lambda_m_, h_kgpm_;
  Body body_;
};

// ---------------------------------------------------------------------------------------------
// Builders: parameters arrive validated (ParameterValues), the context checked by make_law().

std::unique_ptr<DragLaw> build_lohse(const ParameterValues& p, const LawContext& ctx) {
  return std::make_unique<Lohse2004>(p.at("kappa"), body_of(ctx));
}

std::unique_ptr<DragLaw> build_kang(const ParameterValues& p, const LawContext& ctx) {
  const double stiffness =
      p.at("kappa") * rho_g_of(ctx) * ctx.gravity_mps2 * ctx.projectile.area();
  return std::make_unique<Kang2018>(p.at("f0"), stiffness, body_of(ctx));
}

std::unique_ptr<DragLaw> build_brzinski(const ParameterValues& p, const LawContext& ctx) {
  const double c = p.at("alpha") * mu_of(ctx) * rho_g_of(ctx) * ctx.gravity_mps2 * kPi;
  return std::make_unique<Brzinski2013>(c, ctx.projectile.diameter_m, body_of(ctx));
}

std::unique_ptr<DragLaw> build_de_bruyn_walsh(const ParameterValues& p, const LawContext& ctx) {
  return std::make_unique<DeBruynWalsh2004>(p.at("f0"), p.at("b"), body_of(ctx));
}

std::unique_ptr<DragLaw> build_clark_behringer(const ParameterValues& p, const LawContext& ctx) {
  return std::make_unique<ClarkBehringer2013>(p.at("f0_prime") * ctx.gravity_mps2, p.at("h"),
                                              body_of(ctx));
}

std::unique_ptr<DragLaw> build_katsuragi_durian(const ParameterValues& p, const LawContext& ctx) {
  const double mu = mu_of(ctx), rho_g = rho_g_of(ctx), area = ctx.projectile.area();
  const double k = p.at("alpha") * mu * std::sqrt(rho_g * ctx.projectile.density()) *
                   ctx.gravity_mps2 * area;
  const double h = p.at("eta") * mu * rho_g * area;   // with mu, as Sunday's Eq. 11 (see docs)
  return std::make_unique<KatsuragiDurian2013>(k, h, ctx.projectile.diameter_m, body_of(ctx));
}

std::unique_ptr<DragLaw> build_tsimring_volfson(const ParameterValues& p, const LawContext& ctx) {
  const double c = p.at("alpha") * mu_of(ctx) * rho_g_of(ctx) * ctx.gravity_mps2 *
                   ctx.projectile.diameter_m;
  return std::make_unique<TsimringVolfson2005>(c, p.at("z1"), p.at("h"), body_of(ctx));
}

std::unique_ptr<DragLaw> build_ambroso(const ParameterValues& p, const LawContext& ctx) {
  return std::make_unique<Ambroso2005>(p.at("z0"), p.at("h"), body_of(ctx));
}

std::unique_ptr<DragLaw> build_pacheco_vazquez(const ParameterValues& p, const LawContext& ctx) {
  return std::make_unique<PachecoVazquez2011>(p.at("kappa"), p.at("lambda"), p.at("h"),
                                              body_of(ctx));
}

ParameterSpec required(std::string key, std::string unit, std::string meaning,
                       bool zero_allowed = false) {
  return {{std::move(key), std::move(unit), std::nullopt, std::move(meaning)}, zero_allowed};
}
ParameterSpec with_default(std::string key, std::string unit, double value, std::string meaning,
                           bool zero_allowed = false) {
  return {{std::move(key), std::move(unit), value, std::move(meaning)}, zero_allowed};
}
constexpr bool kZeroAllowed = true;
}  // namespace

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = {
      {"lohse2004",
       "Table 1 row 1: Lohse et al. 2004, Nature 432, 689 (printed depth)",
       "f = kappa z; b = 0; h = 0",
       false,
       {required("kappa", "N/m",
                 "friction stiffness of the bed; about 12-13 N/m for Lohse's loose sand at 1 g "
                 "(estimated from the reported sinkage), unknown elsewhere")},
       build_lohse},
      {"kang2018",
       "Table 1 row 2: Kang et al. 2018, Nat. Commun. 9, 1",
       "f = f0 + kappa rho_g g A z; b = 0; h = 0",
       true,
       {required("kappa", "dimensionless",
                 "slope of the steady force in units of rho_g g A (depends on the friction "
                 "angle only)"),
        with_default("f0", "N", 0.0,
                     "intercept of the steady linear force branch; 0: the force starts at zero",
                     kZeroAllowed)},
       build_kang, true, false},
      {"brzinski2013",
       "Table 1 row 3: Brzinski et al. 2013, Phys. Rev. Lett. 111, 168002",
       "f = alpha mu rho_g g pi (D/2 - z/3) z^2 for z <= D/2, "
       "alpha mu rho_g g pi D^2 (z/4 - D/24) beyond; b = 0; h = 0",
       true,
       {required("alpha", "dimensionless",
                 "friction factor; published as nearly constant and greater than one, no value")},
       build_brzinski},
      {"de_bruyn_walsh2004",
       "Table 1 row 4: de Bruyn & Walsh 2004, Can. J. Phys. 82, 439 (printed depth)",
       "f = f0; b = b; h = 0 (Bingham)",
       false,
       {required("f0", "N", "constant quasi-static friction"),
        required("b", "kg/s", "viscous drag coefficient", kZeroAllowed)},
       build_de_bruyn_walsh},
      {"clark_behringer2013",
       "Table 1 row 5: Clark & Behringer 2013, Europhys. Lett. 101, 64001 (printed depth)",
       "f = f0_prime g; b = 0; h = h",
       false,
       {with_default("f0_prime", "kg", 4.07,
                     "constant friction divided by g (Sunday et al. 2022 glass-bead fit, 1 kg, "
                     "10 cm sphere)"),
        with_default("h", "kg/m", 16.6,
                     "inertial drag coefficient (same fit: 1.66 kg / 0.1 m)", kZeroAllowed)},
       build_clark_behringer},
      {"katsuragi_durian2013",
       "Table 1 row 6: Katsuragi & Durian 2013, Phys. Rev. E 87, 052208 (printed depth)",
       "f = alpha mu sqrt(rho_g rho_p) g A z; b = 0; h = eta mu rho_g A",
       true,
       {with_default("alpha", "dimensionless", 8.0,
                     "friction factor (Katsuragi & Durian; Sunday et al. 2022 fit: 19.6)"),
        with_default("eta", "dimensionless", 2.7,
                     "inertial drag factor, multiplied by mu (Katsuragi & Durian; Sunday et al. "
                     "2022 fit: 3.7)")},
       build_katsuragi_durian, true, true},
      {"tsimring_volfson2005",
       "Table 1 row 7: Tsimring & Volfson 2005, Powders & Grains 2, 1215",
       "f = alpha mu rho_g g D min(z, z1)^2 (interpolation chosen here); b = 0; h = h",
       true,
       {required("alpha", "dimensionless", "friction factor; no published value"),
        required("z1", "m", "depth where the friction saturates; no published value"),
        required("h", "kg/m", "inertial drag coefficient; no published value", kZeroAllowed)},
       build_tsimring_volfson},
      {"ambroso2005",
       "Table 1 row 8: Ambroso et al. 2005, Phys. Rev. E 72, 041305",
       "f = m g {[3 (z/z0)^2 - 1] exp(-2 h z / m) + 1}; b = 0; h = h",
       false,
       {required("z0", "m", "sinkage when released at rest at the surface"),
        required("h", "kg/m", "inertial drag coefficient (also shapes f)", kZeroAllowed)},
       build_ambroso},
      {"pacheco_vazquez2011",
       "Table 1 row 9: Pacheco-Vazquez et al. 2011, Phys. Rev. Lett. 106, 218001",
       "f = kappa lambda (1 - exp(-z / lambda)); b = 0; h = h",
       false,
       {required("kappa", "N/m", "friction stiffness near the surface"),
        required("lambda", "m", "Janssen screening length, set by the container"),
        with_default("h", "kg/m", 0.0,
                     "inertial drag coefficient; 0: the quasi-static law the source measured "
                     "(projectiles released at rest)",
                     kZeroAllowed)},
       build_pacheco_vazquez},
  };
  return table;
}

}  // namespace regolith::model::table1
