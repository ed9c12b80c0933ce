// The OpenMP backend's per-pixel stage with rays in packets: kPacketLanes pixels traced
// side by side, the arithmetic of their steps in SIMD lanes (GCC's vector extensions,
// which compile to the target's vector instructions: SSE2 on a baseline x86-64). A lane
// holds one pixel's ray; when the ray leaves the mesh the lane goes on to the pixel's
// next entry, and when the pixel is done it takes the next pixel. Each lane does what
// tracePixel (frame.h) does for its pixel, operation for operation and in the same
// order, without contraction (-ffp-contract=off), so the image is the same bit for bit.
// The rare cases of a step run the scalar code for their lane: an exact zero side (the
// tie-break), no clean exit, a segment over several transfer-function pieces or past
// the small-depth regime, a zero-volume tet. Loads (the tet's record and vertex, the
// table's nodes) are per lane: their addresses differ from lane to lane.
#pragma once

#include "vfray/frame.h"
#include "vfray/frame_pipeline.h"
#include "vfray/integration_mode.h"

#include <cstdint>

namespace vfray::packets
{

/// Traces every pixel of the frame in packets on `threads` threads, in mode M and the
/// frame's FrameSpec (withFrameSpec); pixels without work are cleared. Declared only:
/// each row of kIntegrationModes is instantiated in its trace_packets_<mode>.cpp (a
/// missing one fails at link time).
template <IntegrationMode M>
TraceCounts tracePackets(
  const FrameParams& F, const uint32_t* offsets, Entry* entries, glm::vec4* rgba, float* depth, int threads);

} // namespace vfray::packets
