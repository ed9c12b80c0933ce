// Image tests of the OpenMP backend against the independent reference renderer and
// against analytic integrals (cuda/README.md, stiff cases 5, 6, 9-12 at scene level; 5, 6 and
// 9-11 also in the other integration modes, within their bounds).
#include "render_test_util.h"
#include "ref_camera.h"

#include "vfray/error.h"
#include "vfray/generate.h"

#include <algorithm>
#include <cstring>

namespace
{
using vfray_test::compareWithReference;
using vfray_test::renderLibrary;

constexpr auto kModes = vfray::enumValues(vfray::kIntegrationModes);

vfray::RenderOptions inMode(vfray::IntegrationMode m)
{
  vfray::RenderOptions opt;
  opt.integration = m;
  return opt;
}

double linearField(const glm::dvec3& p)
{
  return p.x + 2.0 * p.y + 3.0 * p.z;
}

vfray::Scene cubeScene(vfray::HostMesh mesh, int size)
{
  vfray::Scene s;
  s.mesh = std::move(mesh);
  s.tf = vfray::rainbowTF(0.0f, 6.0f, 0.9f, 0.7f);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, size, size);
  return s;
}

} // namespace

// A linear field is represented exactly by every tessellation of the cube, so each must
// give the analytic image (acceptance: RMSE <= 1e-4).
TEST(Render, LinearCubeEveryTessellationIsAnalytic)
{
  const auto map = vfray::unitCube;
  const std::vector<std::pair<const char*, vfray::HostMesh>> meshes = {
    { "six", vfray::structuredTets(4, 4, 4, vfray::HexSplit::Six, map, linearField) },
    { "five", vfray::structuredTets(5, 5, 5, vfray::HexSplit::Five, map, linearField) },
    { "five refined", vfray::refine8(vfray::structuredTets(2, 2, 2, vfray::HexSplit::Five, map, linearField)) },
  };
  for (const auto& [name, mesh] : meshes)
  {
    const vfray::Scene s = cubeScene(mesh, 96);
    const std::vector<double> exact = vfray_test::analyticCube(s, linearField);
    const vfray::Image img = renderLibrary(s);
    vfray_test::expectSaneAgainst(exact, img);
    const vfref::ImageError e = vfref::compare(exact, vfray_test::flat(img));
    std::printf("linear cube, %s: RMSE %.3g max %.3g\n", name, e.rmseRGBA, e.maxRGBA);
    EXPECT_LT(e.rmseRGBA, 1e-4) << name;
    EXPECT_LT(e.maxRGBA, 1e-3) << name;
  }
}

// cuda/README.md, stiff case 9: a parallel view down the z axis with pixel centres exactly on the
// projected vertices, edges and (edge-on) faces of the grid.
TEST(Render, PixelCentresOnProjectedVerticesAndEdges)
{
  for (auto split : { vfray::HexSplit::Six, vfray::HexSplit::Five })
  {
    vfray::Scene s = cubeScene(vfray::structuredTets(4, 4, 4, split, vfray::unitCube, linearField), 32);
    // Pixel size 1/16 and centres at x = (i - 8) / 16, so grid lines (multiples of 1/4)
    // and the cells' diagonals pass through pixel centres; all values are exact in float.
    s.camera.parallel = true;
    s.camera.parallelScale = 1.0;
    s.camera.position = { 0.46875, 0.46875, 3.0 };
    s.camera.focalPoint = { 0.46875, 0.46875, 0.0 };
    s.camera.viewUp = { 0.0, 1.0, 0.0 };
    const std::vector<double> exact = vfray_test::analyticCube(s, linearField);
    const double dc = vfray_test::maxSegmentColourChange(s);
    for (vfray::IntegrationMode mode : kModes)
    {
      SCOPED_TRACE(vfray::integrationModeName(mode));
      const vfray::Image img = renderLibrary(s, inMode(mode));
      double worst = 0.0;
      std::size_t compared = 0;
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i)
        {
          // The footprint's own border (x or y = 0 or 1) is a ray along a boundary face:
          // inside or outside are both right there.
          if (i <= 8 || i >= 24 || j <= 8 || j >= 24)
            continue;
          ++compared;
          const std::size_t p = std::size_t(j) * 32 + std::size_t(i);
          const double bound = vfray_test::modeFactor(mode) * dc * exact[4 * p + 3];
          for (int k = 0; k < 4; ++k)
            worst = std::max(worst, std::fabs(double(img.rgba[p][k]) - exact[4 * p + k]) - (k < 3 ? bound : 0.0));
        }
      EXPECT_EQ(compared, 15u * 15u);
      EXPECT_LT(worst, 1e-5) << "beyond the mode's bound";
      for (const auto& c : img.rgba)
        EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w));
    }
  }
}

