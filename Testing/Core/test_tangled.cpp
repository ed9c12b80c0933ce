// Tangled meshes (cuda/README.md, stiff case 13): a structured grid folded in its middle
// and pushed through its top face (vfray::foldedCube), so that cells overlap their
// neighbours, some tets are inverted and a part of the mesh pokes out of its boundary.
// The layout cuts the connectivity at every folded face; the image is the reference
// renderer's, which uses no connectivity.
#include "render_test_util.h"

#include "vfray/layout.h"

#include <cstdio>

namespace
{

vfray::HostMesh foldedMesh(int n, vfray::HexSplit split)
{
  return vfray::structuredTets(n, n, n, split, vfray::foldedCube,
    [](const glm::dvec3& p) { return std::sin(5.0 * p.x) * std::cos(3.0 * p.y) + 0.8 * p.z; });
}

vfray::Scene foldedScene(vfray::HexSplit split, double azimuth, double elevation)
{
  vfray::Scene s;
  s.mesh = foldedMesh(12, split);
  const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.4f);
  s.camera = vfray::orbitCamera(s.mesh, azimuth, elevation, 30.0, 128, 128);
  return s;
}

/// Tets whose signed volume is negative in the mesh's own point order, against the same
/// grid unfolded: those the fold inverted.
std::size_t invertedByFold(int n, vfray::HexSplit split)
{
  const vfray::HostMesh straight =
    vfray::structuredTets(n, n, n, split, vfray::unitCube, [](const glm::dvec3&) { return 0.0; });
  auto sign = [](const vfray::HostMesh& m, std::size_t t) {
    glm::dvec3 v[4];
    for (int k = 0; k < 4; ++k)
    {
      const std::size_t p = std::size_t(m.tets[4 * t + k]);
      v[k] = glm::dvec3(m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]);
    }
    return glm::dot(v[1] - v[0], glm::cross(v[2] - v[0], v[3] - v[0])) > 0.0;
  };
  const vfray::HostMesh folded = foldedMesh(n, split);
  std::size_t count = 0;
  for (std::size_t t = 0; t < folded.numTets(); ++t)
    count += sign(folded, t) != sign(straight, t) ? 1 : 0;
  return count;
}

} // namespace

TEST(Tangled, FoldedFacesAreCut)
{
  for (vfray::HexSplit split : { vfray::HexSplit::Six, vfray::HexSplit::Five })
  {
    const vfray::HostMesh folded = foldedMesh(12, split);
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(folded));
    const vfray::Layout straight = vfray::buildLayout(vfray::arraysOf(
      vfray::structuredTets(12, 12, 12, split, vfray::unitCube, [](const glm::dvec3& p) { return p.x; })));
    EXPECT_GT(invertedByFold(12, split), 100u) << "the test mesh should be tangled";
    EXPECT_GT(L.stats.numFoldedFaces, 100u);
    EXPECT_EQ(straight.stats.numFoldedFaces, 0u);
    // The same triangles; each folded face becomes two boundary faces.
    EXPECT_EQ(L.stats.numFaces, straight.stats.numFaces);
    EXPECT_EQ(L.stats.numBoundaryFaces, straight.stats.numBoundaryFaces + 2 * L.stats.numFoldedFaces);
    std::size_t open = 0;
    for (const glm::uvec4& nb : L.conTet)
      for (int f = 0; f < 4; ++f)
        open += nb[f] == vfray::kNoTet ? 1 : 0;
    EXPECT_EQ(open, L.stats.numBoundaryFaces) << "every cut face is open on both sides";
  }
  // Neither a non-convex mesh nor an untangled one with inverted point order folds.
  vfray::HostMesh shell = vfray::defaultSceneMesh(4);
  EXPECT_EQ(vfray::buildLayout(vfray::arraysOf(shell)).stats.numFoldedFaces, 0u);
  for (std::size_t t = 0; t < shell.numTets(); ++t)
    std::swap(shell.tets[4 * t + 2], shell.tets[4 * t + 3]);
  EXPECT_EQ(vfray::buildLayout(vfray::arraysOf(shell)).stats.numFoldedFaces, 0u);
}

TEST(Tangled, TwoTetsOnOneSideOfTheirFace)
{
  // Tets (0, 1, 2, 3) and (0, 1, 2, 4) share the face (0, 1, 2), with points 3 and 4
  // both above it: the smallest fold.
  vfray::HostMesh m;
  m.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2f, 0.2f, 1, 0.3f, 0.3f, 0.5f };
  m.scalars = { 0, 1, 2, 3, 4 };
  m.tets = { 0, 1, 2, 3, 0, 1, 2, 4 };
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(m));
  EXPECT_EQ(L.stats.numFoldedFaces, 1u);
  EXPECT_EQ(L.stats.numBoundaryFaces, 8u);
  for (const glm::uvec4& nb : L.conTet)
    EXPECT_EQ(nb, glm::uvec4(vfray::kNoTet));
}

