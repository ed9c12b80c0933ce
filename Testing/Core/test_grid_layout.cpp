// gridLayout (grid_layout.h): a structured grid's layout made from its cell indices has
// buildLayout's arrays for the same grid, bit for bit, and draws its image; its records
// hold past 2^31 tets, checked on synthetic ids; a grid it cannot make is refused at once.
#include "render_test_util.h"
#include "vfray/grid_layout.h"
#include "vfray/renderer.h"
#include "vfray/scene.h"
#include "vfray/transfer_function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <tuple>

namespace
{

double field(const glm::dvec3& p)
{
  return std::sin(3.0 * p.x + 0.5) * std::cos(2.0 * p.y) + 0.7 * p.z;
}

/// The unit cube mirrored in x: the tets that kept their orientation in the cube flip.
glm::dvec3 mirrored(const glm::dvec3& p)
{
  return { -p.x, p.y, 2.0 * p.z };
}

struct Case
{
  const char* name;
  vfray::GridCells cells;
  vfray::GridMap map;
};

std::vector<Case> cases()
{
  return { { "cube", { 5, 4, 3 }, vfray::unitCube }, { "shell", { 4, 16, 4 }, vfray::cShell },
    { "mirrored", { 3, 5, 4 }, mirrored },
    // 5,600 cells a layer: neighbours 33,600 tets apart, past 16 bits, so wide records.
    { "wide", { 80, 70, 2 }, vfray::unitCube } };
}

/// A case's mesh, its layout through buildLayout and its grid layout.
struct Both
{
  vfray::HostMesh mesh;
  vfray::Layout built, grid;

  explicit Both(const Case& c)
    : mesh(vfray::structuredTets(c.cells.nx, c.cells.ny, c.cells.nz, vfray::HexSplit::Six, c.map, field))
    , built(vfray::buildLayout(vfray::arraysOf(mesh)))
    , grid(vfray::gridLayout(c.cells, c.map, field))
  {
  }
};

bool sameFace(const vfray::BoundaryFace& a, const vfray::BoundaryFace& b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool before(const vfray::BoundaryFace& a, const vfray::BoundaryFace& b)
{
  return std::tie(a.tet, a.v[0], a.v[1], a.v[2]) < std::tie(b.tet, b.v[0], b.v[1], b.v[2]);
}

TEST(GridLayout, BuildLayoutsArraysBitForBit)
{
  for (const Case& c : cases())
  {
    SCOPED_TRACE(c.name);
    const Both both(c);
    const vfray::Layout &built = both.built, &grid = both.grid;

    EXPECT_TRUE(grid.tetList.empty() && grid.conTet.empty() && grid.extFaces.empty());
    ASSERT_EQ(grid.vertList.size(), built.vertList.size());
    EXPECT_EQ(0, std::memcmp(grid.vertList.data(), built.vertList.data(), built.vertList.size() * sizeof(glm::vec4)));
    EXPECT_EQ(grid.compact.narrow, built.compact.narrow);
    EXPECT_EQ(grid.compact.narrow, vfray::gridRecordsNarrow(c.cells));
    ASSERT_EQ(grid.compact.words.size(), built.compact.words.size());
    EXPECT_EQ(0,
      std::memcmp(
        grid.compact.words.data(), built.compact.words.data(), built.compact.words.size() * sizeof(uint32_t)));
    EXPECT_TRUE(grid.compact.escapeSlots.empty() && built.compact.escapeSlots.empty());
    // The same faces, wound the same way; gridLayout lists them in tet order.
    std::vector<vfray::BoundaryFace> a = grid.compact.boundary, b = built.compact.boundary;
    EXPECT_TRUE(std::is_sorted(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.tet < y.tet; }));
    std::sort(a.begin(), a.end(), before);
    std::sort(b.begin(), b.end(), before);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), sameFace));

    const vfray::LayoutStats &g = grid.stats, &s = built.stats;
    EXPECT_EQ(g.numPoints, s.numPoints);
    EXPECT_EQ(g.numTets, s.numTets);
    EXPECT_EQ(g.numFaces, s.numFaces);
    EXPECT_EQ(g.numBoundaryFaces, s.numBoundaryFaces);
    EXPECT_EQ(g.numReoriented, s.numReoriented);
    EXPECT_EQ(g.numZeroVolume, 0u);
    EXPECT_EQ(s.numZeroVolume, 0u);
    EXPECT_EQ(g.scalarMin, s.scalarMin);
    EXPECT_EQ(g.scalarMax, s.scalarMax);
    EXPECT_EQ(g.boundsMin, s.boundsMin);
    EXPECT_EQ(g.boundsMax, s.boundsMax);
    EXPECT_EQ(grid.frame.scale, built.frame.scale);
    EXPECT_EQ(grid.frame.boundsMin, built.frame.boundsMin);
    EXPECT_EQ(grid.frame.boundsMax, built.frame.boundsMax);
    EXPECT_EQ(grid.bytes(), built.bytes());
    EXPECT_GT(g.numReoriented, 0u); // the split's tets alternate in sign
  }
}

