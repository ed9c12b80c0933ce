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

namespace
{
/// Six times the signed volumes of tet t with p in place of each vertex: all >= 0 when
/// p is inside (positive tets); their sum is the tet's own.
void subVolumes(const Layout& layout, std::ptrdiff_t t, const glm::dvec3& p, double d[4])
{
  const glm::ivec4 ids = layout.tetList[t];
  const glm::dvec3 v0(layout.vertList[ids.x]), v1(layout.vertList[ids.y]), v2(layout.vertList[ids.z]),
    v3(layout.vertList[ids.w]);
  d[0] = glm::dot(v1 - p, glm::cross(v2 - p, v3 - p));
  d[1] = glm::dot(p - v0, glm::cross(v2 - v0, v3 - v0));
  d[2] = glm::dot(v1 - v0, glm::cross(p - v0, v3 - v0));
  d[3] = glm::dot(v1 - v0, glm::cross(v2 - v0, p - v0));
}
} // namespace

int locatePoint(const Layout& layout, const glm::vec3& point, float& scalar)
{
  const std::ptrdiff_t nt = std::ptrdiff_t(layout.tetList.size());
  const glm::dvec3 p(point);
  int found = std::numeric_limits<int>::max();
  const MeshView m = layout.view();
#pragma omp parallel for reduction(min : found) schedule(static)
  for (std::ptrdiff_t t = 0; t < nt; ++t)
  {
    if (m.isZeroVolume(uint32_t(t)))
      continue;
    double d[4];
    subVolumes(layout, t, p, d);
    if (d[0] >= 0.0 && d[1] >= 0.0 && d[2] >= 0.0 && d[3] >= 0.0)
      found = std::min(found, int(t));
  }
  if (found == std::numeric_limits<int>::max())
    return -1;
  double d[4];
  subVolumes(layout, found, p, d);
  const double sum = d[0] + d[1] + d[2] + d[3];
  const glm::ivec4 ids = layout.tetList[found];
  scalar = float((d[0] * layout.vertList[ids.x].w + d[1] * layout.vertList[ids.y].w +
                   d[2] * layout.vertList[ids.z].w + d[3] * layout.vertList[ids.w].w) / sum);
  return found;
}

void OpenMPRenderer::render(const Layout& layout, const TFTable& tf, const Camera& camera,
  const RenderOptions& opt, Image& image, RenderStats* stats)
{
  const auto start = std::chrono::steady_clock::now();
  if (!(opt.earlyTermination > 0.0f && opt.earlyTermination <= 1.0f))
    throw Error("render: early termination threshold must be in (0, 1]");
  const int threads = opt.numThreads > 0 ? opt.numThreads : omp_get_max_threads();
  const int W = camera.width, H = camera.height;
  const std::size_t numPixels = std::size_t(W) * std::size_t(H);
  if (numPixels == 0 || numPixels > std::numeric_limits<uint32_t>::max())
    throw Error("render: image size out of range");

  FrameParams F;
  F.trace.mesh = layout.view();
  F.trace.tf = tf.view();
  F.trace.stopAlpha = opt.earlyTermination;
  F.trace.maxSteps = opt.maxStepsPerRay ? opt.maxStepsPerRay : uint32_t(std::min<std::size_t>(
    2 * layout.tetList.size() + 64, std::numeric_limits<uint32_t>::max()));
  F.camera = camera;
  F.farDepth = opt.farDepth;
  const MeshView& m = F.trace.mesh;
  Buffers& b = *B;

  // Stage 1: visible faces.
  const std::ptrdiff_t numExt = std::ptrdiff_t(m.numExtFaces);
  b.visibleFlag.resize(std::size_t(numExt));
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::ptrdiff_t k = 0; k < numExt; ++k)
    b.visibleFlag[k] = faceMayBeVisible(m, camera, m.extFaces[k]) ? 1 : 0;
  b.visible.clear();
  for (std::ptrdiff_t k = 0; k < numExt; ++k)
    if (b.visibleFlag[k])
      b.visible.push_back(uint32_t(k));

  // Stage 2: screen bounds.
  const std::ptrdiff_t numVisible = std::ptrdiff_t(b.visible.size());
  b.bounds.resize(b.visible.size());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::ptrdiff_t k = 0; k < numVisible; ++k)
    b.bounds[k] = faceBounds(m, camera, m.extFaces[b.visible[k]]);

  // A perspective eye inside the mesh starts every ray in its tet.
  if (!camera.parallel)
  {
    const glm::vec3 lo = layout.stats.boundsMin, hi = layout.stats.boundsMax;
    if (glm::all(glm::greaterThanEqual(camera.eye, lo)) && glm::all(glm::lessThanEqual(camera.eye, hi)))
      F.eyeTet = locatePoint(layout, camera.eye, F.eyeScalar);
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
      tracePixel(F, i, j, b.entries.data() + b.offsets[p], count, image.rgba[p], image.depth[p], n, cut);
      hit += image.depth[p] < INFINITY ? 1 : 0;
      steps += n;
      truncated += cut ? 1 : 0;
    }

  if (stats)
  {
    stats->visibleFaces = b.visible.size();
    stats->entries = total;
    stats->raysHit = hit;
    stats->tetSteps = steps;
    stats->truncatedRays = truncated;
    stats->eyeInside = F.eyeTet >= 0;
    stats->backend = Backend::OpenMP;
    stats->meshBytes = layout.bytes() + tf.storage().size() * sizeof(TFNode);
    stats->uploadedBytes = 0;
    stats->deviceMilliseconds = 0.0;
    stats->frameBytes = b.visible.size() * (sizeof(uint32_t) + sizeof(glm::ivec4)) +
      total * (sizeof(Entry) + sizeof(uint32_t)) + b.offsets.size() * sizeof(uint32_t);
    stats->milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
}

} // namespace vfray