TEST(Tangled, FoldedGridAgainstReference)
{
  // Views across the Z fold, along it, from above onto the part pushed through the top
  // face, from below and obliquely. Before the cut, rays were lost there (up to 582
  // pixels of 128^2 left empty, RMSE 0.08, max 0.8).
  for (vfray::HexSplit split : { vfray::HexSplit::Six, vfray::HexSplit::Five })
    for (const auto& view : { std::pair{ 0.0, 0.0 }, std::pair{ 90.0, 0.0 }, std::pair{ 35.0, 25.0 },
           std::pair{ 0.0, 80.0 }, std::pair{ 20.0, -70.0 } })
    {
      const vfray::Scene s = foldedScene(split, view.first, view.second);
      vfray::RenderStats stats;
      vfray_test::renderLibrary(s, {}, &stats);
      EXPECT_EQ(stats.truncatedRays, 0u);
      const vfref::ImageError e = vfray_test::compareWithReference(s); // no pixel lost
      std::printf(
        "split %d view (%g, %g): RMSE %.3g max %.3g\n", int(split), view.first, view.second, e.rmseRGBA, e.maxRGBA);
      // Where layers overlap (up to nine cells hold a point here, each layer's scalar
      // its own: the grid's x before the fold), both draw each point once with the
      // largest scalar of the cells holding it: what is left is float rounding.
      // Measured on OpenMP, both schedules: RMSE up to 1.3e-7, max 1.8e-5 (1.3e-4 and
      // 6e-3 when the reference took the cell whose segment begins first).
      EXPECT_LT(e.rmseRGBA, 2e-5);
      EXPECT_LT(e.maxRGBA, 2e-3);
    }
}

namespace
{

/// The scene's image from z = 5 and z = -5 against the reference, with no pixel lost.
void expectSeenFromBothSides(vfray::Scene s, const glm::dvec3& centre, const char* what)
{
  s.tf = vfray::rainbowTF(-1.0f, 2.5f, 0.8f, 0.4f);
  s.camera.focalPoint = centre;
  s.camera.width = s.camera.height = 32;
  for (const double z : { 5.0, -5.0 })
  {
    s.camera.position = centre + glm::dvec3(0.0, 0.0, z);
    const vfref::ImageError e = vfray_test::compareWithReference(s);
    std::printf("%s, seen from z = %g: RMSE %.3g max %.3g\n", what, z, e.rmseRGBA, e.maxRGBA);
    EXPECT_LT(e.rmseRGBA, 1e-4);
    EXPECT_LT(e.maxRGBA, 5e-3);
  }
}

} // namespace

// A flat tet on the quad (0, 1, 2, 3), a tet above its triangle (0, 1, 2) and one below
// its triangle (0, 2, 3), given inverted, as the layers of a crushed tube cut at a plane
// leave them: both proper neighbours lie across faces that face the same way, so no lift
// of the flat tet keeps both on the far side of their face. Connected to the one folded
// over the flat tet, that tet's face was no boundary face, and the rays that enter the
// layer there were lost (the triangle (0, 2, 3) seen from above left empty: RMSE 0.035,
// max 0.37).
TEST(Tangled, ProperNeighboursOnBothSidesOfAFlatTet)
{
  for (const bool swapped : { false, true })
  {
    vfray::Scene s;
    s.mesh.points = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.7f, 0.3f, 1, 0.3f, 0.7f, -1 };
    for (std::size_t p = 0; p < 6; ++p)
      s.mesh.scalars.push_back(s.mesh.points[3 * p] + s.mesh.points[3 * p + 2]);
    // The tet below inverted; the flat tet in either order: its own tells nothing.
    s.mesh.tets = { 0, 1, 2, 4, 0, 2, 3, 5, swapped ? 2 : 0, 1, swapped ? 0 : 2, 3 };
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(s.mesh));
    EXPECT_EQ(L.stats.numZeroVolume, 1u);
    EXPECT_EQ(L.stats.numReoriented, 1u);
    EXPECT_EQ(L.stats.numFoldedFaces, 1u);
    EXPECT_EQ(L.stats.numBoundaryFaces, 10u);
    expectSeenFromBothSides(s, { 0.5, 0.5, 0.0 }, swapped ? "flat tet swapped" : "flat tet as given");
  }
}

