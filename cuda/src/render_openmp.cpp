// The OpenMP backend: a thin launcher of the shared per-face and per-pixel stages.
#include "vfray/error.h"
#include "vfray/render.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace vfray
{

struct OpenMPRenderer::Buffers
{
  std::vector<uint8_t> visibleFlag;
  std::vector<uint32_t> visible;
  std::vector<glm::ivec4> bounds;
  std::vector<std::vector<std::pair<uint32_t, Entry>>> perThread;
  std::vector<uint32_t> offsets; ///< per pixel, into entries (CSR)
  std::vector<uint32_t> cursor;
  std::vector<Entry> entries;
};

OpenMPRenderer::OpenMPRenderer()
  : B(std::make_unique<Buffers>())
{
}
OpenMPRenderer::~OpenMPRenderer() = default;
OpenMPRenderer::OpenMPRenderer(OpenMPRenderer&&) noexcept = default;
OpenMPRenderer& OpenMPRenderer::operator=(OpenMPRenderer&&) noexcept = default;

void OpenMPRenderer::render(const Layout& layout, const TFTable& tf, const Camera& camera,
  const RenderOptions& opt, Image& image, RenderStats* stats)
{
  const auto start = std::chrono::steady_clock::now();
  const int threads = opt.numThreads > 0 ? opt.numThreads : omp_get_max_threads();
  const int W = camera.width, H = camera.height;
  const std::size_t numPixels = std::size_t(W) * std::size_t(H);
  if (numPixels == 0 || numPixels > std::numeric_limits<uint32_t>::max())
    throw Error("render: image size out of range");

  const FrameParams F = frameParams(layout, tf, camera, opt);
  const MeshView& m = F.trace.mesh;
  Buffers& b = *B;

  // Stage 1: visible faces.
  const std::ptrdiff_t numExt = std::ptrdiff_t(m.numExtFaces);
  b.visibleFlag.resize(std::size_t(numExt));
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::ptrdiff_t k = 0; k < numExt; ++k)
    b.visibleFlag[k] = faceMayBeVisible(m, camera, m.extFaces[k], opt.cullFootprint) ? 1 : 0;
  b.visible.clear();
  for (std::ptrdiff_t k = 0; k < numExt; ++k)
    if (b.visibleFlag[k])
      b.visible.push_back(uint32_t(k));

  // Stage 2: screen bounds.
  const std::ptrdiff_t numVisible = std::ptrdiff_t(b.visible.size());
  b.bounds.resize(b.visible.size());
  std::size_t boxPixels = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : boxPixels)
  for (std::ptrdiff_t k = 0; k < numVisible; ++k)
  {
    const glm::ivec4 box = faceBounds(m, camera, m.extFaces[b.visible[k]], opt.cullFootprint);
    b.bounds[k] = box;
    boxPixels += box.z > box.x && box.w > box.y ? std::size_t(box.z - box.x) * std::size_t(box.w - box.y) : 0;
  }

  // Stage 3a: pixels inside each visible face become entries.
  b.perThread.resize(std::size_t(threads));
  for (auto& list : b.perThread)
    list.clear();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
  for (std::ptrdiff_t k = 0; k < numVisible; ++k)
  {
    auto& out = b.perThread[std::size_t(omp_get_thread_num())];
    const uint32_t ext = m.extFaces[b.visible[k]];
    const glm::ivec4 box = b.bounds[k];
    for (int j = box.y; j < box.w; ++j)
      for (int i = box.x; i < box.z; ++i)
      {
        CrossFace face;
        float t, s;
        if (boundaryEntry(m, rayFrame(camera, i, j), ext, face, t, s))
          out.push_back({ uint32_t(j) * uint32_t(W) + uint32_t(i), Entry{ t, b.visible[k] } });
      }
  }

  // Stage 3b: group entries by pixel (counting sort; order inside a pixel is fixed by
  // tracePixel's sort, so the image does not depend on the thread count).
  b.offsets.assign(numPixels + 1, 0u);
  std::size_t total = 0;
  for (const auto& list : b.perThread)
  {
    total += list.size();
    for (const auto& e : list)
      ++b.offsets[e.first + 1];
  }
  for (std::size_t p = 0; p < numPixels; ++p)
    b.offsets[p + 1] += b.offsets[p];
  b.entries.resize(total);
  b.cursor.assign(b.offsets.begin(), b.offsets.end() - 1);
  for (const auto& list : b.perThread)
    for (const auto& e : list)
      b.entries[b.cursor[e.first]++] = e.second;

  // Stage 3c: trace every pixel.
  image.width = W;
  image.height = H;
  image.rgba.resize(numPixels);
  image.depth.resize(numPixels);
  std::size_t hit = 0, steps = 0, truncated = 0;
  // Each mode and set of features runs its own compiled loop (frame_spec.h).
  withFrameSpec(F, [&](auto spec) {
    using S = decltype(spec);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(+ : hit, steps, truncated)
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
      {
        const std::size_t p = std::size_t(j) * std::size_t(W) + std::size_t(i);
        const int count = int(b.offsets[p + 1] - b.offsets[p]);
        if (count == 0 && F.eyeTet < 0)
        {
          image.rgba[p] = glm::vec4(0.0f);
          image.depth[p] = INFINITY;
          continue;
        }
        uint32_t n = 0;
        bool cut = false;
        tracePixel<S>(F, i, j, b.entries.data() + b.offsets[p], count, image.rgba[p], image.depth[p], n, cut);
        hit += image.depth[p] < INFINITY ? 1 : 0;
        steps += n;
        truncated += cut ? 1 : 0;
      }
  });

  if (stats)
  {
    stats->visibleFaces = b.visible.size();
    stats->boxPixels = boxPixels;
    stats->entries = total;
    stats->raysHit = hit;
    stats->tetSteps = steps;
    stats->truncatedRays = truncated;
    stats->eyeInside = F.eyeTet >= 0;
    stats->backend = Backend::OpenMP;
    stats->meshBytes = layout.bytes() + tf.storage().size() * sizeof(TFNode) +
      (F.trace.integration == IntegrationMode::PsiTable ? psiTable().size() * sizeof(float) : 0);
    stats->uploadedBytes = stats->uploadedMeshBytes = stats->uploadedScalarBytes = 0;
    stats->uploadedTFBytes = stats->uploadedOtherBytes = stats->deviceAllocations = 0;
    stats->deviceMilliseconds = 0.0;
    stats->frameBytes = b.visible.size() * (sizeof(uint32_t) + sizeof(glm::ivec4)) +
      total * (sizeof(Entry) + sizeof(uint32_t)) + b.offsets.size() * sizeof(uint32_t);
    stats->milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
}

} // namespace vfray
