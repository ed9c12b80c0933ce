// vtkVFRayMapper on cell types other than linear 3D cells: cells that are not 3D
// (faces, lines, vertices) are left out with one warning giving their count, and the 3D
// cells draw bit for bit as they do alone, with cell scalars still those of their input
// cells; quadratic tetrahedra and hexahedra are split into linear tets on their own
// points, so a quadratic mesh whose mid-edge values are linear draws as the linear mesh
// (against the reference renderer of the linear mesh, and the mapper's image of it);
// hexahedra written as polyhedra draw as the hexahedra. On the backend under test
// (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkHigherOrderHexahedron.h>
#include <vtkHigherOrderTetra.h>
#include <vtkHigherOrderWedge.h>
#include <vtkIdList.h>
#include <vtkTessellatorFilter.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

using namespace mapper_test;

namespace
{

vfray::TransferFunction tfOf(vtkDataArray* s)
{
  double r[2];
  s->GetRange(r);
  return vfray::rainbowTF(float(r[0]), float(r[1]), 0.8f, 3.0f);
}

/// A per-cell array "c" of `numCells` values that vary from cell to cell.
vtkSmartPointer<vtkDoubleArray> cellArray(vtkIdType numCells)
{
  auto c = vtkSmartPointer<vtkDoubleArray>::New();
  c->SetName("c");
  for (vtkIdType i = 0; i < numCells; ++i)
    c->InsertNextValue(double((i * 37) % 101));
  return c;
}

/// The cells of `tets` (same points and point scalars), with a triangle first, then after
/// every 7th tet a line or a triangle, and a vertex last; `flat` receives how many
/// non-3D cells. The cell array "c" holds, for each of the cells, the value `tetValues` gives it,
/// and for the other cells a value far from all of those.
vtkSmartPointer<vtkUnstructuredGrid> withFlatCells(vtkUnstructuredGrid* tets, vtkDataArray* tetValues, int& flat)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(tets->GetPoints());
  g->GetPointData()->ShallowCopy(tets->GetPointData());
  vtkNew<vtkDoubleArray> c;
  c->SetName("c");
  flat = 0;
  auto addFlat = [&](int type, std::vector<vtkIdType> ids) {
    g->InsertNextCell(type, vtkIdType(ids.size()), ids.data());
    c->InsertNextValue(1000.0);
    ++flat;
  };
  addFlat(VTK_TRIANGLE, { 0, 1, 2 });
  vtkNew<vtkIdList> ids;
  for (vtkIdType t = 0; t < tets->GetNumberOfCells(); ++t)
  {
    tets->GetCellPoints(t, ids);
    g->InsertNextCell(tets->GetCellType(t), ids);
    c->InsertNextValue(tetValues->GetComponent(t, 0));
    if (t % 7 == 0)
    {
      if (t % 2)
        addFlat(VTK_LINE, { ids->GetId(0), ids->GetId(1) });
      else
        addFlat(VTK_TRIANGLE, { ids->GetId(0), ids->GetId(1), ids->GetId(2) });
    }
  }
  addFlat(VTK_VERTEX, { 3 });
  g->GetCellData()->AddArray(c);
  return g;
}

