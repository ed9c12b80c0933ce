// Stage 3c of the pixel schedule: one thread per active pixel runs tracePixelIntervals
// in the frame's FrameSpec. Each integration mode's 17 kernels (16 feature sets and the
// unspecialised one) are compiled in a file of their own (trace_pixels_<mode>.cu), so
// the build compiles the three modes in parallel.
#pragma once

#include "device_buffer.h"
#include "kernel_util.cuh"

namespace vfray::kernels
{

template <class S>
__global__ void __launch_bounds__(kPixelBlock)
  tracePixelsKernel(FrameParams F, const uint32_t* active, uint32_t numActive, const uint32_t* offsets, Entry* entries,
    glm::vec4* rgba, float* depth, Counters* counters, OverlapList overlaps)
{
  const uint32_t q = blockIdx.x * blockDim.x + threadIdx.x;
  uint32_t steps = 0;
  bool truncated = false, hit = false;
  if (q < numActive)
  {
    const uint32_t p = active[q];
    const int i = int(p % uint32_t(F.camera.width)), j = int(p / uint32_t(F.camera.width));
    if (tracePixelIntervals<S>(
          F, i, j, entries + offsets[p], int(offsets[p + 1] - offsets[p]), rgba[p], depth[p], steps, truncated))
      overlaps.pixels[atomicAdd(overlaps.count, 1u)] = p;
    hit = depth[p] < INFINITY;
  }
  addCounters(counters, steps, hit ? 1 : 0, truncated ? 1 : 0);
}

template <IntegrationMode M>
void launchTracePixels(const FrameParams& F, const uint32_t* active, uint32_t numActive, const uint32_t* offsets,
  Entry* entries, glm::vec4* rgba, float* depth, Counters* counters, OverlapList overlaps, cudaStream_t stream)
{
  const unsigned grid = blocksFor(numActive, kPixelBlock);
  withFrameSpec<M>(frameFeatures(F), F.specialise, [&](auto spec) {
    tracePixelsKernel<decltype(spec)>
      <<<grid, kPixelBlock, 0, stream>>>(F, active, numActive, offsets, entries, rgba, depth, counters, overlaps);
  });
  VFRAY_CUDA_CHECK_LAUNCH();
}

} // namespace vfray::kernels
