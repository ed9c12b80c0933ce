// Stage 3c's kernels in Exact mode (trace_pixels.cuh).
#include "trace_pixels.cuh"

namespace vfray::kernels
{
template void launchTracePixels<IntegrationMode::Exact>(const FrameParams&, const uint32_t*, uint32_t, const uint32_t*,
  Entry*, glm::vec4*, float*, Counters*, OverlapList, cudaStream_t);
} // namespace vfray::kernels
