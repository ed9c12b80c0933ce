// Device side of stage 3c: one thread per pixel runs the shared tracePixel(). Compiled
// wherever nvcc exists, so the per-ray code is checked for the device in CI.
#include "vfray/frame.h"

namespace vfray
{

__global__ void tracePixelsKernel(FrameParams F, const uint32_t* offsets, Entry* entries,
  glm::vec4* rgba, float* depth, uint32_t* steps)
{
  const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
  const int j = int(blockIdx.y * blockDim.y + threadIdx.y);
  if (i >= F.camera.width || j >= F.camera.height)
    return;
  const std::size_t p = std::size_t(j) * std::size_t(F.camera.width) + std::size_t(i);
  bool truncated = false;
  tracePixel(F, i, j, entries + offsets[p], int(offsets[p + 1] - offsets[p]), rgba[p], depth[p], steps[p],
    truncated);
}

} // namespace vfray
