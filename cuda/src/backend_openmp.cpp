// The OpenMP backend: a thin launcher of the shared per-face and per-pixel stages on
// CPU threads; the frame's order is runFrame's (frame_pipeline.cpp).
#include "vfray/backend_openmp.h"
#include "parallel_errors.h"
#include "trace_packets.h"
#include "vfray/error.h"
#include "vfray/frame.h"
#include "vfray/host_memory.h"
#include "vfray/psi_table.h"
#include "vfray/rgba8.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace vfray
{

struct OpenMPRenderer::Buffers
{
  int FaceCacheSlots = kFaceCacheSlots;
  // This frame's.
  int threads = 1;
  std::size_t numPixels = 0;
  std::size_t boxPixels = 0;
  std::size_t total = 0; ///< entries
  std::size_t meshBytes = 0;
  bool faceSchedule = false;
  bool packets = true;
  TraceCounts traced;
  glm::vec3 centre{ 0.0f }; ///< face schedule: the sphere holding the volume (FaceCache)
  float radius = 0.0f;

  std::vector<uint8_t> visibleFlag;
  std::vector<uint32_t> visible;
  std::vector<glm::ivec4> bounds;
  std::vector<std::vector<std::pair<uint32_t, Entry>>> perThread;
  std::vector<uint32_t> offsets; ///< per pixel, into entries or segments (CSR)
  std::vector<uint32_t> cursor;
  std::vector<Entry> entries;
  std::vector<Segment> segments;
  /// The frame's float image (and depth), traced here; a Float frame hands them to its
  /// Image by swapping, an Rgba8 frame keeps them (keptFloatImage) beside its bytes.
  std::vector<glm::vec4> rgba;
  std::vector<float> depth;
  std::vector<std::uint8_t> rgba8;
};

namespace
{
/// Calls f(Cache{}) with the face schedule's cache of `slots` slots.
template <class F>
void withFaceCache(int slots, F&& f)
{
  if (slots == 0)
    f(NoFaceCache{});
  else if (slots == 1)
    f(FaceCache<1>{});
  else
    f(FaceCache<kFaceCacheSlots>{});
}

/// trace(i, j, p, count, steps, truncated) for every pixel with work (an entry, or every
/// pixel with the eye inside the mesh) on `threads` threads, a row at a time; the other
/// pixels of rgba and depth are cleared. Gives the totals.
template <class Trace>
TraceCounts eachPixel(
  const FrameParams& F, const std::vector<uint32_t>& offsets, int threads, glm::vec4* rgba, float* depth, Trace&& trace)
{
  const int W = F.camera.width, H = F.camera.height;
  std::size_t hit = 0, steps = 0, truncated = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(+ : hit, steps, truncated)
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
    {
      const std::size_t p = std::size_t(j) * std::size_t(W) + std::size_t(i);
      const int count = int(offsets[p + 1] - offsets[p]);
      if (count == 0 && F.eyeTet == kNoTet)
      {
        rgba[p] = glm::vec4(0.0f);
        depth[p] = INFINITY;
        continue;
      }
      uint32_t n = 0;
      bool cut = false;
      trace(i, j, p, count, n, cut);
      hit += depth[p] < INFINITY ? 1 : 0;
      steps += n;
      truncated += cut ? 1 : 0;
    }
  return { hit, steps, truncated };
}
} // namespace

OpenMPRenderer::OpenMPRenderer(int faceCacheSlots)
  : B(std::make_unique<Buffers>())
{
  if (faceCacheSlots != 0 && faceCacheSlots != 1 && faceCacheSlots != kFaceCacheSlots)
    throw Error("OpenMP backend: the face cache has 0, 1 or " + std::to_string(kFaceCacheSlots) + " slots");
  B->FaceCacheSlots = faceCacheSlots;
}
OpenMPRenderer::~OpenMPRenderer() = default;
OpenMPRenderer::OpenMPRenderer(OpenMPRenderer&&) noexcept = default;
OpenMPRenderer& OpenMPRenderer::operator=(OpenMPRenderer&&) noexcept = default;

void OpenMPRenderer::checkFrame(const Layout&, const Camera& camera) const
{
  const std::size_t numPixels = std::size_t(camera.width) * std::size_t(camera.height);
  if (numPixels == 0 || numPixels > std::numeric_limits<uint32_t>::max())
    throw Error("render: a " + std::to_string(camera.width) + " x " + std::to_string(camera.height) +
      " image is out of range (at most 2^32 - 1 pixels)");
  // The float image and its depth, the pixels' entry offsets, and the caller's copy of
  // the image: the entries come on top, a few a pixel where the mesh covers it.
  checkHostMemory(44.0 * double(numPixels),
    "frame: out of host memory for a " + std::to_string(camera.width) + " x " + std::to_string(camera.height) +
      " image",
    "free memory, or render a smaller image");
}

void OpenMPRenderer::beginFrame(const Layout& layout, const TFTable& tf, const RenderOptions& opt, FrameParams& F)
{
  Buffers& b = *B;
  b.threads = opt.numThreads > 0 ? opt.numThreads : omp_get_max_threads();
  b.traced = TraceCounts{};
  b.faceSchedule = opt.schedule == Schedule::Face;
  b.packets = opt.packets;
  const glm::vec3 lo = layout.frame.boundsMin, hi = layout.frame.boundsMax;
  b.centre = 0.5f * (lo + hi);
  b.radius = 0.5f * glm::length(hi - lo);
  b.meshBytes = layout.bytes() + tf.storage().size() * sizeof(TFNode) +
    (F.trace.integration == IntegrationMode::PsiTable ? psiTable().size() * sizeof(float) : 0);
  const std::size_t numPixels = std::size_t(F.camera.width) * std::size_t(F.camera.height);
  b.rgba.resize(numPixels);
  b.depth.resize(numPixels);
  if (opt.image != ImageFormat::Rgba8)
    std::vector<std::uint8_t>().swap(b.rgba8);
}

std::size_t OpenMPRenderer::selectVisible(const FrameParams& F, bool cullFootprint)
{
  Buffers& b = *B;
  const MeshView& m = F.trace.mesh;
  const std::ptrdiff_t numExt = std::ptrdiff_t(m.topo.numBoundary);
  b.visibleFlag.resize(std::size_t(numExt));
#pragma omp parallel for num_threads(b.threads) schedule(static)
  for (std::ptrdiff_t k = 0; k < numExt; ++k)
    b.visibleFlag[k] = faceMayBeVisible(m, F.camera, m.topo.boundary[k], cullFootprint) ? 1 : 0;
  b.visible.clear();
  for (std::ptrdiff_t k = 0; k < numExt; ++k)
    if (b.visibleFlag[k])
      b.visible.push_back(uint32_t(k));
  return b.visible.size();
}

void OpenMPRenderer::boundFaces(const FrameParams& F, bool cullFootprint)
{
  Buffers& b = *B;
  const MeshView& m = F.trace.mesh;
  const std::ptrdiff_t numVisible = std::ptrdiff_t(b.visible.size());
  b.bounds.resize(b.visible.size());
  std::size_t boxPixels = 0;
#pragma omp parallel for num_threads(b.threads) schedule(static) reduction(+ : boxPixels)
  for (std::ptrdiff_t k = 0; k < numVisible; ++k)
  {
    const glm::ivec4 box = faceBounds(m, F.camera, m.topo.boundary[b.visible[k]], cullFootprint);
    b.bounds[k] = box;
    boxPixels += box.z > box.x && box.w > box.y ? std::size_t(box.z - box.x) * std::size_t(box.w - box.y) : 0;
  }
  b.boxPixels = boxPixels;
}

EntryCounts OpenMPRenderer::countEntries(const FrameParams& F)
{
  Buffers& b = *B;
  const MeshView& m = F.trace.mesh;
  const int W = F.camera.width;
  b.numPixels = std::size_t(W) * std::size_t(F.camera.height);
  // Pixels inside each visible face become entries, in per-thread lists.
  const std::ptrdiff_t numVisible = std::ptrdiff_t(b.visible.size());
  b.perThread.resize(std::size_t(b.threads));
  for (auto& list : b.perThread)
    list.clear();
  ParallelErrors errors; // the lists grow: out of memory is an error, not an abort
#pragma omp parallel for num_threads(b.threads) schedule(dynamic, 64)
  for (std::ptrdiff_t k = 0; k < numVisible; ++k)
    errors.run([&] {
      auto& out = b.perThread[std::size_t(omp_get_thread_num())];
      const BoundaryFace& face0 = m.topo.boundary[b.visible[k]];
      const glm::ivec4 box = b.bounds[k];
      for (int j = box.y; j < box.w; ++j)
        for (int i = box.x; i < box.z; ++i)
        {
          CrossFace face;
          float t, s;
          if (compactBoundaryEntry(m, rayFrame(F.camera, i, j), face0, face, t, s))
            out.push_back({ uint32_t(j) * uint32_t(W) + uint32_t(i), Entry{ t, b.visible[k] } });
        }
    });
  errors.rethrow();
  // Their offsets per pixel (a counting sort's first half).
  b.offsets.assign(b.numPixels + 1, 0u);
  std::size_t total = 0;
  for (const auto& list : b.perThread)
  {
    total += list.size();
    for (const auto& e : list)
      ++b.offsets[e.first + 1];
  }
  for (std::size_t p = 0; p < b.numPixels; ++p)
    b.offsets[p + 1] += b.offsets[p];
  b.total = total;
  b.cursor.assign(b.offsets.begin(), b.offsets.end() - 1);
  return { total, b.boxPixels };
}

void OpenMPRenderer::groupEntries(const FrameParams&)
{
  // The counting sort's second half; order inside a pixel is fixed by tracePixel's sort,
  // so the image does not depend on the thread count.
  Buffers& b = *B;
  std::vector<Segment>().swap(b.segments);
  b.entries.resize(b.total);
  for (const auto& list : b.perThread)
    for (const auto& e : list)
      b.entries[b.cursor[e.first]++] = e.second;
}

void OpenMPRenderer::tracePixels(const FrameParams& F)
{
  Buffers& b = *B;
  glm::vec4* rgba = b.rgba.data();
  float* depth = b.depth.data();
  if (b.packets && F.eyeTet == kNoTet)
  {
    withIntegrationMode(F.trace.integration, [&](auto mode) {
      b.traced =
        packets::tracePackets<decltype(mode)::value>(F, b.offsets.data(), b.entries.data(), rgba, depth, b.threads);
    });
    return;
  }
  // Each mode and set of features runs its own compiled loop (frame_spec.h).
  withFrameSpec(F, [&](auto spec) {
    using S = decltype(spec);
    b.traced = eachPixel(
      F, b.offsets, b.threads, rgba, depth, [&](int i, int j, std::size_t p, int count, uint32_t& n, bool& cut) {
        tracePixel<S>(F, i, j, b.entries.data() + b.offsets[p], count, rgba[p], depth[p], n, cut);
      });
  });
}

void OpenMPRenderer::traceSegments(const FrameParams& F)
{
  // One visible face per iteration, its pixels one after the other through the cache (as
  // a device thread does its run of them); each segment goes to its pixel's next slot.
  // The face schedule (a benchmark of the paper's) runs the unspecialised code of its mode.
  Buffers& b = *B;
  std::vector<Entry>().swap(b.entries);
  b.segments.resize(b.total);
  const MeshView& m = F.trace.mesh;
  const std::ptrdiff_t numVisible = std::ptrdiff_t(b.visible.size());
  std::size_t steps = 0, truncated = 0;
  withIntegrationMode(F.trace.integration, [&](auto mode) {
    using S = Unspecialised<decltype(mode)::value>;
    withFaceCache(b.FaceCacheSlots, [&](auto emptyCache) {
#pragma omp parallel for num_threads(b.threads) schedule(dynamic, 1) reduction(+ : steps, truncated)
      for (std::ptrdiff_t k = 0; k < numVisible; ++k)
      {
        const BoundaryFace& face0 = m.topo.boundary[b.visible[k]];
        const glm::ivec4 box = b.bounds[k];
        auto cache = emptyCache;
        cache.clear();
        for (int j = box.y; j < box.w; ++j)
          for (int i = box.x; i < box.z; ++i)
          {
            const RayFrame r = rayFrame(F.camera, i, j);
            CrossFace face;
            float t, s;
            if (!compactBoundaryEntry(m, r, face0, face, t, s))
              continue;
            cache.setRange(r, b.centre, b.radius);
            const int p = j * F.camera.width + i;
            uint32_t n = 0;
            bool cut = false;
            const Segment seg = traceSegment<S>(F, r, p, b.visible[k], face, t, s, cache, n, cut);
            uint32_t slot;
#pragma omp atomic capture
            slot = b.cursor[std::size_t(p)]++;
            b.segments[slot] = seg;
            steps += n;
            truncated += cut ? 1 : 0;
          }
      }
    });
  });
  b.traced = { 0, steps, truncated };
}

void OpenMPRenderer::compositeSegments(const FrameParams& F)
{
  Buffers& b = *B;
  glm::vec4* rgba = b.rgba.data();
  float* depth = b.depth.data();
  withIntegrationMode(F.trace.integration, [&](auto mode) {
    using S = Unspecialised<decltype(mode)::value>;
    const TraceCounts c = eachPixel(
      F, b.offsets, b.threads, rgba, depth, [&](int i, int j, std::size_t p, int count, uint32_t& n, bool& cut) {
        vfray::compositeSegments<S>(F, i, j, b.segments.data() + b.offsets[p], count, rgba[p], depth[p], n, cut);
      });
    b.traced.raysHit += c.raysHit;
    b.traced.tetSteps += c.tetSteps;
    b.traced.truncatedRays += c.truncatedRays;
  });
}

TraceCounts OpenMPRenderer::finishFrame(const RenderOptions& opt, Image& image)
{
  // The image is on the host already: a Float frame's goes to the caller by a swap (the
  // caller's old buffers come back for the next frame), an Rgba8 frame's is converted.
  Buffers& b = *B;
  if (opt.image == ImageFormat::Float)
  {
    image.rgba.swap(b.rgba);
    if (opt.depthImage)
      image.depth.swap(b.depth);
    else
      image.depth.clear();
    return b.traced;
  }
  image.rgba.clear();
  image.depth.clear();
  const std::ptrdiff_t numPixels = std::ptrdiff_t(b.rgba.size());
  b.rgba8.resize(4 * b.rgba.size());
  const glm::vec4* rgba = b.rgba.data();
  std::uint8_t* out = b.rgba8.data();
#pragma omp parallel for num_threads(b.threads) schedule(static)
  for (std::ptrdiff_t p = 0; p < numPixels; ++p)
    toRgba8(rgba[p], out + 4 * p);
  image.rgba8 = out;
  return b.traced;
}

void OpenMPRenderer::keptFloatImage(Image& image)
{
  const Buffers& b = *B;
  std::copy(b.rgba.begin(), b.rgba.end(), image.rgba.begin());
  std::copy(b.depth.begin(), b.depth.end(), image.depth.begin());
}

FrameCosts OpenMPRenderer::frameCosts(const FrameParams&) const
{
  const Buffers& b = *B;
  FrameCosts c;
  const std::size_t perEntry = b.faceSchedule ? sizeof(Segment) : sizeof(Entry);
  c.frameBytes = b.visible.size() * (sizeof(uint32_t) + sizeof(glm::ivec4)) + b.total * (perEntry + sizeof(uint32_t)) +
    b.offsets.size() * sizeof(uint32_t);
  // An Rgba8 frame's images stay here; a Float frame's are its caller's.
  if (!b.rgba8.empty())
    c.frameBytes += b.rgba.size() * sizeof(glm::vec4) + b.depth.size() * sizeof(float) + b.rgba8.size();
  c.meshBytes = b.meshBytes;
  return c;
}

} // namespace vfray