// cuda/README.md, stiff case 11: a perspective eye inside the mesh, once generic and once exactly on
// a vertex.
TEST(Render, CameraInsideTheMesh)
{
  for (glm::dvec3 eye : { glm::dvec3(0.43, 0.52, 0.61), glm::dvec3(0.5, 0.5, 0.5) })
  {
    vfray::Scene s = cubeScene(vfray::structuredTets(4, 4, 4, vfray::HexSplit::Six, vfray::unitCube, linearField), 64);
    s.camera.position = eye;
    s.camera.focalPoint = eye + glm::dvec3(1.0, 0.3, -0.2);
    s.camera.viewAngle = 60.0;
    const std::vector<double> exact = vfray_test::analyticCube(s, linearField);
    const double dc = vfray_test::maxSegmentColourChange(s);
    for (vfray::IntegrationMode mode : kModes)
    {
      SCOPED_TRACE(vfray::integrationModeName(mode));
      vfray::RenderStats stats;
      const vfray::Image img = renderLibrary(s, inMode(mode), &stats);
      EXPECT_TRUE(stats.eyeInside);
      vfray_test::expectSaneAgainst(exact, img);
      vfray_test::expectWithinModeBound(exact, img, mode, dc, 1e-3);
      if (mode == vfray::IntegrationMode::Exact)
      {
        const vfref::ImageError e = vfref::compare(exact, vfray_test::flat(img));
        EXPECT_LT(e.rmseRGBA, 1e-4);
        EXPECT_LT(e.maxRGBA, 1e-3);
      }
    }
  }
}

// cuda/README.md, stiff case 12: a non-convex mesh, rays leaving and re-entering.
TEST(Render, NonConvexMeshAgainstReference)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, 75.0, 15.0, 30.0, 96, 96); // from the side: wall, hole, wall
  vfray::RenderStats stats;
  renderLibrary(s, {}, &stats);
  EXPECT_GT(stats.entries, stats.raysHit + stats.raysHit / 10) << "the view should re-enter the shell";
  const vfref::ImageError e = compareWithReference(s);
  std::printf("non-convex: RMSE %.3g max %.3g\n", e.rmseRGBA, e.maxRGBA);
  // Float positions and closed forms against double quadrature: measured ~5e-6.
  EXPECT_LT(e.rmseRGBA, 1e-4);
  EXPECT_LT(e.maxRGBA, 5e-3);
}

TEST(Render, OpaqueGeometryDepthStopsRays)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(5);
  s.tf = vfray::rainbowTF(-1.5f, 1.5f, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, 10.0, 40.0, 30.0, 64, 64);
  // A far plane through the focal point, as distance along each ray.
  const vfref::RayCamera cam = vfref::RayCamera::fromDesc(s.camera);
  const double focal = glm::length(s.camera.focalPoint - s.camera.position);
  std::vector<double> farT(64 * 64);
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i)
    {
      vfref::Vec3 o, d;
      cam.ray(i, j, o, d);
      farT[j * 64 + i] = focal / vfref::dot(d, cam.forward);
    }
  const vfref::ImageError e = compareWithReference(s, {}, &farT);
  EXPECT_LT(e.rmseRGBA, 1e-4);
  EXPECT_LT(e.maxRGBA, 5e-3);
  // and it did cut: the full image differs
  const vfref::ImageError full = compareWithReference(s);
  EXPECT_LT(full.rmseRGBA, 1e-4);
  vfray::RenderOptions opt;
  std::vector<float> far(farT.begin(), farT.end());
  opt.farDepth = far.data();
  const auto cut = vfray_test::flat(renderLibrary(s, opt));
  const auto whole = vfray_test::flat(renderLibrary(s));
  double diff = 0.0;
  for (std::size_t k = 0; k < cut.size(); ++k)
    diff = std::max(diff, double(std::fabs(cut[k] - whole[k])));
  EXPECT_GT(diff, 0.05);
}