TEST(GridLayout, DrawsBuildLayoutsImage)
{
  for (const Case& c : cases())
  {
    SCOPED_TRACE(c.name);
    const Both both(c);
    const vfray::Layout &built = both.built, &grid = both.grid;
    const vfray::TFTable tf(vfray::rainbowTF(built.stats.scalarMin, built.stats.scalarMax, 0.8f, 0.3f));
    for (bool parallel : { false, true })
    {
      vfray::CameraDesc cam = vfray::orbitCamera(both.mesh, 30.0, 20.0, 30.0, 64, 64);
      cam.parallel = parallel;
      cam.parallelScale = 0.8;
      const vfray::Image a = vfray_test::renderLayout(grid, tf, cam), b = vfray_test::renderLayout(built, tf, cam);
      ASSERT_EQ(a.rgba.size(), b.rgba.size());
      // The boundary faces' order differs, and with it the order of tied entries: the
      // images agree to float rounding, and most pixels are not blank.
      EXPECT_LE(vfray_test::maxDifference(a, b), 1e-6);
      const auto lit = std::count_if(b.rgba.begin(), b.rgba.end(), [](const glm::vec4& p) { return p.w > 0.01f; });
      EXPECT_GT(lit, std::ptrdiff_t(b.rgba.size() / 8));
    }
  }
}

// Past 2^31 tets, on ids alone: every neighbour a record names shares exactly the face
// its slot says, and names the tet back, at the grid's start, around 2^31 and 2^32 and
// at its last tet. 4.22e9 tets: nothing of the grid is allocated.
TEST(GridLayout, RecordsHoldPast2To31Tets)
{
  const vfray::GridCells g{ 800, 800, 1100 };
  ASSERT_NO_THROW(vfray::checkGridCells(g));
  ASSERT_FALSE(vfray::gridRecordsNarrow(g)); // a layer of 3.84M tets: 24-bit fields
  ASSERT_GT(g.numTets(), uint64_t(1) << 31);
  const uint64_t n = g.numTets();
  std::vector<uint64_t> probes;
  for (uint64_t centre : { uint64_t(0), uint64_t(1) << 31, (uint64_t(1) << 32) - 6 * 800 * 801, n - 1 })
    for (uint64_t d = 0; d < 40; ++d)
      if (centre + d < n && centre + d >= 20)
        probes.push_back(centre + d - 20);
  std::size_t interior = 0, boundary = 0;
  for (const uint64_t t : probes)
  {
    const glm::ivec4 ids = vfray::gridTetIds(g, t);
    const glm::uvec4 rec = vfray::gridTetRecord(g, t);
    ASSERT_EQ(int(rec.x), ids.x ^ ids.y ^ ids.z ^ ids.w) << t;
    const int tv[4] = { ids.x, ids.y, ids.z, ids.w };
    ASSERT_TRUE(std::is_sorted(tv, tv + 4));
    for (int slot = 0; slot < 4; ++slot)
    {
      const uint64_t nb = vfray::neighbourOf(rec, t, slot, {}, false);
      if (nb == vfray::kNoNeighbour)
      {
        ++boundary;
        continue;
      }
      ++interior;
      ASSERT_LT(nb, n);
      const glm::ivec4 nids = vfray::gridTetIds(g, nb);
      const int nv[4] = { nids.x, nids.y, nids.z, nids.w };
      int shared = 0, back = -1;
      for (int k = 0; k < 4; ++k)
        if (k != slot && std::find(nv, nv + 4, tv[k]) != nv + 4)
          ++shared;
      for (int k = 0; k < 4; ++k)
        if (std::find(tv, tv + 4, nv[k]) == tv + 4)
          back = k; // the neighbour's vertex off the shared face: its slot names t
      ASSERT_EQ(shared, 3) << "tet " << t << " slot " << slot;
      ASSERT_GE(back, 0);
      ASSERT_EQ(vfray::neighbourOf(vfray::gridTetRecord(g, nb), nb, back, {}, false), t)
        << "tet " << t << " slot " << slot;
      // What traversal decodes: the fourth vertex from the XOR and three face ids.
      int face[3], f = 0;
      for (int k = 0; k < 4; ++k)
        if (k != back)
          face[f++] = nv[k];
      ASSERT_EQ(vfray::xorOfIds(vfray::gridTetRecord(g, nb)) ^ face[0] ^ face[1] ^ face[2], nv[back]);
    }
  }
  EXPECT_GT(interior, 3 * probes.size());
  EXPECT_GT(boundary, 0u);
}

