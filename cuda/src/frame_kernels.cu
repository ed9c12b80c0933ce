// The CUDA backend's kernels: each is a thin loop over faces or pixels around the
// shared per-face and per-pixel code of frame.h; compaction and scans go through CUB.
#include "device_buffer.h"
#include "frame_kernels.h"
#include "kernel_util.cuh"

#include "vfray/face_cache.h"
#include "vfray/rgba8.h"

#include <cub/device/device_scan.cuh>
#include <cub/device/device_select.cuh>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace vfray::kernels
{
namespace
{
/// Stages 3a and 3b: a grid-stride loop over every visible face's box pixels, sized
/// to fill any current GPU several times over.
constexpr int kEntryBlock = 256, kEntryGrid = 2048;
constexpr int kFaceScheduleBlock = 64;

struct VisibleFace
{
  MeshView m;
  Camera c;
  bool cullFootprint;
  __device__ bool operator()(uint32_t k) const { return faceMayBeVisible(m, c, m.topo.boundary[k], cullFootprint); }
};

/// Tile-order index -> pixel index (or ~0 outside the image).
struct TileToPixel
{
  int width, height;
  __host__ __device__ uint32_t operator()(uint32_t q) const
  {
    const uint32_t tilesX = uint32_t((width + kTileW - 1) / kTileW);
    const uint32_t tile = q / (kTileW * kTileH), in = q % (kTileW * kTileH);
    const uint32_t i = (tile % tilesX) * kTileW + in % kTileW;
    const uint32_t j = (tile / tilesX) * kTileH + in / kTileW;
    return i < uint32_t(width) && j < uint32_t(height) ? j * uint32_t(width) + i : ~0u;
  }
};

struct HasWork
{
  const uint32_t* counts;
  bool all;
  __device__ bool operator()(uint32_t p) const { return p != ~0u && (all || counts[p] > 0); }
};

using TiledPixels = thrust::transform_iterator<TileToPixel, thrust::counting_iterator<uint32_t>>;

__global__ void boundsKernel(MeshView m, Camera c, bool cullFootprint, const uint32_t* visible, uint32_t n,
  glm::ivec4* bounds, unsigned long long* areas)
{
  const uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n)
  {
    const glm::ivec4 box = vfray::faceBounds(m, c, m.topo.boundary[visible[k]], cullFootprint);
    bounds[k] = box;
    const int w = box.z - box.x, h = box.w - box.y;
    areas[k] = w > 0 && h > 0 ? (unsigned long long)w * (unsigned long long)h : 0ull;
  }
  else if (k == n)
    areas[n] = 0ull; // the scan's last element becomes the total
}

/// Calls op(pixel, k, t) for every pixel of every visible face's box whose ray enters
/// through that face. The boxes' pixels are numbered one after the other (starts: the
/// exclusive scan of their areas) and spread evenly over a grid-stride loop, so a mesh
/// of a few large faces keeps every thread as busy as one of many small faces.
template <class Op>
__device__ void forEntries(const MeshView& m, const Camera& c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, Op op)
{
  const unsigned long long total = starts[n];
  const unsigned long long stride = (unsigned long long)gridDim.x * blockDim.x;
  for (unsigned long long g = (unsigned long long)blockIdx.x * blockDim.x + threadIdx.x; g < total; g += stride)
  {
    uint32_t lo = 0, hi = n - 1; // the last face whose range starts at or before g
    while (lo < hi)
    {
      const uint32_t mid = (lo + hi + 1) >> 1;
      if (starts[mid] <= g)
        lo = mid;
      else
        hi = mid - 1;
    }
    const glm::ivec4 box = bounds[lo];
    const unsigned long long q = g - starts[lo];
    const unsigned long long w = (unsigned long long)(box.z - box.x);
    const int i = box.x + int(q % w), j = box.y + int(q / w);
    CrossFace face;
    float t, s;
    if (compactBoundaryEntry(m, rayFrame(c, i, j), m.topo.boundary[visible[lo]], face, t, s))
      op(uint32_t(j) * uint32_t(c.width) + uint32_t(i), lo, t);
  }
}

__global__ void countKernel(MeshView m, Camera c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, uint32_t* counts)
{
  forEntries(m, c, visible, bounds, starts, n, [&](uint32_t p, uint32_t, float) { atomicAdd(&counts[p], 1u); });
}

__global__ void fillKernel(MeshView m, Camera c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, const uint32_t* offsets, uint32_t* cursor, Entry* entries)
{
  forEntries(m, c, visible, bounds, starts, n, [&](uint32_t p, uint32_t k, float t) {
    entries[offsets[p] + atomicAdd(&cursor[p], 1u)] = Entry{ t, visible[k] };
  });
}

__global__ void clearKernel(glm::vec4* rgba, float* depth, std::size_t n)
{
  const std::size_t p = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (p < n)
  {
    rgba[p] = glm::vec4(0.0f);
    depth[p] = INFINITY;
  }
}

/// One pixel a thread: a 16-byte load, a 4-byte store.
__global__ void rgba8Kernel(const float4* rgba, uchar4* out, std::size_t n)
{
  const std::size_t p = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (p < n)
  {
    const float4 c = rgba[p];
    out[p] = make_uchar4(toUnorm8(c.x), toUnorm8(c.y), toUnorm8(c.z), toUnorm8(c.w));
  }
}

// The face schedule (a benchmark of the paper's) runs the unspecialised code of its mode.
template <class Cache, IntegrationMode M>
__global__ void __launch_bounds__(kFaceScheduleBlock)
  traceFacesKernel(FrameParams F, const uint32_t* visible, const glm::ivec4* bounds, glm::vec3 centre, float radius,
    const uint32_t* offsets, uint32_t* cursor, Segment* segments, Counters* counters)
{
  const uint32_t k = blockIdx.x;
  const glm::ivec4 box = bounds[k];
  const int w = box.z - box.x, h = box.w - box.y;
  const uint32_t area = w > 0 && h > 0 ? uint32_t(w) * uint32_t(h) : 0u;
  // Each thread takes a run of neighbouring pixels, whose rays share tets (the cache).
  const uint32_t chunk = (area + blockDim.x - 1) / blockDim.x;
  const uint32_t begin = threadIdx.x * chunk, end = min(area, begin + chunk);
  const MeshView& m = F.trace.mesh;
  const BoundaryFace b = m.topo.boundary[visible[k]];
  Cache cache;
  cache.clear();
  unsigned long long steps = 0, truncated = 0;
  for (uint32_t q = begin; q < end; ++q)
  {
    const int i = box.x + int(q % uint32_t(w)), j = box.y + int(q / uint32_t(w));
    const RayFrame r = rayFrame(F.camera, i, j);
    CrossFace face;
    float t, s;
    if (!compactBoundaryEntry(m, r, b, face, t, s))
      continue;
    cache.setRange(r, centre, radius);
    const int p = j * F.camera.width + i;
    uint32_t n = 0;
    bool cut = false;
    const Segment seg = traceSegment<Unspecialised<M>>(F, r, p, visible[k], face, t, s, cache, n, cut);
    segments[offsets[p] + atomicAdd(&cursor[p], 1u)] = seg;
    steps += n;
    truncated += cut ? 1 : 0;
  }
  addCounters(counters, steps, 0, truncated);
}

template <IntegrationMode M>
__global__ void __launch_bounds__(kPixelBlock) compositeKernel(FrameParams F, const uint32_t* offsets,
  Segment* segments, glm::vec4* rgba, float* depth, Counters* counters, OverlapList overlaps)
{
  const std::size_t numPixels = std::size_t(F.camera.width) * std::size_t(F.camera.height);
  const std::size_t p = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  uint32_t steps = 0;
  bool truncated = false, hit = false;
  if (p < numPixels)
  {
    const int count = int(offsets[p + 1] - offsets[p]);
    if (count == 0 && F.eyeTet == kNoTet)
    {
      rgba[p] = glm::vec4(0.0f);
      depth[p] = INFINITY;
    }
    else
    {
      const int i = int(p % std::size_t(F.camera.width)), j = int(p / std::size_t(F.camera.width));
      if (compositeSegmentIntervals<Unspecialised<M>>(
            F, i, j, segments + offsets[p], count, rgba[p], depth[p], steps, truncated))
        overlaps.pixels[atomicAdd(overlaps.count, 1u)] = uint32_t(p);
      hit = depth[p] < INFINITY;
    }
  }
  addCounters(counters, steps, hit ? 1 : 0, truncated ? 1 : 0);
}

/// The n pixels the trace or composite kernel left (their rays' layers overlap), a
/// thread each: traceOverlappingPixel over their items (entries or segments, sorted by
/// that kernel). Its layers live in local memory, so it runs only where there are any.
template <IntegrationMode M, class Item>
__global__ void __launch_bounds__(kPixelBlock) overlapsKernel(FrameParams F, const uint32_t* pixels, uint32_t n,
  const uint32_t* offsets, const Item* items, glm::vec4* rgba, Counters* counters)
{
  const uint32_t q = blockIdx.x * blockDim.x + threadIdx.x;
  uint32_t steps = 0;
  bool truncated = false;
  if (q < n)
  {
    const uint32_t p = pixels[q];
    const int i = int(p % uint32_t(F.camera.width)), j = int(p / uint32_t(F.camera.width));
    traceOverlappingPixel<Unspecialised<M>>(
      F, i, j, items + offsets[p], int(offsets[p + 1] - offsets[p]), rgba[p], steps, truncated);
  }
  addCounters(counters, steps, 0, truncated ? 1 : 0);
}

template <class Item>
void launchOverlaps(const FrameParams& F, const uint32_t* pixels, uint32_t n, const uint32_t* offsets,
  const Item* items, glm::vec4* rgba, Counters* counters, cudaStream_t stream)
{
  if (n == 0)
    return;
  withIntegrationMode(F.trace.integration, [&](auto mode) {
    overlapsKernel<decltype(mode)::value, Item>
      <<<blocksFor(n, kPixelBlock), kPixelBlock, 0, stream>>>(F, pixels, n, offsets, items, rgba, counters);
  });
  VFRAY_CUDA_CHECK_LAUNCH();
}
} // namespace