/// The tets of `tets` as quadratic tets: a mid-edge point per edge (shared by the tets of
/// the edge) with the point scalar linearly interpolated; cell data copied.
vtkSmartPointer<vtkUnstructuredGrid> quadratic(vtkUnstructuredGrid* tets)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->DeepCopy(tets->GetPoints());
  vtkDataArray* s = tets->GetPointData()->GetScalars();
  vtkNew<vtkDoubleArray> qs;
  qs->SetName(s->GetName());
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    qs->InsertNextValue(s->GetComponent(i, 0));
  std::map<std::pair<vtkIdType, vtkIdType>, vtkIdType> mid;
  auto midOf = [&](vtkIdType a, vtkIdType b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = mid.find(key);
    if (it != mid.end())
      return it->second;
    double x[3], y[3];
    pts->GetPoint(a, x);
    pts->GetPoint(b, y);
    const vtkIdType id = pts->InsertNextPoint(0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1]), 0.5 * (x[2] + y[2]));
    qs->InsertNextValue(0.5 * (qs->GetValue(a) + qs->GetValue(b)));
    mid[key] = id;
    return id;
  };
  g->SetPoints(pts);
  vtkNew<vtkIdList> ids;
  // VTK_QUADRATIC_TETRA: the corners, then the edges (0,1), (1,2), (2,0), (0,3), (1,3), (2,3).
  const int edges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  for (vtkIdType t = 0; t < tets->GetNumberOfCells(); ++t)
  {
    tets->GetCellPoints(t, ids);
    vtkIdType q[10];
    for (int k = 0; k < 4; ++k)
      q[k] = ids->GetId(k);
    for (int e = 0; e < 6; ++e)
      q[4 + e] = midOf(q[edges[e][0]], q[edges[e][1]]);
    g->InsertNextCell(VTK_QUADRATIC_TETRA, 10, q);
  }
  g->GetPointData()->SetScalars(qs);
  g->GetCellData()->ShallowCopy(tets->GetCellData());
  return g;
}

struct Drawn
{
  std::vector<float> image;
  std::vector<std::string> warnings;
  std::vector<std::string> errors;
  vfray::CameraDesc camera;
};

/// Renders `grid` (its point scalars, or the cell array "c") with `tf`, 64 x 64.
Drawn draw(vtkUnstructuredGrid* grid, const vfray::TransferFunction& tf, bool cells)
{
  auto property = propertyOf(tf);
  Stage st(grid, property, 64, 64);
  if (cells)
  {
    st.mapper->SetScalarModeToUseCellFieldData();
    st.mapper->SelectScalarArray("c");
  }
  st.orbit(30, 20);
  EventLog errors(st.mapper);
  EventLog warnings(st.mapper, vtkCommand::WarningEvent);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  Drawn d;
  d.image = lastImage(st.mapper);
  d.warnings = warnings.messages;
  d.errors = errors.messages;
  d.camera = cameraOf(st.renderer, st.mapper->GetLastImageSize()[0], st.mapper->GetLastImageSize()[1]);
  return d;
}

} // namespace

/// `tets` with and without the flat cells of withFlatCells draw bit for bit alike, for
/// point scalars and for the cell array "c", with one warning giving the count.
void expectFlatCellsLeftOut(vtkUnstructuredGrid* tets)
{
  auto c = cellArray(tets->GetNumberOfCells());
  tets->GetCellData()->AddArray(c);
  int flat = 0;
  auto mixed = withFlatCells(tets, c, flat);
  ASSERT_GT(flat, 10);
  const std::string count = "left out " + std::to_string(flat) + " cells that are not 3D (";
  for (bool cells : { false, true })
  {
    const vfray::TransferFunction tf = tfOf(cells ? static_cast<vtkDataArray*>(c) : tets->GetPointData()->GetScalars());
    const Drawn alone = draw(tets, tf, cells);
    const Drawn both = draw(mixed, tf, cells);
    EXPECT_TRUE(alone.errors.empty() && both.errors.empty());
    EXPECT_TRUE(alone.warnings.empty());
    ASSERT_EQ(both.warnings.size(), 1u);
    EXPECT_NE(both.warnings[0].find(count), std::string::npos) << both.warnings[0];
    EXPECT_NE(
      both.warnings[0].find("vtkTriangle, vtkLine, vtkVertex): a volume is drawn of its 3D cells"), std::string::npos)
      << both.warnings[0];
    EXPECT_GT(maxAlpha(alone.image), 0.2f);
    // Bit for bit: the same tets, and (for cell scalars) each the value of its own cell.
    EXPECT_TRUE(alone.image == both.image)
      << (cells ? "cell" : "point") << " scalars: max difference " << rgbError(alone.image, both.image).max;
  }
}

TEST(MapperCellTypes, FlatCellsAreLeftOutWithOneWarning)
{
  expectFlatCellsLeftOut(wavelet(4));
}