namespace
{
/// A constant field (0.5) on a column mesh, constant colour and opacity, seen down -z by
/// a parallel camera over (x, y): the centre pixel is C (1 - exp(-tau D)).
vfray::Scene constantColumn(
  vfray::HostMesh mesh, glm::vec3 color, float opacity, float unit, double x, double y, int size)
{
  vfray::Scene s;
  s.mesh = std::move(mesh);
  s.tf.color = { { 0.0f, color.x, color.y, color.z }, { 1.0f, color.x, color.y, color.z } };
  s.tf.opacity = { { 0.0f, opacity }, { 1.0f, opacity } };
  s.tf.unitDistance = unit;
  s.camera.parallel = true;
  s.camera.parallelScale = 0.5;
  s.camera.position = { x, y, 3.0 };
  s.camera.focalPoint = { x, y, 0.0 };
  s.camera.width = s.camera.height = size;
  return s;
}

double constantField(const glm::dvec3&)
{
  return 0.5;
}
} // namespace

// cuda/README.md, stiff case 6: cell sizes 1e3 apart along the ray.
TEST(Render, GradedMeshClosedForm)
{
  const vfray::Scene s = constantColumn(
    vfray::structuredTets(
      3, 3, 40, vfray::HexSplit::Six,
      [](const glm::dvec3& p) { return glm::dvec3(p.x, p.y, (std::pow(1000.0, p.z) - 1.0) / 999.0); }, constantField),
    { 0.2f, 0.4f, 0.8f }, 0.7f, 0.5f, 0.51, 0.47, 16);
  const double alpha = -std::expm1(-0.7 / 0.5 * 1.0);
  for (vfray::IntegrationMode mode : kModes) // constant colour: every mode is exact
  {
    SCOPED_TRACE(vfray::integrationModeName(mode));
    const glm::vec4 c = renderLibrary(s, inMode(mode)).rgba[8 * 16 + 8];
    EXPECT_NEAR(c.w, alpha, 2e-6);
    EXPECT_NEAR(c.z, 0.8 * alpha, 2e-6);
  }
}

// cuda/README.md, stiff case 5 at scene level: 10,000 thin layers (not 1e6: 6e4 tets keep the test
// under a second), tau d = 1e-4 each, total opacity 1 - e^-1, in every integration
// mode (constant colour: each mode's colour error, a multiple of |c_b - c_f|, is 0).
TEST(Render, ManyThinCells)
{
  const vfray::Scene s =
    constantColumn(vfray::structuredTets(1, 1, 10000, vfray::HexSplit::Six, vfray::unitCube, constantField),
      { 1.0f, 1.0f, 1.0f }, 1.0f, 1.0f, 0.43, 0.61, 8);
  for (vfray::IntegrationMode mode : kModes)
  {
    SCOPED_TRACE(vfray::integrationModeName(mode));
    vfray::RenderStats stats;
    const vfray::Image img = renderLibrary(s, inMode(mode), &stats);
    const double alpha = 1.0 - std::exp(-1.0);
    EXPECT_NEAR(img.rgba[4 * 8 + 4].w, alpha, 1e-5);
    EXPECT_NEAR(img.rgba[4 * 8 + 4].x, alpha, 1e-5);
    EXPECT_EQ(stats.truncatedRays, 0u);
    for (const glm::vec4& c : img.rgba)
      EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w));
  }
}

