// Coordinates at every scale (cuda/README.md, "Coordinates at every scale"): a mesh, its
// camera and its unit distance scaled together draw the same image, from 1e-30 to 1e30,
// and so does a mesh far from the origin. The layout's frame (vfray::LayoutFrame) scales by a power of
// two, so such a scale gives the image bit for bit; other scales are checked against the
// reference renderer, in double precision, at the bounds of the scene at unit scale.
#include "render_test_util.h"

#include "vfray/error.h"
#include "vfray/layout.h"

#include <cstdio>

using namespace vfray_test;

namespace
{

/// The non-convex shell of Render.NonConvexMeshAgainstReference, seen from the side
/// (wall, hole, wall), perspective or parallel.
vfray::Scene shellScene(bool parallel)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, 75.0, 15.0, 30.0, 64, 64);
  s.camera.parallel = parallel;
  return s;
}

/// The scene with every length multiplied by k and then moved by `offset`: points,
/// camera, parallel scale and unit distance.
vfray::Scene scaled(const vfray::Scene& s, double k, const glm::dvec3& offset = glm::dvec3(0.0))
{
  vfray::Scene out = s;
  for (std::size_t i = 0; i < s.mesh.points.size(); ++i)
    out.mesh.points[i] = float(k * double(s.mesh.points[i]) + offset[int(i % 3)]);
  out.camera.position = k * s.camera.position + offset;
  out.camera.focalPoint = k * s.camera.focalPoint + offset;
  out.camera.parallelScale = k * s.camera.parallelScale;
  out.tf.unitDistance = float(k * double(s.tf.unitDistance));
  return out;
}

/// v to float and back, through volatile floats: GCC 12 at -O3 with -mavx2 or -mfma
/// (ContractedHostBuild) compiled glm::dvec3(glm::vec3(v)), and plain float variables,
/// in the test below to no conversion at all, so the camera kept its double digits.
glm::dvec3 roundedToFloat(const glm::dvec3& v)
{
  volatile float x = float(v.x), y = float(v.y), z = float(v.z);
  return { x, y, z };
}

std::size_t differingPixels(const vfray::Image& a, const vfray::Image& b)
{
  std::size_t n = 0;
  for (std::size_t p = 0; p < a.rgba.size(); ++p)
    n += a.rgba[p] == b.rgba[p] ? 0 : 1;
  return n;
}

std::size_t coveredPixels(const vfray::Image& img)
{
  std::size_t n = 0;
  for (const glm::vec4& c : img.rgba)
    n += c.w > 0.0f ? 1 : 0;
  return n;
}

} // namespace

TEST(Scale, PowersOfTwoDrawTheSameImage)
{
  for (bool parallel : { false, true })
  {
    const vfray::Scene unit = shellScene(parallel);
    const vfray::Image want = renderLibrary(unit);
    ASSERT_GT(coveredPixels(want), want.rgba.size() / 4);
    const float unitScale = vfray::buildLayout(vfray::arraysOf(unit.mesh)).frame.scale;
    for (int e : { -100, -60, -20, 20, 60, 100 })
    {
      const double k = std::ldexp(1.0, e);
      const vfray::Scene s = scaled(unit, k);
      const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
      EXPECT_EQ(layout.frame.scale, std::ldexp(unitScale, e)) << "2^" << e;
      const vfray::Image img =
        renderLayout(layout, vfray::TFTable(s.tf), vfray::Camera::fromDesc(s.camera), vfray::RenderOptions{});
      EXPECT_EQ(differingPixels(img, want), 0u) << (parallel ? "parallel" : "perspective") << ", 2^" << e;
      // The depth image is in world lengths: k times the unit scene's.
      std::size_t wrongDepth = 0;
      for (std::size_t p = 0; p < img.depth.size(); ++p)
        wrongDepth += img.depth[p] == float(k * double(want.depth[p])) ? 0 : 1;
      EXPECT_EQ(wrongDepth, 0u) << "2^" << e;
    }
  }
}

// The far depth of opaque geometry is in world lengths too, and an eye inside the mesh
// is found in the layout's frame.
TEST(Scale, FarDepthAndEyeInsideScaleWithTheMesh)
{
  vfray::Scene unit = shellScene(false);
  // Inside the shell's wall: every ray starts in the eye's tet.
  const vfray::Layout probe = vfray::buildLayout(vfray::arraysOf(unit.mesh));
  const glm::ivec4 t0 = probe.tetList[0];
  glm::dvec3 inside(0.0);
  for (int k = 0; k < 4; ++k)
    inside += 0.25 * glm::dvec3(probe.frame.toWorld(glm::vec3(probe.vertList[vfray::component(t0, k)])));
  vfray::Scene eyeIn = unit;
  eyeIn.camera.position = inside;
  const vfray::Image wantInside = renderLibrary(eyeIn);
  std::vector<float> farUnit(64 * 64, 0.5f * float(glm::length(unit.camera.focalPoint - unit.camera.position)));
  vfray::RenderOptions cut;
  cut.farDepth = farUnit.data();
  const vfray::Image wantCut = renderLibrary(unit, cut);
  ASSERT_GT(differingPixels(wantCut, renderLibrary(unit)), 0u) << "the far depth should cut";
  for (int e : { -90, 90 })
  {
    const double k = std::ldexp(1.0, e);
    vfray::RenderStats stats;
    const vfray::Image inside2 = renderLibrary(scaled(eyeIn, k), {}, &stats);
    EXPECT_TRUE(stats.eyeInside) << "2^" << e;
    EXPECT_EQ(differingPixels(inside2, wantInside), 0u) << "eye inside, 2^" << e;
    std::vector<float> far(farUnit.size());
    for (std::size_t p = 0; p < far.size(); ++p)
      far[p] = float(k * double(farUnit[p]));
    vfray::RenderOptions scaledCut;
    scaledCut.farDepth = far.data();
    EXPECT_EQ(differingPixels(renderLibrary(scaled(unit, k), scaledCut), wantCut), 0u) << "far depth, 2^" << e;
  }
}

