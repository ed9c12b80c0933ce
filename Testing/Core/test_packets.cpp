// The OpenMP backend's rays in packets (trace_packets.h) against the same rays traced
// one at a time (RenderOptions::packets off): the same arithmetic in the same order,
// so the image, the depth and the counters must be equal bit for bit, for every
// integration mode and feature set, every image size and thread count, and the lanes'
// rare cases: segments over several pieces of a stepped transfer function, depths past
// the small-depth regime, rays stopped by the step bound. test_fuzz compares the two on
// its random meshes too (tangled, zero-volume and overlapping cells).
#include "render_test_util.h"

#include "vfray/backend_openmp.h"
#include "vfray/compact_topology.h"
#include "vfray/generate.h"

#include <algorithm>

namespace
{

struct Frame
{
  vfray::Image image;
  vfray::RenderStats stats;
};

Frame render(
  const vfray::Layout& L, const vfray::TFTable& tf, const vfray::Camera& cam, vfray::RenderOptions opt, bool packets)
{
  opt.packets = packets;
  Frame f;
  vfray::OpenMPRenderer().render(L, tf, cam, opt, f.image, &f.stats);
  return f;
}

/// Renders with and without packets and expects the same frame; gives it.
Frame expectSame(
  const vfray::Layout& L, const vfray::TFTable& tf, const vfray::Camera& cam, const vfray::RenderOptions& opt)
{
  const Frame a = render(L, tf, cam, opt, true);
  const Frame b = render(L, tf, cam, opt, false);
  EXPECT_EQ(vfray_test::flat(a.image), vfray_test::flat(b.image));
  EXPECT_EQ(a.image.depth, b.image.depth);
  EXPECT_EQ(a.stats.raysHit, b.stats.raysHit);
  EXPECT_EQ(a.stats.tetSteps, b.stats.tetSteps);
  EXPECT_EQ(a.stats.truncatedRays, b.stats.truncatedRays);
  return a;
}

float maxAlpha(const vfray::Image& img)
{
  float a = 0.0f;
  for (const glm::vec4& p : img.rgba)
    a = std::max(a, p.w);
  return a;
}

struct Shell
{
  vfray::HostMesh mesh = vfray::defaultSceneMesh(5);
  vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(mesh));
  float lo = 0.0f, hi = 0.0f;
  Shell()
  {
    const auto range = std::minmax_element(mesh.scalars.begin(), mesh.scalars.end());
    lo = *range.first;
    hi = *range.second;
  }
  vfray::Camera camera(int w, int h, bool parallel = false) const
  {
    vfray::CameraDesc desc = vfray::orbitCamera(mesh, 75.0, 15.0, 30.0, w, h);
    if (parallel)
    {
      desc.parallel = true;
      desc.parallelScale = 0.55 * glm::length(desc.focalPoint - desc.position) * std::tan(glm::radians(15.0));
    }
    return vfray::Camera::fromDesc(desc);
  }
};

TEST(Packets, EveryModeAndFeatureSetGivesTheImageOfOneRayAtATime)
{
  const Shell s;
  vfray::HostMesh cellMesh;
  cellMesh.points = s.mesh.points;
  cellMesh.tets = s.mesh.tets;
  for (std::size_t t = 0; t < s.mesh.numTets(); ++t)
    cellMesh.cellScalars.push_back(s.mesh.scalars[std::size_t(s.mesh.tets[4 * t])] + ((t & 1) ? 0.05f : 0.0f));
  const vfray::Layout cellLayout = vfray::buildLayout(vfray::arraysOf(cellMesh));
  const vfray::TFTable tf(vfray::rainbowTF(s.lo, s.hi + 0.05f, 1.0f, 0.15f));
  const int w = 37, h = 23; // rows not a multiple of the lanes
  for (int bits = 0; bits < 16; ++bits)
    for (vfray::IntegrationMode mode : vfray::enumValues(vfray::kIntegrationModes))
    {
      const bool parallel = bits & 1, depth = bits & 2, stop = bits & 4, cell = bits & 8;
      SCOPED_TRACE(std::string(vfray::integrationModeName(mode)) + (parallel ? " parallel" : "") +
        (depth ? " depth" : "") + (stop ? " early-termination" : "") + (cell ? " cell" : ""));
      const vfray::Camera cam = s.camera(w, h, parallel);
      vfray::RenderOptions opt;
      opt.integration = mode;
      opt.earlyTermination = stop ? 0.6f : 1.0f;
      std::vector<float> far(std::size_t(w) * h, INFINITY);
      const float mid = glm::dot(0.5f * (s.layout.stats.boundsMin + s.layout.stats.boundsMax) - cam.eye, cam.forward);
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w / 2; ++i)
          far[std::size_t(j) * w + i] = mid;
      if (depth)
        opt.farDepth = far.data();
      const Frame f = expectSame(cell ? cellLayout : s.layout, tf, cam, opt);
      EXPECT_GT(maxAlpha(f.image), 0.3f); // something is drawn
    }
}

