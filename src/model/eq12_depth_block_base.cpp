// depth_block.h's column loop for the baseline instruction set.
#define REGOLITH_LANES lanes_base
#include "depth_block_impl.h"