// The same through two flat tets: the quad's (0, 1, 2, 3) and, on its face (1, 2, 3),
// the triangle (1, 3, 6) with 2 inside it, a tet above (0, 1, 2) on the first and an
// inverted one below (2, 3, 6) on the second. Each flat tet is lifted away from its
// own, which leaves their shared face wound alike in both: connected, it held the only
// face by which rays from below enter the tet above there (RMSE 0.042, max 0.71).
TEST(Tangled, FlatTetsFoldedOverEachOther)
{
  vfray::Scene s;
  s.mesh.points = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.7f, 0.3f, 1, 0.85f, 1.15f, -1, 1.5f, 1.5f, 0 };
  for (std::size_t p = 0; p < 7; ++p)
    s.mesh.scalars.push_back(s.mesh.points[3 * p] + s.mesh.points[3 * p + 2]);
  s.mesh.tets = { 0, 1, 2, 4, 0, 1, 2, 3, 1, 2, 3, 6, 2, 6, 3, 5 };
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(s.mesh));
  EXPECT_EQ(L.stats.numZeroVolume, 2u);
  EXPECT_EQ(L.stats.numReoriented, 1u);
  EXPECT_EQ(L.stats.numFoldedFaces, 1u);
  EXPECT_EQ(L.conTet[1][vfray::faceWithout(L.tetList[1], 0)], vfray::kNoTet);
  expectSeenFromBothSides(s, { 0.75, 0.75, 0.0 }, "two flat tets");
}

// Two tets that share no point and overlap, their scalars running opposite ways along
// the view (one rising from 0 to 2 with z, the other falling), so that along each ray
// through both the larger switches from one to the other where they cross. Each point
// takes the larger, whichever tet the ray enters first and whichever comes first in the
// mesh: the image is the reference's from both sides and in both orders, and differs
// from either tet's alone.
TEST(Tangled, OverlappingTetsTakeTheLargerScalar)
{
  const std::vector<float> a = { -1, -1, -1, 2, -1, -1, -1, 2, -1, -0.4f, -0.4f, 1.2f };
  const std::vector<float> b = { -1.1f, -1.1f, 1.1f, 1.9f, -1.1f, 1.1f, -1.1f, 1.9f, 1.1f, -0.3f, -0.3f, -1.3f };
  auto scene = [&](bool aFirst, bool withA, bool withB) {
    vfray::Scene s;
    auto add = [&](const std::vector<float>& p, bool rising) {
      const int64_t base = int64_t(s.mesh.points.size() / 3);
      for (std::size_t k = 0; k < 4; ++k)
      {
        s.mesh.points.insert(
          s.mesh.points.end(), p.begin() + std::ptrdiff_t(3 * k), p.begin() + std::ptrdiff_t(3 * k + 3));
        s.mesh.scalars.push_back(rising ? 1.0f + p[3 * k + 2] : 1.0f - p[3 * k + 2]);
        s.mesh.tets.push_back(base + int64_t(k));
      }
    };
    if (aFirst && withA)
      add(a, true);
    if (withB)
      add(b, false);
    if (!aFirst && withA)
      add(a, true);
    s.tf = vfray::rainbowTF(0.0f, 2.0f, 0.9f, 0.5f);
    s.camera.width = s.camera.height = 48;
    s.camera.focalPoint = glm::dvec3(-0.3, -0.3, 0.0);
    return s;
  };
  for (const double z : { 6.0, -6.0 })
  {
    std::vector<float> both[2];
    for (const bool aFirst : { true, false })
    {
      vfray::Scene s = scene(aFirst, true, true);
      s.camera.position = s.camera.focalPoint + glm::dvec3(0.4, 0.3, z);
      const vfref::ImageError e = vfray_test::compareWithReference(s);
      std::printf(
        "seen from z = %g, %s first: RMSE %.3g max %.3g\n", z, aFirst ? "rising" : "falling", e.rmseRGBA, e.maxRGBA);
      EXPECT_LT(e.rmseRGBA, 1e-5);
      EXPECT_LT(e.maxRGBA, 1e-4);
      both[aFirst ? 0 : 1] = vfray_test::flat(vfray_test::renderLibrary(s, {}));
    }
    EXPECT_EQ(both[0], both[1]) << "the order of the tets in the mesh changed the image";
    for (const bool onlyA : { true, false })
    {
      vfray::Scene s = scene(true, onlyA, !onlyA);
      s.camera.position = s.camera.focalPoint + glm::dvec3(0.4, 0.3, z);
      const std::vector<float> alone = vfray_test::flat(vfray_test::renderLibrary(s, {}));
      double d = 0.0;
      for (std::size_t k = 0; k < alone.size(); ++k)
        d = std::max(d, double(std::fabs(alone[k] - both[0][k])));
      EXPECT_GT(d, 0.05) << "one tet alone draws what both draw: the test shows nothing";
    }
  }
}
