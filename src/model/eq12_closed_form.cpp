#include "regolith/model/eq12_closed_form.h"

#include <boost/math/special_functions/lambert_w.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/scaled_kinetics.h"

namespace regolith::model {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kE = 2.71828182845904523536;

// (1 - w) e^{w} - 1 without cancellation for small w: -sum_{n>=2} (n-1) w^n / n!.
double one_minus_w_exp_w_minus_one(double w) {
  if (std::fabs(w) < 0.25) {
    double term = w;   // w^n / n! at n = 1
    double sum = 0.0;
    for (int n = 2; n < 30; ++n) {
      term *= w / n;
      const double add = (n - 1) * term;
      sum -= add;
      if (std::fabs(add) < 1e-18 * std::fabs(sum)) break;
    }
    return sum;
  }
  return (1.0 - w) * std::exp(w) - 1.0;
}

// w1 = 1 + W0(x) for x = (delta - 1) / e in [-1/e, 0), given delta = 1 + e x computed without
// cancellation. Boost's lambert_w0 only sees x, whose rounding costs sqrt(eps) in 1 + W near the
// branch point; Newton on (1 - w1) e^{w1} = 1 - delta, written as above, restores full precision.
double one_plus_w0_negative(double delta) {
  if (delta <= 0.0) return 0.0;
  double w1;
  if (delta < 1e-3) {
    const double p = std::sqrt(2.0 * delta);   // branch-point series, error O(p^5)
    w1 = p * (1.0 + p * (-1.0 / 3.0 + p * (11.0 / 72.0 - p * 43.0 / 540.0)));
  } else {
    w1 = 1.0 + boost::math::lambert_w0((delta - 1.0) / kE);
    if (delta > 0.25) return w1;   // away from the branch point boost's result is exact enough
  }
  for (int i = 0; i < 3; ++i) {
    const double r = one_minus_w_exp_w_minus_one(w1) + delta;
    const double dr = -w1 * std::exp(w1);
    const double step = r / dr;
    w1 -= step;
    if (std::fabs(step) <= 1e-17 * w1) break;
  }
  return w1;
}

// W0(e^L) for any L, without forming e^L when it would overflow.
double w0_of_exp(double L) {
  if (L < 700.0) return boost::math::lambert_w0(std::exp(L));
  double w = L - std::log(L);
  for (int i = 0; i < 6; ++i) {
    const double step = (w + std::log(w) - L) / (1.0 + 1.0 / w);
    w -= step;
    if (std::fabs(step) <= 1e-16 * w) break;
  }
  return w;
}
}  // namespace

const char* regime_name(Regime r) {
  switch (r) {
    case Regime::I: return "I";
    case Regime::II: return "II";
    case Regime::no_arrest: return "no_arrest";
  }
  return "?";
}

double speed2_at_z1_scaled(const ScaledDrag& d, double froude) {
  const kinetics::Phi p = kinetics::phi(2.0 * d.H * d.Z1);
  return froude * froude * p.e + 2.0 * d.Z1 * (p.phi1 - d.F * p.phi2);
}

Regime regime_of(const ScaledDrag& d, double froude) {
  if (d.F <= 1.0) return Regime::no_arrest;
  return speed2_at_z1_scaled(d, froude) > 0.0 ? Regime::II : Regime::I;
}

double depth_regime1_scaled(const ScaledDrag& d, double froude) {
  // K(z) = 0 is z - q = p e^{-beta z} (MODEL-NOTES); with W = W0(beta p e^{-beta q}) the root is
  // z = q + W / beta = 1/k + (1 + W) / (2H). Writing it with 1 + W keeps both terms positive,
  // so nothing cancels when H -> 0 (there 1 + W ~ 2H sqrt(1 + k Fr^2) / k).
  const double k = d.F / d.Z1;
  const double eps = 2.0 * d.H / k;                        // beta q - 1
  const double B = 2.0 * d.H * d.H * froude * froude / k;  // beta p + beta q
  double w1;
  if (B >= 1.0 + eps) {
    // Lambert argument >= 0: W0 of exp(ln(beta p) - beta q), safe from overflow.
    const double beta_p = B - 1.0 - eps;
    const double arg = beta_p * std::exp(-1.0 - eps);
    if (beta_p <= 0.0) w1 = 1.0;
    else if (arg < 1e300) w1 = 1.0 + boost::math::lambert_w0(arg);   // the common case: no log
    else w1 = 1.0 + w0_of_exp(std::log(beta_p) - 1.0 - eps);
  } else {
    // delta = 1 + e * argument = eps^2 (phi1(eps) - phi2(eps)) + B e^{-eps}, no cancellation.
    const kinetics::Phi pe = kinetics::phi(eps);
    const double delta = eps * eps * (pe.phi1 - pe.phi2) + B * pe.e;
    w1 = one_plus_w0_negative(delta);
  }
  const double z = 1.0 / k + w1 / (2.0 * d.H);
  return std::min(z, d.Z1);   // rounding at the regime boundary must not leave regime I
}

