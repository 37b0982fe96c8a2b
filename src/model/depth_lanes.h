// The depth of arrest of the Eq. 12 law (MODEL-NOTES "Closed forms") as lane arithmetic: one
// template written once and compiled for a double and for vectors of doubles (GCC's vector
// extensions), so that a column of cases and a single case give the same bits.
//
// Why by hand: no Debian-packaged library vectorizes Lambert W, and glibc's vector exp and log
// (libmvec) round differently from its scalar ones, so a batch through libmvec and a single case
// through libm would differ in their last bits. The functions below use only +, -, *, / and bit
// operations, each correctly rounded in every instruction set, and their translation units are
// compiled with -ffp-contract=off so that no clone fuses a multiply and an add differently.
//
// The header is compiled once for each instruction set of the column loop (depth_block.h); the
// namespace is named after it (REGOLITH_LANES), so that no inline function compiled for one set
// stands in for another's at link time.
//
// The lanes cover the common domain, W's branch point included. A lane outside it (exponents
// beyond the double range, u1 within rounding of the regimes' boundary, no arrest) is flagged
// `careful` and is computed by the scalar closed form depth_scaled(), which guards those places;
// the single case and the column make the same choice, so they agree there as well.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#ifndef REGOLITH_LANES
#define REGOLITH_LANES lanes
#endif

