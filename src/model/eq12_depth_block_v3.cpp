// depth_block.h's column loop for the x86-64-v3 instruction set (CMakeLists.txt gives -march).
#define REGOLITH_LANES lanes_v3
#include "depth_block_impl.h"