double depth_scaled(const ScaledDrag& d, double froude) {
  if (d.F <= 1.0) return kInf;
  const double u1 = speed2_at_z1_scaled(d, froude);
  if (u1 <= 0.0) return depth_regime1_scaled(d, froude);
  // Past Z1 friction is constant: e^{2H (z - Z1)} = 1 + H u1 / (F - 1) (paper Eq. 4, divided
  // through so that exp(2 H Z1) never appears).
  return d.Z1 + std::log1p(d.H * u1 / (d.F - 1.0)) / (2.0 * d.H);
}

double log10_fr_transition(const ScaledDrag& d) {
  const double x1 = 2.0 * d.H * d.Z1;
  const kinetics::Phi p = kinetics::phi(x1);
  const double bracket = d.F * p.phi2 - p.phi1;
  if (d.F <= 1.0 || bracket <= 0.0) return -kInf;
  return 0.5 * (std::log(2.0 * d.Z1 * bracket) + x1) / std::log(10.0);
}

double fr_transition(const ScaledDrag& d) {
  const double l10 = log10_fr_transition(d);
  if (l10 == -kInf) return 0.0;
  return std::pow(10.0, l10) ;   // inf only when Fr_t itself exceeds the double range
}

double speed_peak_depth_scaled(const ScaledDrag& d, double froude) {
  // d(z) = k/(2H) + (d0 - k/(2H)) e^{-2Hz}, d0 = H Fr^2 - 1; the speed peaks where d = 0.
  const double d0 = d.H * froude * froude - 1.0;
  if (d0 >= 0.0) return 0.0;
  const double k = d.F / d.Z1;
  const double zp = std::log1p(-2.0 * d.H * d0 / k) / (2.0 * d.H);
  return std::min(zp, d.Z1);   // past Z1 the deceleration F - 1 + H u is positive when F > 1
}

double peak_deceleration_scaled(const ScaledDrag& d, double froude) {
  const double d0 = d.H * froude * froude - 1.0;
  if (d.F <= 1.0) {
    // No arrest: past Z1 the deceleration relaxes to 0 as the speed tends to terminal.
    const double u1 = speed2_at_z1_scaled(d, froude);
    return std::max({d0, d.F - 1.0 + d.H * u1, 0.0});
  }
  const double u1 = speed2_at_z1_scaled(d, froude);
  if (u1 > 0.0) return std::max(d0, d.F - 1.0 + d.H * u1);
  // k z_stop - 1 = k (1 + W) / (2H) >= 0; where 1 + W is tiny (Fr = 0, H >> k) the subtraction
  // can round below zero, which is no deceleration at all: 0.
  const double k = d.F / d.Z1;
  return std::max({d0, k * depth_regime1_scaled(d, froude) - 1.0, 0.0});
}

double inertial_crossover_depth_scaled(const ScaledDrag& d, double froude) {
  if (froude == 0.0) return 0.0;
  const double k = d.F / d.Z1;
  const double fr2 = froude * froude;
  const double u1 = speed2_at_z1_scaled(d, froude);
  const bool passes_z1 = d.F <= 1.0 || u1 > 0.0;
  const double z_end = passes_z1 ? d.Z1 : depth_regime1_scaled(d, froude);
  // g(z) = k z - H u(z) is negative at z = 0 and has one root in the linear branch when it is
  // non-negative at the branch's end (g' = k + 2 H d(z) changes sign at most once).
  auto g = [&](double z) { return k * z - d.H * kinetics::u_forward(z, fr2, k, d.H); };
  const double g_end = passes_z1 ? d.F - d.H * u1 : k * z_end;
  if (g_end >= 0.0) {
    boost::uintmax_t iters = 200;
    auto r = boost::math::tools::toms748_solve(
        g, 0.0, z_end, -d.H * fr2, g_end, boost::math::tools::eps_tolerance<double>(52), iters);
    return 0.5 * (r.first + r.second);
  }
  // Constant friction past Z1: H u(z) = F at z = Z1 + ln((H u1 + F - 1) / (2F - 1)) / (2H).
  const double ratio_m1 = (d.H * u1 - d.F) / (2.0 * d.F - 1.0);
  if (2.0 * d.F - 1.0 <= 0.0 || !(ratio_m1 > -1.0)) return kInf;
  const double dz = std::log1p(ratio_m1) / (2.0 * d.H);
  if (!(dz >= 0.0) || !std::isfinite(dz)) return kInf;
  return d.Z1 + dz;
}

double z1_from_sinkage_scaled(double F, double H, double Zo) {
  // Corrected Eq. 5 in scaled units; e^{2H Zo} / (e^{2H Zo} - 1) = 1 / (1 - e^{-2H Zo}).
  const double x = 2.0 * H * Zo;
  return F * Zo / (-std::expm1(-x)) - F / (2.0 * H);
}

}  // namespace regolith::model