std::size_t scratchBytes(std::size_t numExtFaces, std::size_t numPixels, std::size_t numTiledPixels)
{
  std::size_t a = 0, b = 0, c = 0;
  VFRAY_CUDA_CHECK(cub::DeviceSelect::If(nullptr, a, thrust::counting_iterator<uint32_t>(0), (uint32_t*)nullptr,
    (uint32_t*)nullptr, numExtFaces, VisibleFace{}));
  VFRAY_CUDA_CHECK(
    cub::DeviceScan::ExclusiveSum(nullptr, b, (const uint32_t*)nullptr, (uint32_t*)nullptr, numPixels + 1));
  VFRAY_CUDA_CHECK(
    cub::DeviceSelect::If(nullptr, c, TiledPixels(thrust::counting_iterator<uint32_t>(0), TileToPixel{ 1, 1 }),
      (uint32_t*)nullptr, (uint32_t*)nullptr, numTiledPixels, HasWork{}));
  std::size_t d = 0;
  VFRAY_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(
    nullptr, d, (const unsigned long long*)nullptr, (unsigned long long*)nullptr, numExtFaces + 1));
  return std::max(std::max(a, b), std::max(c, d));
}

void selectVisible(const MeshView& m, const Camera& c, bool cullFootprint, uint32_t* visible, uint32_t* count,
  void* scratch, std::size_t bytes, cudaStream_t stream)
{
  VFRAY_CUDA_CHECK(cub::DeviceSelect::If(scratch, bytes, thrust::counting_iterator<uint32_t>(0), visible, count,
    m.topo.numBoundary, VisibleFace{ m, c, cullFootprint }, stream));
}