TEST(MapperCellTypes, FlatCellsAmongCellsThatAreSplit)
{
  // Through the tetrahedralization: each tet keeps the value of its own input cell.
  expectFlatCellsLeftOut(quadratic(wavelet(3)));
}

TEST(MapperCellTypes, QuadraticTetsWithLinearMidEdgeValuesDrawAsTheLinearMesh)
{
  // The field of the quadratic mesh is the linear mesh's (mid-edge values interpolated
  // linearly), and each quadratic tet is split into eight tets on which it is linear:
  // the image differs from the linear mesh's only by the rounding of the finer split,
  // so it is held to the bound the mapper meets against the reference elsewhere.
  auto tets = wavelet(4);
  auto q = quadratic(tets);
  const vfray::TransferFunction tf = tfOf(tets->GetPointData()->GetScalars());
  const Drawn d = draw(q, tf, false);
  EXPECT_TRUE(d.errors.empty()) << d.errors.size();
  EXPECT_TRUE(d.warnings.empty());
  EXPECT_GT(maxAlpha(d.image), 0.2f);
  vfray::Scene scene;
  scene.mesh = hostMesh(tets);
  scene.tf = tf;
  scene.camera = d.camera;
  const Error e = rgbError(toFloat(vfref::render(scene).rgba), d.image);
  std::printf("quadratic tets vs reference of the linear mesh: RMSE(RGB) %.3g, max %.3g\n", e.rmse, e.max);
  EXPECT_LE(e.rmse, 2e-3);
  // Against the linear mesh through the mapper (the same backend): only the rounding of
  // the finer split differs, well under one 8-bit step (3.9e-3).
  const Drawn lin = draw(tets, tf, false);
  const Error el = rgbError(lin.image, d.image);
  std::printf("quadratic vs linear tets through the mapper: RMSE(RGB) %.3g, max %.3g\n", el.rmse, el.max);
  EXPECT_LE(el.rmse, 1e-4);
}

TEST(MapperCellTypes, QuadraticTetsWithCellScalars)
{
  // A cell scalar on quadratic tets goes to each of its eight tets: the image is that of
  // the linear tets holding the same cell values (a constant value integrates alike over
  // a segment and its pieces, so only rounding differs).
  auto tets = wavelet(4);
  auto c = cellArray(tets->GetNumberOfCells());
  tets->GetCellData()->AddArray(c);
  auto q = quadratic(tets);
  const vfray::TransferFunction tf = tfOf(c);
  const Drawn dq = draw(q, tf, true);
  const Drawn dl = draw(tets, tf, true);
  EXPECT_TRUE(dq.errors.empty() && dl.errors.empty());
  EXPECT_GT(maxAlpha(dl.image), 0.2f);
  const Error e = rgbError(dl.image, dq.image);
  std::printf("quadratic vs linear tets, cell scalars: RMSE(RGB) %.3g, max %.3g\n", e.rmse, e.max);
  EXPECT_LE(e.rmse, 1e-4);
}