TEST(Packets, EveryImageSizeAndThreadCount)
{
  const Shell s;
  const vfray::TFTable tf(vfray::rainbowTF(s.lo, s.hi, 0.8f, 0.1f));
  for (const glm::ivec2 size : { glm::ivec2(1, 1), glm::ivec2(3, 5), glm::ivec2(64, 1), glm::ivec2(50, 41) })
    for (int threads : { 1, 2, 3 })
    {
      SCOPED_TRACE(
        std::to_string(size.x) + " x " + std::to_string(size.y) + ", " + std::to_string(threads) + " threads");
      vfray::RenderOptions opt;
      opt.numThreads = threads;
      expectSame(s.layout, tf, s.camera(size.x, size.y), opt);
    }
}

TEST(Packets, TheLanesRareCases)
{
  const Shell s;
  const vfray::Camera cam = s.camera(48, 40);
  const float span = s.hi - s.lo;
  {
    SCOPED_TRACE("a stepped band: segments over several pieces, and skipped ones");
    const vfray::TFTable band(vfray::bandTF(s.lo, s.hi, s.lo + 0.45f * span, s.lo + 0.55f * span, 1.0f, 0.02f));
    vfray::RenderOptions opt;
    const Frame f = expectSame(s.layout, band, cam, opt);
    EXPECT_GT(maxAlpha(f.image), 0.3f);
    opt.skipTransparent = false;
    expectSame(s.layout, band, cam, opt);
  }
  {
    SCOPED_TRACE("depths far past the small-depth regime");
    const vfray::TFTable dense(vfray::rainbowTF(s.lo, s.hi, 1.0f, 1e-3f));
    vfray::RenderOptions opt;
    opt.earlyTermination = 1.0f;
    const Frame f = expectSame(s.layout, dense, cam, opt);
    EXPECT_GT(maxAlpha(f.image), 0.99f);
  }
  {
    SCOPED_TRACE("rays stopped by the step bound");
    const vfray::TFTable tf(vfray::rainbowTF(s.lo, s.hi, 0.5f, 0.2f));
    vfray::RenderOptions opt;
    opt.maxStepsPerRay = 7;
    const Frame f = expectSame(s.layout, tf, cam, opt);
    EXPECT_GT(f.stats.truncatedRays, 0u);
  }
}

TEST(Packets, EveryRecordWidthAndEscapedNeighbours)
{
  // Differences beyond 3 tets escaped: most neighbours come from the escape table.
  Shell s;
  const vfray::TFTable tf(vfray::rainbowTF(s.lo, s.hi, 0.8f, 0.1f));
  const vfray::Camera cam = s.camera(40, 32);
  for (const vfray::RecordWidth width : { vfray::RecordWidth::Wide, vfray::RecordWidth::Narrow })
    for (const int64_t maxDelta : { vfray::kMaxDelta, int64_t(3) })
    {
      SCOPED_TRACE(std::string(width == vfray::RecordWidth::Wide ? "wide" : "narrow") + " records, differences to " +
        std::to_string(maxDelta));
      s.layout.compact = vfray::buildCompactTopology(s.layout, maxDelta, width);
      EXPECT_EQ(s.layout.compact.escapeSlots.empty(), maxDelta == vfray::kMaxDelta);
      const Frame f = expectSame(s.layout, tf, cam, vfray::RenderOptions{});
      EXPECT_GT(maxAlpha(f.image), 0.3f);
    }
}

} // namespace
