#include "pair_block.h"

namespace regolith::dem {

namespace {
using BlockFn = void (*)(const PairArrays&, const PairKernelLaw&, std::size_t, std::size_t);

// The kernel for the best instruction set the processor has, chosen once.
BlockFn pick_block() {
#if defined(REGOLITH_PAIR_X86_LEVELS)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return pair_v4::pair_block;
  if (__builtin_cpu_supports("x86-64-v3")) return pair_v3::pair_block;
#endif
  return pair_base::pair_block;
}
const BlockFn chosen = pick_block();
}  // namespace

void pair_block(const PairArrays& a, const PairKernelLaw& law, std::size_t begin, std::size_t end) {
  chosen(a, law, begin, end);
}

}  // namespace regolith::dem
