// depth_scaled_lanes (eq12_closed_form.h): the depth of arrest by the lane arithmetic of
// depth_lanes.h, one case, and a column of cases by depth_block.h's loop in the processor's best
// instruction set. Compiled with -ffp-contract=off (CMakeLists.txt), as are the loops, so that
// every instruction set rounds as the single case does.
#include <algorithm>
#include <cstddef>
#include <memory>

#include "depth_block.h"
#include "depth_lanes.h"
#include "regolith/model/eq12_closed_form.h"

namespace regolith::model {

double depth_scaled_lanes(const ScaledDrag& d, double froude) {
  const lanes::Depth<double> u1 = lanes::speed2_lane(d.F, d.H, d.Z1, froude);
  if (u1.careful != 0.0) return depth_scaled(d, froude);
  const lanes::Depth<double> z = u1.value > 0.0 ? lanes::regime2_lane(d.F, d.H, d.Z1, u1.value)
                                                : lanes::regime1_lane(d.F, d.H, d.Z1, froude);
  return z.careful != 0.0 ? depth_scaled(d, froude) : z.value;
}

namespace {
using BlockFn = decltype(&lanes_base::depth_block);

// The column loop for the best instruction set the processor has, chosen once.
BlockFn pick_block() {
#if defined(REGOLITH_DEPTH_X86_LEVELS)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return lanes_v4::depth_block;
  if (__builtin_cpu_supports("x86-64-v3")) return lanes_v3::depth_block;
#endif
  return lanes_base::depth_block;
}
const BlockFn depth_block = pick_block();
}  // namespace

void depth_scaled_lanes(const double* F, const double* H, const double* Z1, const double* froude,
                        double* z_over_d, std::size_t n) {
  if (n == 0) return;
  const std::unique_ptr<DepthColumns[]> work(new DepthColumns[3]);   // 78 kB: off the stack
  unsigned short scalar[kDepthBlock + kDepthPad];
  for (std::size_t at = 0; at < n; at += kDepthBlock) {
    const std::size_t m = std::min(kDepthBlock, n - at);
    const std::size_t ns = depth_block(F + at, H + at, Z1 + at, froude + at, z_over_d + at, m, scalar, work.get());
    for (std::size_t c = 0; c < ns; ++c) {
      const std::size_t i = at + scalar[c];
      z_over_d[i] = depth_scaled({F[i], H[i], Z1[i]}, froude[i]);
    }
  }
}

}  // namespace regolith::model
