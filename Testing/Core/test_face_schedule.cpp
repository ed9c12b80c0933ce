// The face schedule's per-ray pieces (traceSegment with the computedFaces cache, then
// compositeSegments) run here on the OpenMP backend, so any machine checks that they give
// the pixel schedule's image, in every integration mode; the cuda-face tests check the
// kernels on the device.
#include "render_test_util.h"

#include "vfray/face_cache.h"
#include "vfray/generate.h"

#include <algorithm>

namespace
{

/// The OpenMP backend's face schedule, its cache of `cacheSlots` slots per thread, in
/// the given integration mode.
vfray::Image faceSchedule(const vfray::Layout& L, const vfray::TFTable& tf, const vfray::Camera& c, float stopAlpha,
  int cacheSlots, vfray::IntegrationMode mode)
{
  vfray::RenderOptions opt;
  opt.earlyTermination = stopAlpha;
  opt.integration = mode;
  opt.schedule = vfray::Schedule::Face;
  vfray::Image img;
  vfray::OpenMPRenderer(cacheSlots).render(L, tf, c, opt, img);
  return img;
}

vfray::Scene shellScene(double azimuth, int size)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, azimuth, 15.0, 30.0, size, size);
  return s;
}

/// In every integration mode.
void expectSameAsPixelSchedule(const vfray::Scene& s, float stopAlpha)
{
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(s.mesh));
  const vfray::TFTable tf(s.tf);
  const vfray::Camera c = vfray::Camera::fromDesc(s.camera);
  vfray::Image exactPixel;
  for (vfray::IntegrationMode mode : vfray::enumValues(vfray::kIntegrationModes))
  {
    SCOPED_TRACE(vfray::integrationModeName(mode));
    vfray::RenderOptions opt;
    opt.earlyTermination = stopAlpha;
    opt.integration = mode;
    vfray::Image pixel;
    vfray::OpenMPRenderer().render(L, tf, c, opt, pixel);
    // The modes give other images (so each mode's own image is what is checked).
    if (mode == vfray::IntegrationMode::Exact)
      exactPixel = pixel;
    else
      EXPECT_NE(vfray_test::flat(pixel), vfray_test::flat(exactPixel));
    const vfray::Image direct = faceSchedule(L, tf, c, stopAlpha, 0, mode);
    // Pieces composited after the fact against one accumulation: float rounding only.
    // With early termination each piece stops on its own opacity, so a ray that crosses
    // the threshold in a later piece keeps that whole piece: at most 1 - stopAlpha more,
    // the bound early termination has anyway.
    if (stopAlpha == 1.0f)
    {
      EXPECT_LE(vfray_test::rmse(direct, pixel), 1e-6);
    }
    EXPECT_LE(vfray_test::maxDifference(direct, pixel), 1.0 - double(stopAlpha) + 1e-6);
    std::size_t depthMismatch = 0;
    for (std::size_t p = 0; p < pixel.depth.size(); ++p)
      depthMismatch += direct.depth[p] == pixel.depth[p] ? 0 : 1;
    EXPECT_EQ(depthMismatch, 0u);
    // The cache returns what the layout holds, so it changes nothing, at any size: one
    // slot collides all the time, 32 is the device's.
    EXPECT_EQ(
      vfray_test::flat(faceSchedule(L, tf, c, stopAlpha, vfray::kFaceCacheSlots, mode)), vfray_test::flat(direct));
    EXPECT_EQ(vfray_test::flat(faceSchedule(L, tf, c, stopAlpha, 1, mode)), vfray_test::flat(direct));
  }
}

} // namespace

// Rays that leave and re-enter the shell: several segments per pixel.
TEST(FaceSchedule, NonConvexMatchesPixelSchedule)
{
  expectSameAsPixelSchedule(shellScene(75.0, 64), 1.0f);
}

// Early termination: composite stops where the pixel schedule's ray stopped.
TEST(FaceSchedule, EarlyTerminationMatchesPixelSchedule)
{
  vfray::Scene s = shellScene(30.0, 64);
  s.tf.unitDistance = 0.05f; // most rays saturate in the first wall
  expectSameAsPixelSchedule(s, 0.9f);
}

// A camera inside the mesh: the eye's segment comes first.
TEST(FaceSchedule, CameraInsideMatchesPixelSchedule)
{
  vfray::Scene s;
  s.mesh = vfray::structuredTets(6, 6, 6, vfray::HexSplit::Six, vfray::unitCube,
    [](const glm::dvec3& p) { return p.x + std::sin(4.0 * p.y) + p.z * p.z; });
  s.tf = vfray::rainbowTF(-1.0f, 3.0f, 0.7f, 0.5f);
  s.camera.position = { 0.4, 0.45, 0.3 };
  s.camera.focalPoint = { 0.6, 0.5, 0.9 };
  s.camera.viewUp = { 0, 1, 0 };
  s.camera.viewAngle = 60.0;
  s.camera.width = s.camera.height = 48;
  expectSameAsPixelSchedule(s, 1.0f);
}

// Footprint.PixelCentresOnProjectedVertices's views through the face schedule: pixel
// centres on the projected vertices of an axis-aligned grid, the eye in the plane of a
// boundary face (where entries lie at t = 0) and just off it.
TEST(FaceSchedule, EyeInABoundaryPlaneMatchesPixelSchedule)
{
  for (const glm::dvec3& shift : vfray_test::vertexGridShifts())
    for (const double z : { 1.0, 0.999 })
    {
      SCOPED_TRACE("eye at z " + std::to_string(z) + ", shift x " + std::to_string(shift.x));
      expectSameAsPixelSchedule(vfray_test::vertexGridScene(glm::dvec3(0.5, 0.5, z) + shift), 1.0f);
    }
}