TEST(Scale, EveryDecadeAgainstReference)
{
  for (bool parallel : { false, true })
  {
    const vfray::Scene unit = shellScene(parallel);
    for (int e = -30; e <= 30; e += 5)
    {
      const vfray::Scene s = scaled(unit, std::pow(10.0, e));
      const vfref::ImageError err = compareWithReference(s);
      std::printf(
        "%s, scale 1e%d: RMSE %.3g max %.3g\n", parallel ? "parallel" : "perspective", e, err.rmseRGBA, err.maxRGBA);
      // The bounds of the scene at unit scale (Render.NonConvexMeshAgainstReference).
      EXPECT_LT(err.rmseRGBA, 1e-4) << "1e" << e;
      EXPECT_LT(err.maxRGBA, 5e-3) << "1e" << e;
    }
  }
}

// A mesh 1e6 times its size from the origin, in float coordinates that hold it exactly
// (a grid of eighths around 2^20): the rays measure its vertices from their origin, so
// the products of coordinates keep their precision.
TEST(Scale, FloatMeshFarFromTheOriginAgainstReference)
{
  vfray::Scene unit;
  unit.mesh = vfray::structuredTets(8, 8, 8, vfray::HexSplit::Six, vfray::unitCube,
    [](const glm::dvec3& p) { return std::sin(4.0 * p.x) + p.y * p.z; });
  const auto range = std::minmax_element(unit.mesh.scalars.begin(), unit.mesh.scalars.end());
  unit.tf = vfray::rainbowTF(*range.first, *range.second, 0.9f, 0.4f);
  unit.camera = vfray::orbitCamera(unit.mesh, 30.0, 25.0, 30.0, 64, 64);
  for (const glm::dvec3 offset : { glm::dvec3(1 << 20, -(1 << 20), 1 << 19), glm::dvec3(-(1 << 21), 0.0, 0.0) })
  {
    vfray::Scene s = scaled(unit, 1.0, offset);
    // The camera in float too, so that the library's and the reference's are the same.
    s.camera.position = roundedToFloat(s.camera.position);
    s.camera.focalPoint = roundedToFloat(s.camera.focalPoint);
    const vfref::ImageError err = compareWithReference(s);
    std::printf("offset (%g, %g, %g): RMSE %.3g max %.3g\n", offset.x, offset.y, offset.z, err.rmseRGBA, err.maxRGBA);
    EXPECT_LT(err.rmseRGBA, 1e-4);
    EXPECT_LT(err.maxRGBA, 5e-3);
  }
}

// Double coordinates 1e6 to 1e12 times the mesh's size from the origin, as VTK holds them: the caller measures the
// points from an origin near the mesh (MeshArrays::origin) and gives the camera in
// double (CameraDesc); the image is the one at the origin.
TEST(Scale, DoubleMeshFarFromTheOriginAgainstReference)
{
  const vfray::Scene unit = shellScene(false);
  const vfref::Image ref = vfref::render(unit);
  // Up to 1e12: beyond, a double camera itself is off by more than 1e-4 of the mesh.
  for (double d : { 1e6, 1e9, 1e12 })
  {
    const glm::dvec3 offset = d * glm::dvec3(0.6, -0.8, 0.3);
    vfray::MeshArrays arrays = vfray::arraysOf(unit.mesh);
    arrays.origin = offset;
    const vfray::Layout layout = vfray::buildLayout(arrays);
    vfray::CameraDesc camera = unit.camera;
    camera.position += offset;
    camera.focalPoint += offset;
    const vfray::Image img = renderLayout(layout, vfray::TFTable(unit.tf), camera);
    expectSaneAgainst(ref.rgba, img);
    const vfref::ImageError err = vfref::compare(ref.rgba, flat(img));
    std::printf("offset %g: RMSE %.3g max %.3g\n", d, err.rmseRGBA, err.maxRGBA);
    EXPECT_LT(err.rmseRGBA, 1e-4) << d;
    EXPECT_LT(err.maxRGBA, 5e-3) << d;
  }
}

TEST(Scale, ExtentBeyondFloatLengthsIsAnError)
{
  const vfray::HostMesh cube =
    vfray::structuredTets(1, 1, 1, vfray::HexSplit::Five, vfray::unitCube, [](const glm::dvec3& p) { return p.x; });
  auto spanning = [&](float halfExtent) {
    vfray::HostMesh m = cube;
    for (float& x : m.points)
      x = (2.0f * x - 1.0f) * halfExtent;
    return m;
  };
  // Coordinates of +-2e38, finite floats, 4e38 apart.
  try
  {
    vfray::buildLayout(vfray::arraysOf(spanning(2e38f)));
    ADD_FAILURE() << "a mesh of extent 4e38 was taken";
  }
  catch (const vfray::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("extent"), std::string::npos) << e.what();
  }
  // Just inside the limit it is taken, in its frame.
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(spanning(4.5e37f)));
  EXPECT_EQ(L.stats.numTets, 5u);
  EXPECT_EQ(L.stats.numZeroVolume, 0u);
  EXPECT_EQ(L.frame.scale, std::ldexp(1.0f, 126));
}