TEST(MapperCellTypes, PolyhedraDrawAsTheHexahedra)
{
  // A grid of hexahedra, and the same cells written as polyhedra (their six quad faces):
  // point scalars x + y + z and a cell scalar. The polyhedra are split by VTK on the same
  // points; the field is linear on both splits, so the images agree up to rounding.
  const int n = 3;
  vtkNew<vtkRTAnalyticSource> src;
  src->SetWholeExtent(0, n, 0, n, 0, n);
  src->Update();
  vtkImageData* im = src->GetOutput();
  auto hexes = vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto polys = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (vtkIdType i = 0; i < im->GetNumberOfPoints(); ++i)
  {
    double x[3];
    im->GetPoint(i, x);
    pts->InsertNextPoint(x);
    s->InsertNextValue(x[0] + x[1] + x[2]);
  }
  hexes->SetPoints(pts);
  polys->SetPoints(pts);
  vtkNew<vtkIdList> ids;
  // The faces of a VTK_HEXAHEDRON by its point order, outward.
  const int faces[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 }, { 2, 3, 7, 6 },
    { 3, 0, 4, 7 } };
  for (vtkIdType c = 0; c < im->GetNumberOfCells(); ++c)
  {
    im->GetCellPoints(c, ids);
    // Voxel order to hexahedron order.
    const vtkIdType v[8] = { ids->GetId(0), ids->GetId(1), ids->GetId(3), ids->GetId(2), ids->GetId(4), ids->GetId(5),
      ids->GetId(7), ids->GetId(6) };
    hexes->InsertNextCell(VTK_HEXAHEDRON, 8, v);
    std::vector<vtkIdType> stream;
    for (const auto& f : faces)
    {
      stream.push_back(4);
      for (int k : f)
        stream.push_back(v[k]);
    }
    polys->InsertNextCell(VTK_POLYHEDRON, 8, v, 6, stream.data());
  }
  auto c = cellArray(hexes->GetNumberOfCells());
  for (vtkUnstructuredGrid* g : { hexes.Get(), polys.Get() })
  {
    g->GetPointData()->SetScalars(s);
    g->GetCellData()->AddArray(c);
  }
  for (bool cells : { false, true })
  {
    const vfray::TransferFunction tf = tfOf(cells ? static_cast<vtkDataArray*>(c) : s.Get());
    const Drawn dh = draw(hexes, tf, cells);
    const Drawn dp = draw(polys, tf, cells);
    EXPECT_TRUE(dh.errors.empty());
    EXPECT_TRUE(dp.errors.empty()) << (dp.errors.empty() ? "" : dp.errors[0]);
    EXPECT_GT(maxAlpha(dh.image), 0.2f);
    const Error e = rgbError(dh.image, dp.image);
    std::printf(
      "polyhedra vs hexahedra, %s scalars: RMSE(RGB) %.3g, max %.3g\n", cells ? "cell" : "point", e.rmse, e.max);
    EXPECT_LE(e.rmse, 1e-4);
  }
}

namespace
{

/// Wedges (two per cube) or pyramids (six per cube, apex at its centre) tiling an n^3
/// block of unit cubes, with the point scalar x + y + z.
vtkSmartPointer<vtkUnstructuredGrid> linearBlock(int type, int n)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  std::map<std::array<int, 3>, vtkIdType> at;
  auto point = [&](double x, double y, double z) {
    const std::array<int, 3> key = { int(std::lround(4 * x)), int(std::lround(4 * y)), int(std::lround(4 * z)) };
    auto it = at.find(key);
    if (it != at.end())
      return it->second;
    const vtkIdType id = pts->InsertNextPoint(x, y, z);
    s->InsertNextValue(x + y + z);
    at[key] = id;
    return id;
  };
  g->SetPoints(pts);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        auto c = [&](int a, int b, int d) { return point(i + a, j + b, k + d); };
        if (type == VTK_WEDGE)
        {
          const vtkIdType w0[6] = { c(0, 0, 0), c(1, 0, 0), c(0, 1, 0), c(0, 0, 1), c(1, 0, 1), c(0, 1, 1) };
          const vtkIdType w1[6] = { c(1, 0, 0), c(1, 1, 0), c(0, 1, 0), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1) };
          g->InsertNextCell(VTK_WEDGE, 6, w0);
          g->InsertNextCell(VTK_WEDGE, 6, w1);
        }
        else
        {
          const vtkIdType apex = point(i + 0.5, j + 0.5, k + 0.5);
          const vtkIdType bases[6][4] = { { c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0) },
            { c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1) }, { c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1) },
            { c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0) }, { c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0) },
            { c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1) } };
          for (const auto& b : bases)
          {
            const vtkIdType p[5] = { b[0], b[1], b[2], b[3], apex };
            g->InsertNextCell(VTK_PYRAMID, 5, p);
          }
        }
      }
  g->GetPointData()->SetScalars(s);
  return g;
}

