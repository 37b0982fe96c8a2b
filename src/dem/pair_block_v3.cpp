// pair_block.h's contact kernel for the x86-64-v3 instruction set (CMakeLists.txt gives -march).
#define REGOLITH_PAIR_LANES pair_v3
#include "pair_block_impl.h"