// cuda/README.md, stiff case 10: a zero-volume tet and inverted tets change nothing, seen from the
// side where rays enter through the zero-volume tet and from the side where they leave,
// in every integration mode.
TEST(Render, ZeroVolumeAndInvertedTetsChangeNothing)
{
  for (double elevation : { 20.0, -70.0 })
  {
    vfray::Scene s = cubeScene(vfray::structuredTets(3, 3, 3, vfray::HexSplit::Five, vfray::unitCube, linearField), 48);
    s.camera = vfray::orbitCamera(s.mesh, 30.0, elevation, 30.0, 48, 48);
    vfray::Scene inverted = s;
    for (std::size_t t = 0; t < inverted.mesh.numTets(); t += 2)
      std::swap(inverted.mesh.tets[4 * t], inverted.mesh.tets[4 * t + 3]);

    // A flat tet glued onto a boundary face on z = 0 (its fourth point in that plane).
    vfray::Scene flat = s;
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(s.mesh));
    const uint64_t ext = L.extFaces[0];
    const glm::ivec4 tet = L.tetList[ext >> 2];
    const int f = int(ext & 3);
    const int a = tet[vfray::faceVertex(f, 0)], b = tet[vfray::faceVertex(f, 1)], c = tet[vfray::faceVertex(f, 2)];
    const glm::vec3 pa(L.vertList[a]), pb(L.vertList[b]), pc(L.vertList[c]);
    ASSERT_EQ(pa.z + pb.z + pc.z, 0.0f);
    const glm::vec3 q = (pa + pb + pc) / 3.0f;
    flat.mesh.points.insert(flat.mesh.points.end(), { q.x, q.y, q.z });
    flat.mesh.scalars.push_back(100.0f); // would show if it contributed
    const int64_t id = int64_t(flat.mesh.numPoints() - 1);
    flat.mesh.tets.insert(flat.mesh.tets.end(), { a, b, c, id });
    EXPECT_EQ(vfray::buildLayout(vfray::arraysOf(flat.mesh)).stats.numZeroVolume, 1u);

    for (vfray::IntegrationMode mode : kModes)
    {
      SCOPED_TRACE(vfray::integrationModeName(mode));
      const auto base = vfray_test::flat(renderLibrary(s, inMode(mode)));
      const auto inv = vfray_test::flat(renderLibrary(inverted, inMode(mode)));
      const auto fl = vfray_test::flat(renderLibrary(flat, inMode(mode)));
      double dInv = 0.0, dFlat = 0.0;
      for (std::size_t k = 0; k < base.size(); ++k)
      {
        dInv = std::max(dInv, double(std::fabs(inv[k] - base[k])));
        dFlat = std::max(dFlat, double(std::fabs(fl[k] - base[k])));
      }
      EXPECT_LT(dInv, 1e-5) << "elevation " << elevation;
      EXPECT_LT(dFlat, 1e-5) << "elevation " << elevation;
    }
  }
}

TEST(Render, SameImageForAnyThreadCount)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  s.tf = vfray::rainbowTF(-1.5f, 1.5f, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 80, 80);
  vfray::RenderOptions one, two, three;
  one.numThreads = 1;
  two.numThreads = 2;
  three.numThreads = 3;
  const auto a = vfray_test::flat(renderLibrary(s, one));
  EXPECT_EQ(a, vfray_test::flat(renderLibrary(s, two)));
  EXPECT_EQ(a, vfray_test::flat(renderLibrary(s, three)));
}

TEST(Render, EarlyTerminationStopsAtThreshold)
{
  vfray::Scene s = cubeScene(vfray::structuredTets(12, 12, 12, vfray::HexSplit::Six, vfray::unitCube, linearField), 48);
  s.tf.unitDistance = 0.05f;
  vfray::RenderOptions off, half;
  off.earlyTermination = 1.0f;
  half.earlyTermination = 0.5f;
  vfray::RenderStats sOff, sHalf;
  const vfray::Image full = renderLibrary(s, off, &sOff);
  const vfray::Image cut = renderLibrary(s, half, &sHalf);
  std::size_t stopped = 0;
  for (std::size_t p = 0; p < full.rgba.size(); ++p)
  {
    // A ray stops after the segment that crosses the threshold, not before.
    EXPECT_LE(cut.rgba[p].w, full.rgba[p].w);
    if (full.rgba[p].w >= 0.5f)
    {
      EXPECT_GE(cut.rgba[p].w, 0.5f);
    }
    stopped += cut.rgba[p].w < full.rgba[p].w - 0.01f ? 1 : 0;
  }
  EXPECT_GT(stopped, 100u);
  EXPECT_LT(sHalf.tetSteps, sOff.tetSteps);
}