/// The cells of `linear` as cells of the higher-order `type` whose first nodes are the
/// linear cell's corners: every node placed where the linear cell's interpolation puts
/// VTK's parametric coordinates of it, shared with the neighbours by position, with the
/// point scalar x + y + z.
vtkSmartPointer<vtkUnstructuredGrid> higherOrder(vtkUnstructuredGrid* linear, int type, int numNodes = 0)
{
  vtkNew<vtkGenericCell> proto, cell;
  proto->SetCellType(type);
  if (numNodes) // a cell of any order: given by its number of points
  {
    proto->GetPointIds()->SetNumberOfIds(numNodes);
    proto->GetPoints()->SetNumberOfPoints(numNodes);
    for (int p = 0; p < numNodes; ++p)
      proto->GetPointIds()->SetId(p, p);
    if (auto* hex = vtkHigherOrderHexahedron::SafeDownCast(proto->GetRepresentativeCell()))
      hex->SetUniformOrderFromNumPoints(numNodes);
    if (auto* wedge = vtkHigherOrderWedge::SafeDownCast(proto->GetRepresentativeCell()))
      wedge->SetUniformOrderFromNumPoints(numNodes);
    if (auto* tet = vtkHigherOrderTetra::SafeDownCast(proto->GetRepresentativeCell()))
      tet->Initialize(); // its order from its number of points
  }
  else
    numNodes = proto->GetNumberOfPoints();
  const double* pc = proto->GetParametricCoords();
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  std::map<std::array<long, 3>, vtkIdType> at;
  g->SetPoints(pts);
  std::vector<double> w(64);
  for (vtkIdType c = 0; c < linear->GetNumberOfCells(); ++c)
  {
    linear->GetCell(c, cell);
    std::vector<vtkIdType> ids(static_cast<std::size_t>(numNodes));
    for (int p = 0; p < numNodes; ++p)
    {
      cell->InterpolateFunctions(pc + 3 * p, w.data());
      double x[3] = { 0, 0, 0 };
      for (int k = 0; k < cell->GetNumberOfPoints(); ++k)
      {
        double y[3];
        cell->GetPoints()->GetPoint(k, y);
        for (int d = 0; d < 3; ++d)
          x[d] += w[std::size_t(k)] * y[d];
      }
      const std::array<long, 3> key = { std::lround(64 * x[0]), std::lround(64 * x[1]), std::lround(64 * x[2]) };
      auto it = at.find(key);
      if (it == at.end())
      {
        it = at.emplace(key, pts->InsertNextPoint(x)).first;
        s->InsertNextValue(x[0] + x[1] + x[2]);
      }
      ids[std::size_t(p)] = it->second;
    }
    g->InsertNextCell(type, numNodes, ids.data());
  }
  g->GetPointData()->SetScalars(s);
  return g;
}

/// `linear` and its cells as `type` draw alike up to rounding (the field is linear).
void expectDrawsAsLinear(vtkUnstructuredGrid* linear, int type, const char* what, int numNodes = 0)
{
  auto high = higherOrder(linear, type, numNodes);
  const vfray::TransferFunction tf = tfOf(linear->GetPointData()->GetScalars());
  const Drawn dl = draw(linear, tf, false);
  const Drawn dh = draw(high, tf, false);
  EXPECT_TRUE(dl.errors.empty());
  EXPECT_TRUE(dh.errors.empty()) << (dh.errors.empty() ? "" : dh.errors[0]);
  EXPECT_GT(maxAlpha(dl.image), 0.2f);
  const Error e = rgbError(dl.image, dh.image);
  std::printf("%s vs the linear cells: RMSE(RGB) %.3g, max %.3g\n", what, e.rmse, e.max);
  EXPECT_LE(e.rmse, 1e-4);
}

/// Hexahedra tiling an n^3 block of unit cubes, with the point scalar x + y + z.
vtkSmartPointer<vtkUnstructuredGrid> cubeBlock(int n)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  auto id = [n](int i, int j, int k) { return vtkIdType((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        pts->InsertNextPoint(i, j, k);
        s->InsertNextValue(i + j + k);
      }
  g->SetPoints(pts);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType v[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
          id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        g->InsertNextCell(VTK_HEXAHEDRON, 8, v);
      }
  g->GetPointData()->SetScalars(s);
  return g;
}

} // namespace

