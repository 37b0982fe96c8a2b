// pair_block.h's contact kernel for the baseline instruction set.
#define REGOLITH_PAIR_LANES pair_base
#include "pair_block_impl.h"
