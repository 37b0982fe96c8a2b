// pair_block.h's contact kernel for the x86-64-v4 instruction set (CMakeLists.txt gives -march).
#define REGOLITH_PAIR_LANES pair_v4
#include "pair_block_impl.h"
