// Pieces every CUDA kernel file of the backend shares: launch sizes and the warp-level
// sum of the frame counters.
#pragma once

#include "frame_kernels.h"

#include <cstddef>

namespace vfray::kernels
{

constexpr int kWarp = 32;
constexpr int kPixelBlock = 128; ///< stage 3c and the composite pass: four 8 x 4 tiles

inline unsigned blocksFor(std::size_t n, int block)
{
  return unsigned((n + std::size_t(block) - 1) / std::size_t(block));
}

/// Warp sum of the counters, one atomic per warp. Every lane of the warp must call it.
__device__ inline void addCounters(
  Counters* c, unsigned long long steps, unsigned long long hit, unsigned long long truncated)
{
  for (int o = kWarp / 2; o > 0; o >>= 1)
  {
    steps += __shfl_down_sync(0xffffffffu, steps, o);
    hit += __shfl_down_sync(0xffffffffu, hit, o);
    truncated += __shfl_down_sync(0xffffffffu, truncated, o);
  }
  if ((threadIdx.x & (kWarp - 1)) == 0)
  {
    if (steps)
      atomicAdd(&c->tetSteps, steps);
    if (hit)
      atomicAdd(&c->raysHit, hit);
    if (truncated)
      atomicAdd(&c->truncated, truncated);
  }
}

} // namespace vfray::kernels