void faceBounds(const MeshView& m, const Camera& c, bool cullFootprint, const uint32_t* visible, uint32_t n,
  glm::ivec4* bounds, unsigned long long* areas, unsigned long long* starts, void* scratch, std::size_t bytes,
  cudaStream_t stream)
{
  boundsKernel<<<blocksFor(std::size_t(n) + 1, 128), 128, 0, stream>>>(m, c, cullFootprint, visible, n, bounds, areas);
  VFRAY_CUDA_CHECK_LAUNCH();
  VFRAY_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(scratch, bytes, areas, starts, std::size_t(n) + 1, stream));
}

void countEntries(const MeshView& m, const Camera& c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, uint32_t* counts, cudaStream_t stream)
{
  if (n == 0)
    return;
  countKernel<<<kEntryGrid, kEntryBlock, 0, stream>>>(m, c, visible, bounds, starts, n, counts);
  VFRAY_CUDA_CHECK_LAUNCH();
}

void scanOffsets(const uint32_t* counts, uint32_t* offsets, std::size_t numPixels, void* scratch, std::size_t bytes,
  cudaStream_t stream)
{
  VFRAY_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(scratch, bytes, counts, offsets, numPixels + 1, stream));
}

void fillEntries(const MeshView& m, const Camera& c, const uint32_t* visible, const glm::ivec4* bounds,
  const unsigned long long* starts, uint32_t n, const uint32_t* offsets, uint32_t* cursor, Entry* entries,
  cudaStream_t stream)
{
  if (n == 0)
    return;
  fillKernel<<<kEntryGrid, kEntryBlock, 0, stream>>>(m, c, visible, bounds, starts, n, offsets, cursor, entries);
  VFRAY_CUDA_CHECK_LAUNCH();
}

void selectActivePixels(const uint32_t* counts, int width, int height, bool all, uint32_t* active, uint32_t* count,
  void* scratch, std::size_t bytes, cudaStream_t stream)
{
  VFRAY_CUDA_CHECK(cub::DeviceSelect::If(scratch, bytes,
    TiledPixels(thrust::counting_iterator<uint32_t>(0), TileToPixel{ width, height }), active, count,
    tiledPixels(width, height), HasWork{ counts, all }, stream));
}

