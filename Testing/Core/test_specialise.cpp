// Specialised per-ray code (frame_spec.h): every integration mode with every set of
// features (perspective or parallel, opaque depth or none, early termination or none,
// point or cell scalars) runs a loop compiled for it. Each must give the image of the
// unspecialised code, which tests every feature at run time.
//
// On OpenMP the two are the same arithmetic in the same order, so the images must be
// identical bit for bit. On CUDA nvcc may contract multiply-adds differently in two
// instantiations, so there the bound is 1e-6 per RGBA value (a few ulps of values <= 1);
// a feature compiled in or out wrongly (a depth ignored, a ray stopped early, a cell
// read at its vertices' scalars) changes these scenes by 1e-2 or more.
#include "render_test_util.h"

#include "vfray/generate.h"

#include <algorithm>

namespace
{
using vfray_test::maxDifference;
using vfray_test::renderLayout;

struct Case
{
  bool parallel, depth, stop, cell;
  vfray::IntegrationMode mode;

  std::string name() const
  {
    return std::string(vfray::integrationModeName(mode)) + (parallel ? " parallel" : " perspective") +
      (depth ? " depth" : "") + (stop ? " early-termination" : "") + (cell ? " cell" : " point");
  }
};

TEST(Specialise, EveryFeatureSetGivesTheUnspecialisedImage)
{
  const vfray::HostMesh point = vfray::defaultSceneMesh(5);
  vfray::HostMesh cell;
  cell.points = point.points;
  cell.tets = point.tets;
  for (std::size_t t = 0; t < point.numTets(); ++t)
    cell.cellScalars.push_back(point.scalars[std::size_t(point.tets[4 * t])] + ((t & 1) ? 0.05f : 0.0f));
  const vfray::Layout pointLayout = vfray::buildLayout(vfray::arraysOf(point));
  const vfray::Layout cellLayout = vfray::buildLayout(vfray::arraysOf(cell));
  const auto range = std::minmax_element(point.scalars.begin(), point.scalars.end());
  const vfray::TFTable tf(vfray::rainbowTF(*range.first, *range.second + 0.05f, 1.0f, 0.15f));
  const int size = 40;
  const bool onCuda = vfray_test::testBackend() == vfray::Backend::CUDA;

  for (int bits = 0; bits < 16; ++bits)
    for (vfray::IntegrationMode mode : vfray::enumValues(vfray::kIntegrationModes))
    {
      const Case c{ (bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0, mode };
      SCOPED_TRACE(c.name());
      vfray::CameraDesc desc = vfray::orbitCamera(point, 75.0, 15.0, 30.0, size, size);
      if (c.parallel)
      {
        desc.parallel = true;
        desc.parallelScale = 0.55 * glm::length(desc.focalPoint - desc.position) * std::tan(glm::radians(15.0));
      }
      const vfray::Camera cam = vfray::Camera::fromDesc(desc);
      vfray::RenderOptions opt;
      opt.integration = mode;
      opt.earlyTermination = c.stop ? 0.6f : 1.0f;
      // Opaque geometry across the middle of the volume on the left half of the image.
      std::vector<float> far(std::size_t(size) * size, INFINITY);
      const float mid =
        glm::dot(0.5f * (pointLayout.stats.boundsMin + pointLayout.stats.boundsMax) - cam.eye, cam.forward);
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size / 2; ++i)
          far[std::size_t(j) * size + i] = mid;
      if (c.depth)
        opt.farDepth = far.data();
      const vfray::Layout& L = c.cell ? cellLayout : pointLayout;
      const vfray::Image spec = renderLayout(L, tf, cam, opt);
      opt.specialise = false;
      const vfray::Image general = renderLayout(L, tf, cam, opt);
      if (onCuda)
      {
        EXPECT_LE(maxDifference(spec, general), 1e-6);
      }
      else
      {
        EXPECT_EQ(vfray_test::flat(spec), vfray_test::flat(general));
        EXPECT_EQ(spec.depth, general.depth);
      }
      float alpha = 0.0f;
      for (const auto& p : spec.rgba)
        alpha = std::max(alpha, p.w);
      EXPECT_GT(alpha, 0.3f); // something is drawn
    }
}

/// The features change these scenes: without that the test above could not tell a
/// feature compiled out wrongly from one that does nothing here.
TEST(Specialise, EachFeatureChangesTheScene)
{
  const vfray::HostMesh point = vfray::defaultSceneMesh(5);
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(point));
  const auto range = std::minmax_element(point.scalars.begin(), point.scalars.end());
  const vfray::TFTable tf(vfray::rainbowTF(*range.first, *range.second + 0.05f, 1.0f, 0.15f));
  const vfray::Camera cam = vfray::Camera::fromDesc(vfray::orbitCamera(point, 75.0, 15.0, 30.0, 40, 40));
  vfray::RenderOptions plain;
  plain.earlyTermination = 1.0f;
  const vfray::Image base = renderLayout(L, tf, cam, plain);
  vfray::RenderOptions stop = plain;
  stop.earlyTermination = 0.6f;
  EXPECT_GT(maxDifference(renderLayout(L, tf, cam, stop), base), 1e-2);
  std::vector<float> far(40 * 40, glm::dot(0.5f * (L.stats.boundsMin + L.stats.boundsMax) - cam.eye, cam.forward));
  vfray::RenderOptions depth = plain;
  depth.farDepth = far.data();
  EXPECT_GT(maxDifference(renderLayout(L, tf, cam, depth), base), 1e-2);
}

} // namespace
