// Cell scalars and scalar updates. A layout with one scalar per tet keeps the mesh's
// shared faces (rays walk through conTet) and integrates each cell at its own value; it
// must give the image of the same mesh with every tet on vertices of its own, all
// carrying the cell's value (no shared faces: every cell entered from the sorted entry
// list), which any point-scalar renderer draws exactly. updateScalars must give the
// image of a layout built on the new scalars, bit for bit.
//
// Tolerance (native against split cells) 1e-5 per RGBA value: the two paths find each
// cell's entry and exit distances on different paths (a traversal step against a
// boundary entry of a coincident face), so each distance differs by a few ulps of the
// eye distance, and each cell's opacity with it. Measured: 1.7e-6 on OpenMP, 2.8e-6 on
// an H100 (whose contracted multiply-adds round differently). A cell integrated at a
// wrong value or skipped changes pixels by 1e-2 or more in these scenes.
#include "render_test_util.h"

#include "vfray/error.h"
#include "vfray/generate.h"

#include <algorithm>

namespace
{
using vfray_test::maxDifference;
using vfray_test::renderLayout;

/// Per tet: the mean of its vertices' scalars, plus a checkerboard of tet parity so
/// neighbours differ (a blurred field would hide a cell integrated at a neighbour's value).
std::vector<float> cellValues(const vfray::HostMesh& m)
{
  std::vector<float> c(m.numTets());
  for (std::size_t t = 0; t < m.numTets(); ++t)
  {
    float s = 0.0f;
    for (int k = 0; k < 4; ++k)
      s += m.scalars[std::size_t(m.tets[4 * t + k])];
    c[t] = 0.25f * s + ((t & 1) ? 0.1f : -0.1f);
  }
  return c;
}

vfray::HostMesh withCellScalars(const vfray::HostMesh& m, std::vector<float> cells)
{
  vfray::HostMesh c;
  c.points = m.points;
  c.tets = m.tets;
  c.cellScalars = std::move(cells);
  return c;
}

struct CellScene
{
  vfray::HostMesh point, cell, split;
  vfray::TransferFunction tf;
};

CellScene cellScene()
{
  CellScene s;
  s.point = vfray::defaultSceneMesh(5);
  const std::vector<float> cells = cellValues(s.point);
  s.cell = withCellScalars(s.point, cells);
  s.split = vfray::splitCells(s.point, cells);
  const auto range = std::minmax_element(cells.begin(), cells.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 1.0f, 0.6f);
  return s;
}

constexpr double kTolerance = 1e-5;

TEST(CellScalars, LayoutKeepsSharedFaces)
{
  const CellScene s = cellScene();
  const vfray::Layout point = vfray::buildLayout(vfray::arraysOf(s.point));
  const vfray::Layout cell = vfray::buildLayout(vfray::arraysOf(s.cell));
  EXPECT_TRUE(cell.stats.cellScalars);
  EXPECT_FALSE(point.stats.cellScalars);
  EXPECT_EQ(cell.stats.numBoundaryFaces, point.stats.numBoundaryFaces);
  EXPECT_EQ(cell.conTet, point.conTet);
  EXPECT_EQ(cell.cellScalars, s.cell.cellScalars);
  EXPECT_EQ(cell.bytes(), point.bytes() + 4 * point.stats.numTets);
  const auto range = std::minmax_element(s.cell.cellScalars.begin(), s.cell.cellScalars.end());
  EXPECT_EQ(cell.stats.scalarMin, *range.first);
  EXPECT_EQ(cell.stats.scalarMax, *range.second);
}

TEST(CellScalars, SameImageAsSplitCells)
{
  const CellScene s = cellScene();
  const vfray::Layout cell = vfray::buildLayout(vfray::arraysOf(s.cell));
  const vfray::Layout split = vfray::buildLayout(vfray::arraysOf(s.split));
  const vfray::TFTable tf(s.tf);
  // From outside (walls and hole), and from inside a cell (the eye's own tet first).
  for (const auto& [azimuth, elevation] : { std::pair{ 75.0, 15.0 }, std::pair{ 20.0, -35.0 } })
  {
    const vfray::Camera cam = vfray::Camera::fromDesc(vfray::orbitCamera(s.point, azimuth, elevation, 30.0, 64, 64));
    const vfray::Image a = renderLayout(cell, tf, cam), b = renderLayout(split, tf, cam);
    EXPECT_LE(maxDifference(a, b), kTolerance) << "azimuth " << azimuth;
    float alpha = 0.0f;
    for (const auto& p : a.rgba)
      alpha = std::max(alpha, p.w);
    EXPECT_GT(alpha, 0.2f); // the scene is not empty
  }
  vfray::CameraDesc inside = vfray::orbitCamera(s.point, 75.0, 15.0, 30.0, 48, 48);
  const vfray::Camera cam0 = vfray::Camera::fromDesc(inside);
  // Move the eye into the first cell: its centroid.
  glm::dvec3 c(0.0);
  for (int k = 0; k < 4; ++k)
  {
    const std::size_t v = std::size_t(s.point.tets[std::size_t(k)]);
    c += glm::dvec3(s.point.points[3 * v], s.point.points[3 * v + 1], s.point.points[3 * v + 2]) * 0.25;
  }
  inside.focalPoint += c - inside.position;
  inside.position = c;
  (void)cam0;
  const vfray::Camera cam = vfray::Camera::fromDesc(inside);
  float eyeScalar = 0.0f;
  ASSERT_EQ(vfray::locatePoint(cell, cam.eye, eyeScalar), 0u);
  EXPECT_EQ(eyeScalar, s.cell.cellScalars[0]);
  EXPECT_LE(maxDifference(renderLayout(cell, tf, cam), renderLayout(split, tf, cam)), kTolerance);
}

/// updateScalars against a layout built on the new values: identical images and stats,
/// geometry identity kept, scalar identity renewed.
void expectUpdateMatchesBuild(const vfray::HostMesh& first, const vfray::HostMesh& second,
  const std::vector<float>& values, const vfray::TransferFunction& tfDesc)
{
  vfray::Layout updated = vfray::buildLayout(vfray::arraysOf(first));
  const vfray::Layout built = vfray::buildLayout(vfray::arraysOf(second));
  const uint64_t id = updated.id.value(), scalars = updated.scalarsId.value();
  vfray::updateScalars(updated, values.data(), values.size());
  EXPECT_EQ(updated.id.value(), id);
  EXPECT_NE(updated.scalarsId.value(), scalars);
  EXPECT_EQ(updated.stats.scalarMin, built.stats.scalarMin);
  EXPECT_EQ(updated.stats.scalarMax, built.stats.scalarMax);
  const vfray::TFTable tf(tfDesc);
  const vfray::Camera cam = vfray::Camera::fromDesc(vfray::orbitCamera(second, 75.0, 15.0, 30.0, 48, 48));
  const vfray::Image a = renderLayout(updated, tf, cam), b = renderLayout(built, tf, cam);
  EXPECT_EQ(vfray_test::flat(a), vfray_test::flat(b));
}

TEST(ScalarUpdate, PointScalarsAsIfBuilt)
{
  const CellScene s = cellScene();
  vfray::HostMesh other = s.point;
  for (std::size_t i = 0; i < other.scalars.size(); ++i)
    other.scalars[i] = 1.0f - 0.5f * other.scalars[i] + 0.01f * float(i % 7);
  expectUpdateMatchesBuild(s.point, other, other.scalars, s.tf);
}

TEST(ScalarUpdate, CellScalarsAsIfBuilt)
{
  const CellScene s = cellScene();
  std::vector<float> values = s.cell.cellScalars;
  std::reverse(values.begin(), values.end());
  expectUpdateMatchesBuild(s.cell, withCellScalars(s.point, values), values, s.tf);
}

TEST(ScalarUpdate, BadValuesLeaveTheLayoutUnchanged)
{
  const CellScene s = cellScene();
  vfray::Layout L = vfray::buildLayout(vfray::arraysOf(s.point));
  const uint64_t scalars = L.scalarsId.value();
  const std::vector<glm::vec4> verts = L.vertList;
  std::vector<float> values(s.point.numPoints(), 0.5f);
  auto expectError = [&](const std::vector<float>& v, const char* needle) {
    try
    {
      vfray::updateScalars(L, v.data(), v.size());
      ADD_FAILURE() << "no error; expected '" << needle << "'";
    }
    catch (const vfray::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(L.scalarsId.value(), scalars);
    EXPECT_TRUE(L.vertList == verts);
  };
  expectError(std::vector<float>(s.point.numTets(), 0.5f), "points (point scalars)");
  values[17] = std::nanf("");
  expectError(values, "point 17 is NaN");
  vfray::Layout C = vfray::buildLayout(vfray::arraysOf(s.cell));
  EXPECT_THROW(vfray::updateScalars(C, values.data(), values.size()), vfray::Error);
}

TEST(CellScalars, NeitherOrBothIsAnError)
{
  const CellScene s = cellScene();
  vfray::HostMesh both = s.cell;
  both.scalars = s.point.scalars;
  vfray::HostMesh neither = s.cell;
  neither.cellScalars.clear();
  for (const auto& [m, needle] :
    { std::pair{ &both, "both point and cell" }, std::pair{ &neither, "missing scalars" } })
  {
    try
    {
      vfray::buildLayout(vfray::arraysOf(*m));
      ADD_FAILURE() << "no error for " << needle;
    }
    catch (const vfray::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  vfray::HostMesh nan = s.cell;
  nan.cellScalars[3] = INFINITY;
  EXPECT_THROW(vfray::buildLayout(vfray::arraysOf(nan)), vfray::Error);
}

} // namespace