namespace regolith::model::REGOLITH_LANES {

// Vectors of 2 to 32 doubles. A step takes one register of its instruction set a vector (V2 for
// SSE2, V4 for AVX2, V8 for AVX-512), or four for a long chain (depth_block_impl.h).
using V2 = double __attribute__((vector_size(16)));
using V4 = double __attribute__((vector_size(32)));
using V8 = double __attribute__((vector_size(64)));
using V16 = double __attribute__((vector_size(128)));
using V32 = double __attribute__((vector_size(256)));

#define REGOLITH_LANE inline __attribute__((always_inline))

// The unsigned integers of a lane's bits.
template <class V>
struct BitsOf;
template <>
struct BitsOf<double> { using type = std::uint64_t; };
template <>
struct BitsOf<V2> { using type = std::uint64_t __attribute__((vector_size(16))); };
template <>
struct BitsOf<V4> { using type = std::uint64_t __attribute__((vector_size(32))); };
template <>
struct BitsOf<V8> { using type = std::uint64_t __attribute__((vector_size(64))); };
template <>
struct BitsOf<V16> { using type = std::uint64_t __attribute__((vector_size(128))); };
template <>
struct BitsOf<V32> { using type = std::uint64_t __attribute__((vector_size(256))); };
template <class V>
using Bits = typename BitsOf<V>::type;

template <class V>
inline V splat(double c) {
  if constexpr (std::is_same_v<V, double>) return c;
  else return V{} + c;
}
template <class V>
inline Bits<V> bits_of(V x) { return __builtin_bit_cast(Bits<V>, x); }
template <class V>
inline V from_bits(Bits<V> b) { return __builtin_bit_cast(V, b); }

constexpr double kMagic = 6755399441055744.0;   // 1.5 * 2^52: x + kMagic rounds x to an integer
constexpr double kLn2Hi = 6.93147180369123816490e-01;   // ln 2 to 32 bits: n * kLn2Hi is exact
constexpr double kLn2Lo = 1.90821492927058770002e-10;   // ln 2 - kLn2Hi
constexpr double kLog2e = 1.44269504088896338700;
constexpr double kE = 2.71828182845904523536;

// e^x for x in [-708, 709] (normal results), within about 1 ulp. x = n ln2 + r with |r| <= ln2 / 2;
// e^r by its Taylor series to r^13 (the first term left out is below 5e-18 relative); 2^n
// written into the exponent field.
template <class V>
REGOLITH_LANE V exp_lane(V x) {
  const V t = x * kLog2e + kMagic;
  const V n = t - kMagic;
  const V r = (x - n * kLn2Hi) - n * kLn2Lo;
  V p = splat<V>(1.0 / 6227020800.0);   // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // t's low bits hold n; n + 1023 in the exponent field is 2^n.
  const Bits<V> scale = (bits_of(t) - bits_of(kMagic) + 1023u) << 52;
  return p * from_bits<V>(scale);
}

// ln x for positive normal x, within about 1 ulp. x = 2^k m with m in [sqrt(1/2), sqrt(2)),
// f = m - 1 (exact), s = f / (2 + f): ln m = 2 atanh(s) = f - f^2/2 + s (f^2/2 + R) with
// R = sum_j 2 s^{2j} / (2j + 1), to j = 10 (the rest is below 3e-17 of ln m).
template <class V>
REGOLITH_LANE V log_lane(V x) {
  const Bits<V> ix = bits_of(x);
  // Adding 1 - bits(sqrt(1/2)) carries into the exponent field exactly when m >= sqrt(2).
  const Bits<V> kb = (ix + (0x3FF0000000000000u - 0x3FE6A09E667F3BCDu)) >> 52;   // k + 1023
  const V m = from_bits<V>(ix - (kb << 52) + (1023ull << 52));
  const V k = from_bits<V>(kb + bits_of(kMagic)) - (kMagic + 1023.0);
  const V f = m - 1.0;
  const V s = f / (f + 2.0);
  const V z = s * s;
  V R = splat<V>(2.0 / 21.0);
  R = R * z + 2.0 / 19.0;
  R = R * z + 2.0 / 17.0;
  R = R * z + 2.0 / 15.0;
  R = R * z + 2.0 / 13.0;
  R = R * z + 2.0 / 11.0;
  R = R * z + 2.0 / 9.0;
  R = R * z + 2.0 / 7.0;
  R = R * z + 2.0 / 5.0;
  R = R * z + 2.0 / 3.0;
  R = R * z;
  const V hfsq = 0.5 * f * f;
  return k * kLn2Hi + (f - (hfsq - (s * (hfsq + R) + k * kLn2Lo)));
}

// ln(1 + y) for y > -1 (1 + y normal), within about 2 ulp: the rounding of 1 + y is put back
// to first order, which is all that is left of it.
template <class V>
REGOLITH_LANE V log1p_lane(V y) {
  const V u = y + 1.0;
  const V c = (u - 1.0) - y;
  return log_lane(u) - c / u;
}

// W0(x) for x in [-0.28, 1e300]: Winitzki's approximation ln(1+x) (1 - ln(1+ln(1+x)) /
// (2 + ln(1+x))) as the start (within 6 % on this domain), then Halley's iteration on
// w e^w - x, which triples the digits each time: three steps take 6 % to within 3 ulp.
template <class V>
REGOLITH_LANE V w0_lane(V x) {
  const V l = log1p_lane(x);
  V w = l * (1.0 - log1p_lane(l) / (l + 2.0));
  for (int i = 0; i < 3; ++i) {
    const V ew = exp_lane(w);
    const V f = w * ew - x;
    const V wp1 = w + 1.0;
    // w - f / (f' - f f'' / (2 f')), with one division.
    w = w - 2.0 * f * wp1 / (2.0 * ew * wp1 * wp1 - (w + 2.0) * f);
  }
  return w;
}

template <class V>
REGOLITH_LANE V sqrt_lane(V x) {   // x >= 0; correctly rounded in every instruction set
  if constexpr (std::is_same_v<V, double>) {
    return __builtin_sqrt(x);
  } else {
    V r = x;
    for (unsigned i = 0; i < sizeof(V) / sizeof(double); ++i) r[i] = __builtin_sqrt(x[i]);
    return r;
  }
}

template <class V>
REGOLITH_LANE V abs_lane(V x) {   // |x|: the sign bit cleared
  return from_bits<V>(bits_of(x) & 0x7FFFFFFFFFFFFFFFu);
}

// 1 + W0((delta - 1) / e) for delta in [0, 0.25], near W's branch point, from delta itself:
// (1 - w1) e^{w1} = 1 - delta, i.e. S(w1) + delta = 0 with S(w) = (1 - w) e^w - 1
// = -sum_{n>=2} (n - 1) w^n / n! (to n = 18: the rest is below 1e-17 of S for w1 <= 0.6). The
// start is the branch-point series p - p^2/3 + 11 p^3/72 - 43 p^4/540 with p = sqrt(2 delta)
// (within 1.5 %), then Newton's method with S'(w) = -w e^w = -w (1 + S) / (1 - w): four steps.
template <class V>
REGOLITH_LANE V one_plus_w0_near_lane(V delta) {
  const V p = sqrt_lane(2.0 * delta);
  V w = p * (1.0 + p * (-1.0 / 3.0 + p * (11.0 / 72.0 - p * (43.0 / 540.0))));
  for (int i = 0; i < 4; ++i) {
    V S = splat<V>(-17.0 / 6402373705728000.0);   // -(n - 1) / n! at n = 18
    S = S * w - 16.0 / 355687428096000.0;
    S = S * w - 15.0 / 20922789888000.0;
    S = S * w - 14.0 / 1307674368000.0;
    S = S * w - 13.0 / 87178291200.0;
    S = S * w - 12.0 / 6227020800.0;
    S = S * w - 11.0 / 479001600.0;
    S = S * w - 10.0 / 39916800.0;
    S = S * w - 9.0 / 3628800.0;
    S = S * w - 8.0 / 362880.0;
    S = S * w - 7.0 / 40320.0;
    S = S * w - 6.0 / 5040.0;
    S = S * w - 5.0 / 720.0;
    S = S * w - 4.0 / 120.0;
    S = S * w - 3.0 / 24.0;
    S = S * w - 2.0 / 6.0;
    S = S * w - 0.5;
    S = S * w * w;
    const V dS = w * (1.0 + S);   // -S'(w) (1 - w)
    w = w + (S + delta) * (1.0 - w) / (dS > 0.0 ? dS : splat<V>(1.0));
  }
  return w;
}

template <class V>
using Mask = decltype(V{} < V{});   // bool, or a vector of 0 / -1

// Conditions are kept as 1.0 / 0.0 in a double lane and built by selects (c ? 1.0 : flag): a
// comparison that feeds one select is a compare and a blend, where GCC 12 takes a vector mask
// combined by & and |, or used twice, apart element by element.
template <class V>
REGOLITH_LANE V set_if(Mask<V> c, V flag) { return c ? splat<V>(1.0) : flag; }

// A lane's value (z_stop / D, or u1 for speed2_lane), and whether it is left to the scalar form.
template <class V>
struct Depth {
  V value;
  V careful;   // 1.0: left to the scalar form
};

// e^{-x}, phi1(x) = (1 - e^{-x}) / x and phi2(x) = (e^{-x} - 1 + x) / x^2 for x >= 0
// (kinetics::phi): from exp where x >= 0.3; below, phi2 by its series to x^11 (the rest is below
// 1e-17 relative), phi1 = 1 - x phi2 and e^{-x} = 1 - x phi1.
template <class V>
struct PhiLane {
  V e, phi1, phi2;
};
template <class V>
REGOLITH_LANE PhiLane<V> phi_exp_lane(V x) {
  const V e = exp_lane(-x);
  const V em = e - 1.0;
  const V inv = 1.0 / x;   // one division for both (a division costs as much as ten products)
  return {e, -em * inv, (em + x) * inv * inv};
}
template <class V>
REGOLITH_LANE PhiLane<V> phi_series_lane(V x) {
  const V s = -x;
  V p2 = splat<V>(1.0 / 87178291200.0);   // 1/14!
  p2 = p2 * s + 1.0 / 6227020800.0;
  p2 = p2 * s + 1.0 / 479001600.0;
  p2 = p2 * s + 1.0 / 39916800.0;
  p2 = p2 * s + 1.0 / 3628800.0;
  p2 = p2 * s + 1.0 / 362880.0;
  p2 = p2 * s + 1.0 / 40320.0;
  p2 = p2 * s + 1.0 / 5040.0;
  p2 = p2 * s + 1.0 / 720.0;
  p2 = p2 * s + 1.0 / 120.0;
  p2 = p2 * s + 1.0 / 24.0;
  p2 = p2 * s + 1.0 / 6.0;
  p2 = p2 * s + 0.5;
  const V p1 = 1.0 - x * p2;
  return {1.0 - x * p1, p1, p2};
}
template <class V>
REGOLITH_LANE PhiLane<V> phi_lane(V x) {
  if constexpr (std::is_same_v<V, double>) {
    return x >= 0.3 ? phi_exp_lane(x) : phi_series_lane(x);
  } else {
    const Mask<V> big = x >= 0.3;
    const PhiLane<V> a = phi_exp_lane(big ? x : splat<V>(1.0));
    const PhiLane<V> b = phi_series_lane(big ? splat<V>(0.0) : x);
    return {big ? a.e : b.e, big ? a.phi1 : b.phi1, big ? a.phi2 : b.phi2};
  }
}

// u = v^2 at Z1 (speed2_at_z1_scaled). Where u1 is within rounding of 0 the scalar form decides
// the regime, as regime_of does.
template <class V>
REGOLITH_LANE Depth<V> speed2_lane(V F, V H, V Z1, V fr) {
  const V x1 = 2.0 * H * Z1;
  const V x = x1 > 700.0 ? splat<V>(1.0) : x1;   // (each mask feeds one select: see set_if)
  const PhiLane<V> p = phi_lane(x);
  const V fr2e = fr * fr * p.e;
  const V u1 = fr2e + 2.0 * Z1 * (p.phi1 - F * p.phi2);
  const V u1_scale = 1e-12 * (fr2e + 2.0 * Z1 * (p.phi1 + F * p.phi2));
  V careful = set_if<V>(F <= 1.0, splat<V>(0.0));
  careful = set_if<V>(x != x1, careful);
  careful = set_if<V>(abs_lane(u1) < u1_scale, careful);
  return {u1, careful};
}

// Regime II (u1 > 0, the projectile passes Z1): e^{2H (z - Z1)} = 1 + H u1 / (F - 1).
template <class V>
REGOLITH_LANE Depth<V> regime2_lane(V F, V H, V Z1, V u1) {
  const V y = H * u1 / (F - 1.0);
  return {Z1 + log1p_lane(y) / (2.0 * H), set_if<V>(y > 1e300, splat<V>(0.0))};
}

// Regime I (u1 <= 0): z = 1/k + (1 + W) / (2H) (depth_regime1_scaled), in two steps: what W is
// taken of, then the depth from w1 = 1 + W, with 1 + W from w0_lane or one_plus_w0_near_lane
// between them.
template <class V>
struct Regime1Arg {
  V t;         // the argument of W0 (far), or delta (near)
  V near;      // 1.0: delta <= 0.25, W's branch point is near; w1 from delta
  V unit;      // 1.0: beta_p <= 0, W = 0, w1 = 1
  V careful;   // 1.0: left to the scalar form
};
template <class V>
REGOLITH_LANE Regime1Arg<V> regime1_arg_lane(V F, V H, V Z1, V fr) {
  const V inv_k = Z1 / F;   // k = F / Z1
  const V eps = 2.0 * H * inv_k;
  const V B = 2.0 * H * H * fr * fr * inv_k;
  const Mask<V> positive = B >= 1.0 + eps;   // the Lambert argument is >= 0
  // Argument >= 0: beta_p e^{-1 - eps}.
  const V beta_p = B - 1.0 - eps;
  const V arg_pos = beta_p * exp_lane(-1.0 - (positive ? eps : splat<V>(0.0)));
  // Argument < 0: (delta - 1) / e with delta = eps^2 (phi1(eps) - phi2(eps)) + B e^{-eps}.
  const V en = positive ? splat<V>(1.0) : eps > 700.0 ? splat<V>(1.0) : eps;
  const PhiLane<V> pe = phi_lane(en);
  const V delta = eps * eps * (pe.phi1 - pe.phi2) + B * pe.e;
  const V zero = splat<V>(0.0);
  V careful = set_if<V>(eps > 700.0, zero);
  careful = positive ? set_if<V>(eps > 699.0, set_if<V>(arg_pos >= 1e300, careful)) : careful;
  const V near = positive ? zero : set_if<V>(delta <= 0.25, zero);
  const V unit = positive ? set_if<V>(beta_p <= 0.0, zero) : zero;
  const V t = positive ? arg_pos : delta > 0.25 ? (delta - 1.0) * (1.0 / kE) : delta > 0.0 ? delta : zero;
  return {t, near, unit, careful};
}
template <class V>
REGOLITH_LANE V regime1_depth_lane(V F, V H, V Z1, V w1) {
  const V z = Z1 / F + w1 / (2.0 * H);   // 1/k + (1 + W) / (2H)
  return z < Z1 ? z : Z1;   // rounding at the regime boundary must not leave regime I
}
inline Depth<double> regime1_lane(double F, double H, double Z1, double fr) {
  const Regime1Arg<double> a = regime1_arg_lane(F, H, Z1, fr);
  if (a.careful != 0.0) return {0.0, 1.0};
  const double w1 = a.unit != 0.0   ? 1.0
                    : a.near != 0.0 ? one_plus_w0_near_lane(a.t)
                                    : w0_lane(a.t) + 1.0;
  return {regime1_depth_lane(F, H, Z1, w1), 0.0};
}

}  // namespace regolith::model::REGOLITH_LANES