TEST(MapperCellTypes, QuadraticHexahedraDrawAsTheHexahedra)
{
  expectDrawsAsLinear(cubeBlock(3), VTK_QUADRATIC_HEXAHEDRON, "quadratic hexahedra");
}

TEST(MapperCellTypes, TriquadraticHexahedraDrawAsTheHexahedra)
{
  expectDrawsAsLinear(cubeBlock(3), VTK_TRIQUADRATIC_HEXAHEDRON, "triquadratic hexahedra");
}

TEST(MapperCellTypes, QuadraticWedgesDrawAsTheWedges)
{
  expectDrawsAsLinear(linearBlock(VTK_WEDGE, 3), VTK_QUADRATIC_WEDGE, "quadratic wedges");
}

TEST(MapperCellTypes, QuadraticPyramidsDrawAsThePyramids)
{
  expectDrawsAsLinear(linearBlock(VTK_PYRAMID, 3), VTK_QUADRATIC_PYRAMID, "quadratic pyramids");
}

TEST(MapperCellTypes, LagrangeHexahedraDrawAsTheHexahedra)
{
  // Of order 2 (27 nodes).
  expectDrawsAsLinear(cubeBlock(3), VTK_LAGRANGE_HEXAHEDRON, "Lagrange hexahedra", 27);
}

TEST(MapperCellTypes, LagrangeWedgesDrawAsTheWedges)
{
  // Of order 3 (40 nodes).
  expectDrawsAsLinear(linearBlock(VTK_WEDGE, 3), VTK_LAGRANGE_WEDGE, "Lagrange wedges", 40);
}

/// The tetrahedralized wavelet (n = 3) with the linear point scalars x + y + z.
vtkSmartPointer<vtkUnstructuredGrid> linearWavelet()
{
  auto tets = wavelet(3);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (vtkIdType i = 0; i < tets->GetNumberOfPoints(); ++i)
  {
    double x[3];
    tets->GetPoint(i, x);
    s->InsertNextValue(x[0] + x[1] + x[2]);
  }
  tets->GetPointData()->SetScalars(s);
  return tets;
}

TEST(MapperCellTypes, LagrangeTetsDrawAsTheTets)
{
  // Of order 2 (10 nodes), on the tetrahedralized wavelet's points with x + y + z.
  auto tets = linearWavelet();
  expectDrawsAsLinear(tets, VTK_LAGRANGE_TETRAHEDRON, "Lagrange tets", 10);
}

TEST(MapperCellTypes, BezierTetsDrawAsTheTets)
{
  // Of order 2, the control points on the linear tets: the cells are the tets and the
  // field linear (Bernstein polynomials reproduce linear functions).
  auto tets = linearWavelet();
  expectDrawsAsLinear(tets, VTK_BEZIER_TETRAHEDRON, "Bezier tets", 10);
}

TEST(MapperCellTypes, BezierHexahedraDrawAsTheHexahedra)
{
  // Of order 2 (27 control points).
  expectDrawsAsLinear(cubeBlock(3), VTK_BEZIER_HEXAHEDRON, "Bezier hexahedra", 27);
}