__global__ void faultKernel() {}

void injectedFault(cudaStream_t stream)
{
  const char* fault = std::getenv("VFRAY_CUDA_INJECT_FAULT");
  if (!fault || std::strcmp(fault, "trace") != 0)
    return;
  faultKernel<<<1, 2048, 0, stream>>>(); // above every device's 1024 threads a block
  VFRAY_CUDA_CHECK_LAUNCH();
}

void clearImage(glm::vec4* rgba, float* depth, std::size_t numPixels, cudaStream_t stream)
{
  clearKernel<<<blocksFor(numPixels, 256), 256, 0, stream>>>(rgba, depth, numPixels);
  VFRAY_CUDA_CHECK_LAUNCH();
}

void convertRgba8(const glm::vec4* rgba, uchar4* out, std::size_t numPixels, cudaStream_t stream)
{
  static_assert(sizeof(glm::vec4) == sizeof(float4), "a pixel is 4 floats");
  if (numPixels == 0)
    return;
  // The buffers come from cudaMalloc, aligned for float4.
  rgba8Kernel<<<blocksFor(numPixels, 256), 256, 0, stream>>>(reinterpret_cast<const float4*>(rgba), out, numPixels);
  VFRAY_CUDA_CHECK_LAUNCH();
}

void tracePixels(const FrameParams& F, const uint32_t* active, uint32_t numActive, const uint32_t* offsets,
  Entry* entries, glm::vec4* rgba, float* depth, Counters* counters, OverlapList overlaps, cudaStream_t stream)
{
  if (numActive == 0)
    return;
  withIntegrationMode(F.trace.integration, [&](auto mode) {
    launchTracePixels<decltype(mode)::value>(
      F, active, numActive, offsets, entries, rgba, depth, counters, overlaps, stream);
  });
}

void traceFaces(const FrameParams& F, const uint32_t* visible, const glm::ivec4* bounds, uint32_t n,
  const glm::vec3& centre, float radius, const uint32_t* offsets, uint32_t* cursor, Segment* segments,
  Counters* counters, cudaStream_t stream)
{
  if (n == 0)
    return;
  // VFRAY_CUDA_FACE_CACHE=0 (benchmarks only) runs the face schedule without the cache.
  static const bool cached = [] {
    const char* v = std::getenv("VFRAY_CUDA_FACE_CACHE");
    return !(v && std::strcmp(v, "0") == 0);
  }();
  // The uncached variant exists for Exact only (benchmarks of the cache).
  if (!cached && F.trace.integration == IntegrationMode::Exact)
    traceFacesKernel<NoFaceCache, IntegrationMode::Exact>
      <<<n, kFaceScheduleBlock, 0, stream>>>(F, visible, bounds, centre, radius, offsets, cursor, segments, counters);
  else
    withIntegrationMode(F.trace.integration, [&](auto mode) {
      traceFacesKernel<FaceCache<kFaceCacheSlots>, decltype(mode)::value>
        <<<n, kFaceScheduleBlock, 0, stream>>>(F, visible, bounds, centre, radius, offsets, cursor, segments, counters);
    });
  VFRAY_CUDA_CHECK_LAUNCH();
}

void compositePixels(const FrameParams& F, const uint32_t* offsets, Segment* segments, glm::vec4* rgba, float* depth,
  Counters* counters, OverlapList overlaps, cudaStream_t stream)
{
  const std::size_t numPixels = std::size_t(F.camera.width) * std::size_t(F.camera.height);
  withIntegrationMode(F.trace.integration, [&](auto mode) {
    compositeKernel<decltype(mode)::value><<<blocksFor(numPixels, kPixelBlock), kPixelBlock, 0, stream>>>(
      F, offsets, segments, rgba, depth, counters, overlaps);
  });
  VFRAY_CUDA_CHECK_LAUNCH();
}

void traceOverlaps(const FrameParams& F, const uint32_t* pixels, uint32_t n, const uint32_t* offsets,
  const Entry* entries, glm::vec4* rgba, Counters* counters, cudaStream_t stream)
{
  launchOverlaps(F, pixels, n, offsets, entries, rgba, counters, stream);
}

void traceOverlaps(const FrameParams& F, const uint32_t* pixels, uint32_t n, const uint32_t* offsets,
  const Segment* segments, glm::vec4* rgba, Counters* counters, cudaStream_t stream)
{
  launchOverlaps(F, pixels, n, offsets, segments, rgba, counters, stream);
}

} // namespace vfray::kernels