TEST(GridLayout, RefusesWhatItCannotMake)
{
  auto message = [](const vfray::GridCells& g, const vfray::GridMap& map) {
    try
    {
      vfray::gridLayout(g, map, field);
    }
    catch (const vfray::Error& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Refused before anything is made: these would take terabytes.
  EXPECT_NE(message({ 0, 4, 4 }, vfray::unitCube).find("at least one cell"), std::string::npos);
  EXPECT_NE(message({ 900, 900, 900 }, vfray::unitCube).find("2^32 - 1: tet indices are 32-bit"), std::string::npos);
  // Products that would wrap 64 bits.
  EXPECT_NE(message({ 2000000000, 2000000000, 2000000000 }, vfray::unitCube).find("2^32 - 1: tet indices are 32-bit"),
    std::string::npos);
  EXPECT_NE(message({ 1200, 1200, 10 }, vfray::unitCube).find("fewer cells along x or y"), std::string::npos);
  EXPECT_NE(message({ 4, 4, 4 }, vfray::foldedCube).find("folds the grid"), std::string::npos);
  EXPECT_NE(message({ 4, 4, 4 }, [](const glm::dvec3& p) { return glm::dvec3(p.x, p.y, 0.0); }).find("zero volume"),
    std::string::npos);
  EXPECT_NE(message({ 4, 4, 4 }, [](const glm::dvec3& p) { return glm::dvec3(p.x, p.y / (p.z - 0.5), p.z); })
              .find("NaN or infinite"),
    std::string::npos);
  // A map that throws: its error, out of the parallel loop.
  EXPECT_EQ(
    message({ 4, 4, 4 }, [](const glm::dvec3&) -> glm::dvec3 { throw vfray::Error("map failed"); }), "map failed");
}

TEST(GridLayout, EyeInsideIsRefused)
{
  const vfray::Layout grid = vfray::gridLayout({ 4, 4, 4 }, vfray::unitCube, field);
  const vfray::TFTable tf(vfray::rainbowTF(grid.stats.scalarMin, grid.stats.scalarMax, 0.8f, 0.3f));
  vfray::CameraDesc cam;
  cam.width = cam.height = 16;
  cam.position = { 0.5, 0.5, 0.5 };
  cam.focalPoint = { 0.5, 0.5, 2.0 };
  vfray::Image img;
  try
  {
    vfray::Renderer(vfray::Backend::OpenMP).render(grid, tf, cam, {}, img);
    FAIL() << "no error";
  }
  catch (const vfray::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("place the eye outside"), std::string::npos) << e.what();
  }
}

} // namespace