TEST(Render, RejectsBadCameraAndOptions)
{
  vfray::CameraDesc d;
  d.focalPoint = d.position;
  EXPECT_THROW(vfray::Camera::fromDesc(d), vfray::Error);
  d = {};
  d.viewUp = { 0.0, 0.0, 1.0 }; // parallel to the view direction
  EXPECT_THROW(vfray::Camera::fromDesc(d), vfray::Error);
  d = {};
  d.width = 0;
  EXPECT_THROW(vfray::Camera::fromDesc(d), vfray::Error);
  d = {};
  d.position = { 1e300, 0.0, 0.0 }; // finite in double, infinite in float
  d.focalPoint = { 0.0, 0.0, 0.0 };
  EXPECT_THROW(vfray::Camera::fromDesc(d), vfray::Error);
  vfray::Scene s = cubeScene(vfray::structuredTets(1, 1, 1, vfray::HexSplit::Six, vfray::unitCube, linearField), 8);
  vfray::RenderOptions opt;
  opt.earlyTermination = 0.0f;
  EXPECT_THROW(renderLibrary(s, opt), vfray::Error);
}

// A tet given twice is a valid layout (every face shared by two tets, so no boundary)
// whose connectivity sends a ray back and forth between the copies. Seen from inside,
// the step bound must end each ray, with the tet's stretch counted once and nothing
// non-finite.
TEST(Render, DuplicatedTetIsDrawnOnce)
{
  // A tet given twice: its four faces are each shared by the two copies, which lie on
  // one side of each (folded, and cut: cuda/README.md, "Tangled meshes"). Once a cycle
  // of the walk; now two intervals of each ray, the second wholly integrated already.
  vfray::Scene s;
  s.mesh.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  s.mesh.scalars = { 0, 0, 0, 0 };
  s.mesh.tets = { 0, 1, 2, 3, 0, 1, 2, 3 };
  s.tf.color = { { 0.0f, 1.0f, 1.0f, 1.0f } };
  s.tf.opacity = { { 0.0f, 0.5f } };
  s.tf.unitDistance = 1.0f;
  s.camera.position = { 0.2, 0.2, 0.2 };
  s.camera.focalPoint = { 1.0, 1.0, 0.9 };
  s.camera.viewAngle = 40.0;
  s.camera.width = s.camera.height = 32;
  EXPECT_EQ(vfray::buildLayout(vfray::arraysOf(s.mesh)).stats.numFoldedFaces, 4u);
  vfray::RenderStats stats;
  const vfray::Image img = renderLibrary(s, {}, &stats);
  EXPECT_GT(stats.raysHit, 0u);
  EXPECT_EQ(stats.truncatedRays, 0u);
  vfray::Scene single = s;
  single.mesh.tets.resize(4);
  const vfray::Image once = renderLibrary(single);
  for (std::size_t p = 0; p < img.rgba.size(); ++p)
    EXPECT_EQ(img.rgba[p], once.rgba[p]) << "pixel " << p;
}

TEST(Render, StepBoundStopsRays)
{
  // RenderOptions::maxStepsPerRay bounds each ray's tet visits (all its intervals): a
  // broken mesh cannot hold a ray forever. Three steps do not cross the shell.
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(4);
  s.tf = vfray::rainbowTF(-1.5f, 1.5f, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 32, 32);
  vfray::RenderOptions opt;
  opt.maxStepsPerRay = 3;
  vfray::RenderStats stats;
  renderLibrary(s, opt, &stats);
  EXPECT_GT(stats.raysHit, 0u);
  EXPECT_GT(stats.truncatedRays, 0u);
  EXPECT_LE(stats.tetSteps, std::size_t(3) * stats.raysHit);
}

