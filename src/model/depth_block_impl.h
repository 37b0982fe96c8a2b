// The column loop of depth_scaled_lanes for one instruction set: included by one
// eq12_depth_block_*.cpp, with REGOLITH_LANES naming its namespace. Only the lanes' own inline
// functions and builtins are used here, so that nothing compiled for a wider instruction set can
// stand in, at link time, for a function another file calls.
#include <cstddef>

#include "depth_block.h"
#include "depth_lanes.h"

namespace regolith::model::REGOLITH_LANES {
namespace {

// Most steps are short chains and take one register a vector (V), of the width the instruction set
// compares and blends in one instruction (a wider type is taken apart element by element). Lambert
// W is a long chain (two logarithms and three exponentials in a row, or four Newton steps near the
// branch point), so its steps take four registers (VW), whose chains the processor runs side by
// side.
#if defined(__AVX512F__)
using V = V8;
using VW = V32;
#elif defined(__AVX2__)
using V = V4;
using VW = V16;
#else
using V = V2;
using VW = V8;
#endif
static_assert(kDepthPad % (sizeof(VW) / sizeof(double)) == 0);

template <class W = V>
REGOLITH_LANE W load(const double* p) {
  W v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class W>
REGOLITH_LANE void store(double* p, W v) { __builtin_memcpy(p, &v, sizeof v); }
template <class W>
constexpr std::size_t width() { return sizeof(W) / sizeof(double); }

// A case's class, as a double so that a vector of them is one blend away from the lanes' flags.
constexpr double kRegime1 = 0, kRegime2 = 1, kScalar = 2, kFar = 3, kNear = 4, kUnit = 5;

// `code` where the lane's flag is set, else `other`.
REGOLITH_LANE V code_if(V flag, double code, V other) { return flag != 0.0 ? splat<V>(code) : other; }

// The steps, each a vector loop over whole vectors of a block's columns.
// u1 and regime II for every case (regime II is short enough to spend on the regime I lanes too,
// whose value is replaced later): z / D into z, the class into flag.
__attribute__((noinline)) void speed2_step(const double* F, const double* H, const double* Z1,
                                           const double* froude, double* z, double* flag,
                                           std::size_t padded) {
  for (std::size_t j = 0; j < padded; j += width<V>()) {
    const V f = load(F + j), h = load(H + j), z1 = load(Z1 + j);
    const Depth<V> u1 = speed2_lane(f, h, z1, load(froude + j));
    const Depth<V> two = regime2_lane(f, h, z1, u1.value);
    store(z + j, two.value);
    const V regime = u1.value > 0.0 ? code_if(two.careful, kScalar, splat<V>(kRegime2)) : splat<V>(kRegime1);
    store(flag + j, code_if(u1.careful, kScalar, regime));
  }
}

// x: the Froude number -> out: W's argument or delta; flag: which (regime I).
__attribute__((noinline)) void regime1_arg_step(DepthColumns& c, std::size_t padded) {
  for (std::size_t j = 0; j < padded; j += width<V>()) {
    const Regime1Arg<V> a = regime1_arg_lane(load(c.F + j), load(c.H + j), load(c.Z1 + j), load(c.x + j));
    store(c.out + j, a.t);
    store(c.flag + j, code_if(a.careful, kScalar, code_if(a.unit, kUnit, code_if(a.near, kNear, splat<V>(kFar)))));
  }
}

// t -> w1 = 1 + W0(t), in place: far from W's branch point from t, near it from delta.
__attribute__((noinline)) void w0_step(double* t, std::size_t padded) {
  for (std::size_t j = 0; j < padded; j += width<VW>()) store(t + j, w0_lane(load<VW>(t + j)) + 1.0);
}
__attribute__((noinline)) void near_step(double* t, std::size_t padded) {
  for (std::size_t j = 0; j < padded; j += width<VW>()) store(t + j, one_plus_w0_near_lane(load<VW>(t + j)));
}

// x: w1 -> out: z / D (regime I).
__attribute__((noinline)) void regime1_depth_step(DepthColumns& c, std::size_t padded) {
  for (std::size_t j = 0; j < padded; j += width<V>())
    store(c.out + j, regime1_depth_lane(load(c.F + j), load(c.H + j), load(c.Z1 + j), load(c.x + j)));
}

std::size_t padded(std::size_t m) { return (m + kDepthPad - 1) / kDepthPad * kDepthPad; }

// The indices i < n with flag[i] == f, into idx, padded with idx[0]; their number.
std::size_t select(const double* flag, std::size_t n, double f, unsigned short* idx) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {   // branch-free: the classes are mixed at random
    idx[m] = static_cast<unsigned short>(i);
    m += flag[i] == f;
  }
  for (std::size_t j = m; j < padded(m); ++j) idx[j] = m ? idx[0] : 0;
  return m;
}

}  // namespace

// u1 and regime II for every case; then the cases of regime I, and among them those far from and
// near W's branch point, gathered into dense columns (a vector of mixed lanes would evaluate
// every branch) and scattered back. Gathering a whole column before a step reads it keeps the
// step's loads away from the stores.
std::size_t depth_block(const double* F, const double* H, const double* Z1, const double* froude,
                        double* z, std::size_t n, unsigned short* scalar, DepthColumns* work) {
  DepthColumns& all = work[0];
  DepthColumns& one = work[1];
  DepthColumns& w = work[2];
  unsigned short idx[kDepthBlock + kDepthPad], sub[kDepthBlock + kDepthPad];
  std::size_t ns = 0;
  auto gather = [&](DepthColumns& to, const unsigned short* at, std::size_t m, const double* x) {
    for (std::size_t j = 0; j < padded(m); ++j)
      to.F[j] = F[at[j]], to.H[j] = H[at[j]], to.Z1[j] = Z1[at[j]], to.x[j] = x[at[j]];
  };
  auto to_scalar = [&](const double* flag, const unsigned short* at, std::size_t m) {
    for (std::size_t j = 0; j < m; ++j) {   // branch-free, as select
      scalar[ns] = at ? at[j] : static_cast<unsigned short>(j);
      ns += flag[j] == kScalar;
    }
  };
  // Whole vectors straight from the columns; the last few copied and padded with the first case.
  const std::size_t whole = n / width<V>() * width<V>();
  speed2_step(F, H, Z1, froude, z, all.flag, whole);
  if (whole < n) {
    for (std::size_t j = 0; j < width<V>(); ++j) {
      const std::size_t at = whole + j < n ? whole + j : 0;
      one.F[j] = F[at], one.H[j] = H[at], one.Z1[j] = Z1[at], one.x[j] = froude[at];
    }
    speed2_step(one.F, one.H, one.Z1, one.x, one.out, all.flag + whole, width<V>());
    for (std::size_t j = whole; j < n; ++j) z[j] = one.out[j - whole];
  }
  to_scalar(all.flag, nullptr, n);

  const std::size_t m = select(all.flag, n, kRegime1, idx);
  if (m == 0) return ns;
  gather(one, idx, m, froude);
  regime1_arg_step(one, padded(m));
  for (std::size_t j = 0; j < padded(m); ++j) one.x[j] = 1.0;   // w1 of kUnit; the others below
  for (int near = 0; near < 2; ++near) {
    const std::size_t k = select(one.flag, m, near ? kNear : kFar, sub);
    if (k == 0) continue;
    for (std::size_t j = 0; j < padded(k); ++j) w.x[j] = one.out[sub[j]];
    if (near) near_step(w.x, padded(k));
    else w0_step(w.x, padded(k));
    for (std::size_t j = 0; j < k; ++j) one.x[sub[j]] = w.x[j];
  }
  regime1_depth_step(one, padded(m));
  for (std::size_t j = 0; j < m; ++j) z[idx[j]] = one.out[j];
  to_scalar(one.flag, idx, m);
  return ns;
}

}  // namespace regolith::model::REGOLITH_LANES
