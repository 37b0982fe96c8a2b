// The column loop of depth_scaled_lanes (eq12_depth_lanes.cpp), compiled once for each instruction
// set it may run in (depth_block_impl.h, included by eq12_depth_block_*.cpp): the baseline, and on
// x86-64 the AVX2 (x86-64-v3) and AVX-512 (x86-64-v4) levels, picked when the library loads.
#pragma once

#include <cstddef>

namespace regolith::model {

constexpr std::size_t kDepthBlock = 512;   // cases a pass: a block's columns stay in L1
constexpr std::size_t kDepthPad = 32;      // columns are padded to whole vectors of the widest step

// A block's columns: its cases, or those of one class gathered, padded to whole vectors.
struct DepthColumns {
  alignas(64) double F[kDepthBlock + kDepthPad], H[kDepthBlock + kDepthPad];
  alignas(64) double Z1[kDepthBlock + kDepthPad], x[kDepthBlock + kDepthPad];
  alignas(64) double out[kDepthBlock + kDepthPad];
  alignas(64) double flag[kDepthBlock + kDepthPad];   // each case's class (depth_block_impl.h)
};

// z / D of n <= kDepthBlock cases into z, but for those left to the scalar form depth_scaled,
// whose indices go to `scalar`; returns their number. `work` is three DepthColumns.
#define REGOLITH_DEPTH_BLOCK_DECL                                                                 \
  std::size_t depth_block(const double* F, const double* H, const double* Z1, const double* froude, \
                          double* z, std::size_t n, unsigned short* scalar, DepthColumns* work)
namespace lanes_base { REGOLITH_DEPTH_BLOCK_DECL; }
namespace lanes_v3 { REGOLITH_DEPTH_BLOCK_DECL; }
namespace lanes_v4 { REGOLITH_DEPTH_BLOCK_DECL; }
#undef REGOLITH_DEPTH_BLOCK_DECL

}  // namespace regolith::model