// The compact topology in wide records and with nearly every neighbour in its escape
// table (differences of at most 3), in records of each width, draws the image the
// layout's own (narrow records, no escapes) draws, bit for bit: from outside and from an
// eye inside, on a non-convex shell and a tangled mesh, with each schedule. Where cells
// overlap along a ray (the reference's overlaps), CUDA and OpenMP may order tied entries
// differently, and renderLayout's comparison of the two leaves those pixels out.
TEST(Render, EscapedNeighboursDrawTheSameImage)
{
  auto field = [](const glm::dvec3& p) { return std::sin(3.0 * p.x) + p.y * p.z; };
  const vfray::HostMesh meshes[] = { vfray::defaultSceneMesh(6),
    vfray::structuredTets(8, 8, 8, vfray::HexSplit::Five, vfray::foldedCube, field) };
  const std::pair<int64_t, vfray::RecordWidth> variants[] = { { vfray::kMaxDelta, vfray::RecordWidth::Wide },
    { int64_t(3), vfray::RecordWidth::Narrow }, { int64_t(3), vfray::RecordWidth::Wide } };
  for (const vfray::HostMesh& mesh : meshes)
  {
    const vfray::Layout plain = vfray::buildLayout(vfray::arraysOf(mesh));
    ASSERT_TRUE(plain.compact.escapeSlots.empty());
    ASSERT_TRUE(plain.compact.narrow);
    const auto range = std::minmax_element(mesh.scalars.begin(), mesh.scalars.end());
    const vfray::TransferFunction tfDesc = vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
    const vfray::TFTable tf(tfDesc);
    vfray::CameraDesc inside = vfray::orbitCamera(mesh, 30.0, 20.0, 30.0, 48, 40);
    // The eye at a tet's centroid, looking at the middle of the mesh.
    const glm::ivec4 tv = plain.tetList[plain.tetList.size() / 3];
    glm::vec3 centroid(0.0f);
    for (int k = 0; k < 4; ++k)
      centroid += 0.25f * glm::vec3(plain.vertList[std::size_t(vfray::component(tv, k))]);
    inside.position = plain.frame.toWorld(centroid);
    inside.focalPoint = plain.frame.toWorld(0.5f * (plain.frame.boundsMin + plain.frame.boundsMax));
    inside.viewAngle = 100.0;
    const vfray::CameraDesc cams[2] = { vfray::orbitCamera(mesh, 30.0, 20.0, 30.0, 48, 40), inside };
    std::vector<int> overlaps[2];
    for (int view = 0; view < 2; ++view)
      overlaps[view] = vfref::render(vfray::Scene{ mesh, tfDesc, cams[view] }).overlaps;
    for (const auto& [maxDelta, width] : variants)
    {
      vfray::Layout other = vfray::buildLayout(vfray::arraysOf(mesh)); // its own id: uploaded anew
      other.compact = vfray::buildCompactTopology(other, maxDelta, width);
      const std::string what =
        std::string(width == vfray::RecordWidth::Narrow ? "narrow" : "wide") + (maxDelta == 3 ? ", escaped" : "");
      ASSERT_EQ(other.compact.narrow, width == vfray::RecordWidth::Narrow);
      if (maxDelta == 3)
      {
        ASSERT_GT(other.compact.escapeSlots.size(), plain.stats.numTets);
      }
      for (int view = 0; view < 2; ++view)
        for (vfray::Schedule schedule : { vfray::Schedule::Pixel, vfray::Schedule::Face })
        {
          const vfray::CameraDesc& cam = cams[view];
          vfray::RenderOptions opt;
          opt.schedule = schedule;
          vfray::RenderStats a, b;
          const vfray::Image ia = vfray_test::renderLayout(plain, tf, cam, opt, &a, &overlaps[view]);
          const vfray::Image ib = vfray_test::renderLayout(other, tf, cam, opt, &b, &overlaps[view]);
          ASSERT_GT(a.raysHit, 100u);
          ASSERT_EQ(a.eyeInside, view == 1);
          EXPECT_EQ(a.tetSteps, b.tetSteps) << what;
          ASSERT_EQ(ia.rgba.size(), ib.rgba.size());
          EXPECT_EQ(std::memcmp(ia.rgba.data(), ib.rgba.data(), ia.rgba.size() * sizeof(glm::vec4)), 0)
            << what << ", " << vfray::scheduleName(schedule) << (view == 1 ? ", eye inside" : "");
          EXPECT_EQ(std::memcmp(ia.depth.data(), ib.depth.data(), ia.depth.size() * sizeof(float)), 0) << what;
        }
    }
  }
}
