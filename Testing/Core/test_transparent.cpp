// Transparent ranges: segments whose scalars meet only zero opacity are traversed but
// not integrated (RenderOptions::skipTransparent). Each scene is rendered with and
// without the skip, in every integration mode, and the images must agree.
//
// Tolerance 1e-6 per RGBA value (about 8 units in the last place of a value <= 1): an
// integrated segment that crosses several zero pieces composites a zero, which applies
// the accumulator's pending Kahan compensation (under an ulp of the sum) one segment
// earlier than the skipping path does; nothing else differs. A segment skipped wrongly
// drops its whole contribution, which in these scenes is 1e-2 or more somewhere.
#include "render_test_util.h"

#include "vfray/generate.h"

#include <algorithm>

namespace
{
using vfray_test::renderLibrary;

constexpr double kTolerance = 1e-6;

constexpr auto kModes = vfray::enumValues(vfray::kIntegrationModes);

struct Band
{
  const char* name;
  vfray::TransferFunction tf;
  bool empty; ///< the image must be fully transparent
};

/// The default scene's mesh seen from the side, with the transfer functions the skip
/// must not change: an opaque band on 5% of the scalar range (ramps), bands with steps at
/// the range's low and high ends (the extreme vertices lie exactly on the step), and a
/// fully transparent one.
std::vector<Band> bands(const vfray::HostMesh& mesh, float unit)
{
  const auto range = std::minmax_element(mesh.scalars.begin(), mesh.scalars.end());
  const float lo = *range.first, hi = *range.second, w = hi - lo;
  std::vector<Band> b;
  b.push_back({ "band 47.5-52.5%", vfray::bandTF(lo, hi, lo + 0.475f * w, lo + 0.525f * w, 1.0f, unit), false });
  vfray::TransferFunction low = vfray::rainbowTF(lo, hi, 0.0f, unit);
  low.opacity = { { lo, 0.0f }, { lo, 1.0f }, { lo + 0.05f * w, 1.0f }, { lo + 0.05f * w, 0.0f } };
  b.push_back({ "steps at 0-5%", low, false });
  vfray::TransferFunction high = vfray::rainbowTF(lo, hi, 0.0f, unit);
  high.opacity = { { hi - 0.05f * w, 0.0f }, { hi - 0.05f * w, 1.0f }, { hi, 1.0f }, { hi, 0.0f } };
  b.push_back({ "steps at 95-100%", high, false });
  b.push_back({ "transparent", vfray::rainbowTF(lo, hi, 0.0f, unit), true });
  return b;
}

vfray::Scene sideScene()
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  s.camera = vfray::orbitCamera(s.mesh, 75.0, 15.0, 30.0, 80, 80); // wall, hole, wall
  return s;
}

/// Renders s with and without the skip and checks they agree: RGBA to kTolerance, and
/// depth, rays hit and tet steps exactly (traversal, early termination and opaque
/// geometry as before). Returns the image.
vfray::Image expectSkipChangesNothing(const vfray::Scene& s, vfray::RenderOptions opt, const Band& band)
{
  SCOPED_TRACE(std::string(band.name) + ", " + vfray::integrationModeName(opt.integration) +
    (opt.farDepth ? ", opaque geometry" : "") + ", early termination " + std::to_string(opt.earlyTermination));
  vfray::RenderStats on, off;
  opt.skipTransparent = true;
  const vfray::Image a = renderLibrary(s, opt, &on);
  opt.skipTransparent = false;
  const vfray::Image b = renderLibrary(s, opt, &off);
  const double diff = vfray_test::maxDifference(a, b);
  std::printf("%s, %s%s: max difference %.3g\n", band.name, vfray::integrationModeName(opt.integration),
    opt.farDepth ? ", opaque geometry" : "", diff);
  EXPECT_LE(diff, kTolerance);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(on.raysHit, off.raysHit);
  EXPECT_EQ(on.tetSteps, off.tetSteps);
  EXPECT_GT(on.raysHit, 0u);
  float maxAlpha = 0.0f;
  for (const glm::vec4& p : a.rgba)
    maxAlpha = std::max(maxAlpha, p.w);
  if (band.empty)
  {
    EXPECT_EQ(maxAlpha, 0.0f);
  }
  else if (!opt.farDepth) // geometry may hide a band
  {
    EXPECT_GT(maxAlpha, 0.3f) << "the band should show";
  }
  return a;
}

} // namespace

TEST(TransparentRanges, SkipKeepsTheImage)
{
  vfray::Scene s = sideScene();
  for (const Band& band : bands(s.mesh, 0.1f))
    for (vfray::IntegrationMode m : kModes)
    {
      s.tf = band.tf;
      vfray::RenderOptions opt;
      opt.integration = m;
      expectSkipChangesNothing(s, opt, band);
    }
}

// Rays that turn opaque in the band stop there (a short unit distance), or go on to
// the far wall (termination off): the same steps with and without the skip.
TEST(TransparentRanges, SkipKeepsEarlyTermination)
{
  vfray::Scene s = sideScene();
  for (float early : { 0.5f, 0.999f, 1.0f })
    for (const Band& band : bands(s.mesh, 0.01f))
    {
      s.tf = band.tf;
      vfray::RenderOptions opt;
      opt.earlyTermination = early;
      expectSkipChangesNothing(s, opt, band);
    }
}

// Opaque geometry halfway in: rays stop at it, transparent or not.
TEST(TransparentRanges, SkipKeepsOpaqueGeometryDepth)
{
  vfray::Scene s = sideScene();
  const vfray::Camera cam = vfray::Camera::fromDesc(s.camera);
  const glm::vec3 focal(s.camera.focalPoint);
  std::vector<float> far(std::size_t(cam.width) * std::size_t(cam.height));
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i)
      far[std::size_t(j * cam.width + i)] = glm::length(focal - cam.ray(i, j).origin);
  for (const Band& band : bands(s.mesh, 0.1f))
    for (vfray::IntegrationMode m : kModes)
    {
      s.tf = band.tf;
      vfray::RenderOptions opt;
      opt.integration = m;
      const vfray::Image whole = renderLibrary(s, opt);
      opt.farDepth = far.data();
      const vfray::Image cut = expectSkipChangesNothing(s, opt, band);
      if (!band.empty)
      {
        EXPECT_GT(vfray_test::maxDifference(whole, cut), 0.05) << band.name << ": the geometry should hide some";
      }
    }
}