TEST(MapperCellTypes, CurvedBezierCellsAreEvaluated)
{
  // One quadratic Bezier tet whose control point of edge (0, 1) is pulled down by 0.6:
  // the edge, a parabola, reaches z = -0.3 of the control point's -0.6. The mapper's
  // image is that of a fine tessellation of the cell (vtkTessellatorFilter, made here
  // with 5 subdivisions and a chord error of 1e-5), not that of the control net (the same
  // points as a Lagrange tet, which the mapper splits on its points).
  const double corner[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  const int edges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  auto cellOf = [&](int type) {
    auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> pts;
    vtkNew<vtkDoubleArray> s;
    s->SetName("s");
    for (const auto& c : corner)
      pts->InsertNextPoint(c);
    for (const auto& e : edges)
    {
      double m[3];
      for (int k = 0; k < 3; ++k)
        m[k] = 0.5 * (corner[e[0]][k] + corner[e[1]][k]);
      if (e[0] == 0 && e[1] == 1)
        m[2] -= 0.6;
      pts->InsertNextPoint(m);
    }
    for (vtkIdType i = 0; i < 10; ++i)
      s->InsertNextValue(double(i % 4));
    g->SetPoints(pts);
    g->GetPointData()->SetScalars(s);
    const vtkIdType ids[10] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 };
    g->InsertNextCell(type, 10, ids);
    return g;
  };
  auto bezier = cellOf(VTK_BEZIER_TETRAHEDRON);
  vtkNew<vtkTessellatorFilter> fine;
  fine->SetInputData(bezier);
  fine->SetOutputDimension(3);
  fine->MergePointsOn();
  fine->SetMaximumNumberOfSubdivisions(5);
  fine->SetChordError(1e-5);
  fine->Update();
  double lowest[6];
  fine->GetOutput()->GetBounds(lowest);
  EXPECT_NEAR(lowest[4], -0.3, 1e-3) << "the tessellation should reach the parabola's lowest point";

  const vfray::TransferFunction tf = vfray::rainbowTF(0.0f, 3.0f, 0.9f, 0.3f);
  auto property = propertyOf(tf);
  auto drawAt = [&](vtkDataSet* grid) {
    Stage st(grid, property, 64, 64);
    // One camera for all three: the control net's bounds, seen from the side of the
    // pulled edge.
    st.renderer->ResetCamera(-0.1, 1.1, -0.1, 1.1, -0.7, 1.1);
    st.renderer->GetActiveCamera()->Elevation(-15);
    st.renderer->ResetCameraClippingRange();
    EventLog errors(st.mapper);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    return lastImage(st.mapper);
  };
  const std::vector<float> ours = drawAt(bezier), reference = drawAt(fine->GetOutput()),
                           net = drawAt(cellOf(VTK_LAGRANGE_TETRAHEDRON));
  const Error e = rgbError(reference, ours), n = rgbError(reference, net);
  std::printf("curved Bezier tet vs its fine tessellation: RMSE(RGB) %.3g, max %.3g; the control net: %.3g\n", e.rmse,
    e.max, n.rmse);
  EXPECT_GT(maxAlpha(ours), 0.2f);
  // 3 subdivisions with a chord error of 1e-3 of the size against 5 and 1e-5: the
  // parabola's chords differ by under 1e-3, at the cell's silhouette.
  EXPECT_LE(e.rmse, 2e-3);
  EXPECT_GT(n.rmse, 5 * e.rmse) << "the control net should draw otherwise";
}

TEST(MapperCellTypes, BezierScalarSwitchReplacesOnlyTheScalars)
{
  // Another point array of the Bezier grid: the tessellation is made again for its
  // values, and the layout keeps its geometry; the image is a fresh mapper's.
  auto high = higherOrder(cubeBlock(2), VTK_BEZIER_HEXAHEDRON, 27);
  vtkNew<vtkDoubleArray> t;
  t->SetName("t");
  for (vtkIdType i = 0; i < high->GetNumberOfPoints(); ++i)
  {
    double x[3];
    high->GetPoint(i, x);
    t->InsertNextValue(x[0] * x[1] + x[2]);
  }
  high->GetPointData()->AddArray(t);
  const vfray::TransferFunction tf = vfray::rainbowTF(0.0f, 3.0f, 0.8f, 3.0f);
  auto property = propertyOf(tf);
  auto render = [&](Stage& st, const char* array) {
    st.mapper->SetScalarModeToUsePointFieldData();
    st.mapper->SelectScalarArray(array);
    EventLog errors(st.mapper);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    return lastImage(st.mapper);
  };
  Stage st(high, property, 48, 48);
  st.orbit(30, 20);
  const std::vector<float> first = render(st, "s");
  const std::vector<float> switched = render(st, "t");
  EXPECT_EQ(st.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(st.mapper->GetNumberOfScalarUpdates(), 1);
  Stage fresh(high, property, 48, 48);
  fresh.orbit(30, 20);
  EXPECT_EQ(switched, render(fresh, "t"));
  EXPECT_GT(rgbError(first, switched).max, 1e-2) << "the two arrays should draw differently";
}
