// Launchers of the CUDA backend's kernels (frame_kernels.cu). Each runs one stage of
// the shared per-face or per-pixel code on `stream` and checks its launch.
#pragma once

#include "vfray/frame.h"

#include <cuda_runtime.h>

#include <cstddef>

namespace vfray::kernels
{

/// Per-frame totals the kernels add up.
struct Counters
{
  unsigned long long tetSteps;
  unsigned long long raysHit;
  unsigned long long truncated;
};

/// Pixels whose rays' layers overlap, which the trace and composite kernels list for
/// traceOverlaps (room for every pixel), their number at *count (zeroed by the caller).
struct OverlapList
{
  uint32_t* pixels = nullptr;
  uint32_t* count = nullptr;
};

/// Screen tiles of one warp: 8 x 4 pixels.
constexpr int kTileW = 8, kTileH = 4;
inline std::size_t tiledPixels(int w, int h)
{
  return std::size_t((w + kTileW - 1) / kTileW) * std::size_t((h + kTileH - 1) / kTileH) * kTileW * kTileH;
}

/// Temporary storage CUB needs for the compactions and the scan below.
std::size_t scratchBytes(std::size_t numExtFaces, std::size_t numPixels, std::size_t numTiledPixels);

/// Stage 1: indices k of the boundary faces that may be visible -> visible, count
/// (cullFootprint: RenderOptions').
void selectVisible(const MeshView& m, const Camera& c, bool cullFootprint, uint32_t* visible, uint32_t* count,
  void* scratch, std::size_t scratchBytes, cudaStream_t stream);
/// Stage 2: screen bounds of each visible face, and where each box's pixels start in
/// the numbering of all boxes' pixels (starts: n + 1, the last one the total; areas:
/// n + 1 of room).
void faceBounds(const MeshView& m, const Camera& c, bool cullFootprint, const uint32_t* visible, uint32_t n,
  glm::ivec4* bounds, unsigned long long* areas, unsigned long long* starts, void* scratch, std::size_t scratchBytes,
  cudaStream_t stream);
/// Stage 3a: entries per pixel (counts, numPixels + 1 of them, zeroed by the caller).
void countEntries(const MeshView& m, const Camera& c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, uint32_t* counts, cudaStream_t stream);
/// counts -> exclusive offsets (numPixels + 1).
void scanOffsets(const uint32_t* counts, uint32_t* offsets, std::size_t numPixels, void* scratch,
  std::size_t scratchBytes, cudaStream_t stream);
/// Stage 3b: each pixel's entries at its offset (cursor zeroed by the caller).
void fillEntries(const MeshView& m, const Camera& c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, const uint32_t* offsets, uint32_t* cursor, Entry* entries,
  cudaStream_t stream);
/// Pixels with work (an entry, or every pixel when the eye is inside), in tile order.
void selectActivePixels(const uint32_t* counts, int width, int height, bool all, uint32_t* active, uint32_t* count,
  void* scratch, std::size_t scratchBytes, cudaStream_t stream);
/// Zero colour and infinite depth everywhere.
void clearImage(glm::vec4* rgba, float* depth, std::size_t numPixels, cudaStream_t stream);
/// The float image rounded to 8 bits a channel (toUnorm8, rgba8.h), as the OpenMP
/// backend rounds it.
void convertRgba8(const glm::vec4* rgba, uchar4* out, std::size_t numPixels, cudaStream_t stream);
/// Stage 3c, pixel schedule, in mode M: declared only, each row of kIntegrationModes
/// instantiated in its trace_pixels_<mode>.cu (a missing one fails at link time).
template <IntegrationMode M>
void launchTracePixels(const FrameParams& F, const uint32_t* active, uint32_t numActive, const uint32_t* offsets,
  Entry* entries, glm::vec4* rgba, float* depth, Counters* counters, OverlapList overlaps, cudaStream_t stream);

/// Stage 3c, pixel schedule: tracePixelIntervals for each active pixel, in the frame's
/// FrameSpec; the pixels it leaves go to `overlaps`.
void tracePixels(const FrameParams& F, const uint32_t* active, uint32_t numActive, const uint32_t* offsets,
  Entry* entries, glm::vec4* rgba, float* depth, Counters* counters, OverlapList overlaps, cudaStream_t stream);
/// Stage 3c, face schedule: one block per visible face traces its entries into segments
/// (cursor zeroed by the caller), then each pixel composites its segments.
void traceFaces(const FrameParams& F, const uint32_t* visible, const glm::ivec4* bounds, uint32_t n,
  const glm::vec3& centre, float radius, const uint32_t* offsets, uint32_t* cursor, Segment* segments,
  Counters* counters, cudaStream_t stream);
void compositePixels(const FrameParams& F, const uint32_t* offsets, Segment* segments, glm::vec4* rgba, float* depth,
  Counters* counters, OverlapList overlaps, cudaStream_t stream);
/// The n pixels of `pixels` that the trace or composite kernel left: traceOverlappingPixel
/// over their entries or segments.
void traceOverlaps(const FrameParams& F, const uint32_t* pixels, uint32_t n, const uint32_t* offsets,
  const Entry* entries, glm::vec4* rgba, Counters* counters, cudaStream_t stream);
void traceOverlaps(const FrameParams& F, const uint32_t* pixels, uint32_t n, const uint32_t* offsets,
  const Segment* segments, glm::vec4* rgba, Counters* counters, cudaStream_t stream);

/// For tests of device faults: a launch that fails as a kernel that cannot run does
/// (cudaErrorInvalidConfiguration, through the launch check), when the environment sets
/// VFRAY_CUDA_INJECT_FAULT=trace. The backend calls it after its trace kernels.
void injectedFault(cudaStream_t stream);

} // namespace vfray::kernels
