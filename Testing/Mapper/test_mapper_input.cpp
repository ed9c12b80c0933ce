// vtkVFRayMapper's input: bad input is an error naming the problem and draws nothing
// for that volume while the rest of the scene renders; cells other than tets are split
// conformingly; point and cell scalars are chosen as VTK's mappers choose them; cell
// scalars are exact. On the backend under test (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mapper_test;

namespace
{

vtkSmartPointer<vtkUnstructuredGrid> gridOf(const std::vector<double>& xyz,
  const std::vector<std::pair<int, std::vector<vtkIdType>>>& cells, const std::vector<double>& scalars)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    pts->InsertNextPoint(xyz[i], xyz[i + 1], xyz[i + 2]);
  g->SetPoints(pts);
  for (const auto& c : cells)
    g->InsertNextCell(c.first, vtkIdType(c.second.size()), c.second.data());
  if (!scalars.empty())
  {
    vtkNew<vtkDoubleArray> s;
    s->SetName("s");
    for (double v : scalars)
      s->InsertNextValue(v);
    g->GetPointData()->SetScalars(s);
  }
  return g;
}

/// A unit cube of n^3 cells of `type` (VTK_HEXAHEDRON or VTK_VOXEL), point scalar x + y + z.
vtkSmartPointer<vtkUnstructuredGrid> cubeGrid(int n, int type)
{
  std::vector<double> xyz, s;
  auto id = [n](int i, int j, int k) { return vtkIdType((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        xyz.insert(xyz.end(), { double(i) / n, double(j) / n, double(k) / n });
        s.push_back(double(i + j + k) / n);
      }
  std::vector<std::pair<int, std::vector<vtkIdType>>> cells;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        if (type == VTK_VOXEL)
          cells.push_back({ type,
            { id(i, j, k), id(i + 1, j, k), id(i, j + 1, k), id(i + 1, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1),
              id(i, j + 1, k + 1), id(i + 1, j + 1, k + 1) } });
        else
          cells.push_back({ type,
            { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1),
              id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) } });
      }
  return gridOf(xyz, cells, s);
}

const std::vector<double> kTetXYZ = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };

vfray::TransferFunction unitTF()
{
  return vfray::rainbowTF(0.0f, 3.0f, 0.9f, 0.5f);
}

bool drew(vtkVFRayMapper* m)
{
  const std::vector<float> img = lastImage(m);
  for (std::size_t p = 3; p < img.size(); p += 4)
    if (img[p] > 0.01f)
      return true;
  return false;
}

/// A good volume and a bad one in one renderer: the bad one's error names the problem,
/// it draws nothing, the good one still draws.
void expectRejected(vtkDataSet* bad, const std::string& message, void (*setup)(vtkVFRayMapper*) = nullptr)
{
  auto property = propertyOf(unitTF());
  auto good = cubeGrid(2, VTK_HEXAHEDRON);
  Stage s(good, property, 64, 64);
  vtkNew<vtkVFRayMapper> badMapper;
  badMapper->SetInputData(bad);
  badMapper->AutoAdjustSampleDistancesOff();
  useTestBackend(badMapper);
  if (setup)
    setup(badMapper);
  vtkNew<vtkVolume> badVolume;
  badVolume->SetMapper(badMapper);
  badVolume->SetProperty(property);
  s.renderer->AddVolume(badVolume);
  s.renderer->ResetCamera(0, 1, 0, 1, 0, 1);
  EventLog errors(badMapper);
  EventLog goodErrors(s.mapper);
  s.window->Render();
  EXPECT_TRUE(errors.contains(message)) << "expected '" << message << "', got:\n" << errors.all();
  EXPECT_EQ(badMapper->GetActiveBackend(), -1);
  EXPECT_EQ(badMapper->GetLastImageSize()[0], 0);
  EXPECT_TRUE(goodErrors.messages.empty()) << goodErrors.all();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(drew(s.mapper));
  // Asking again does not rebuild, nor report again (once per change of input); a
  // change of the input reports again.
  errors.messages.clear();
  s.window->Render();
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(badMapper->GetActiveBackend(), -1);
  bad->Modified();
  s.window->Render();
  EXPECT_TRUE(errors.contains(message)) << errors.all();
}

} // namespace

TEST(MapperBadInput, NaNCoordinate)
{
  std::vector<double> xyz = kTetXYZ;
  xyz[4] = std::numeric_limits<double>::quiet_NaN();
  expectRejected(
    gridOf(xyz, { { VTK_TETRA, { 0, 1, 2, 3 } } }, { 0, 1, 2, 3 }), "point 1 has a NaN or infinite coordinate");
}

TEST(MapperBadInput, NaNScalar)
{
  expectRejected(
    gridOf(kTetXYZ, { { VTK_TETRA, { 0, 1, 2, 3 } } }, { 0, 1, std::numeric_limits<double>::quiet_NaN(), 3 }),
    "the scalar 's' of point 2 is NaN or infinite");
}

TEST(MapperBadInput, NaNCellScalar)
{
  auto g = gridOf(kTetXYZ, { { VTK_TETRA, { 0, 1, 2, 3 } } }, {});
  vtkNew<vtkDoubleArray> c;
  c->SetName("c");
  c->InsertNextValue(std::numeric_limits<double>::infinity());
  g->GetCellData()->SetScalars(c);
  expectRejected(g, "the scalar 'c' of cell 0 is NaN or infinite");
}

TEST(MapperBadInput, OutOfRangeId)
{
  expectRejected(
    gridOf(kTetXYZ, { { VTK_TETRA, { 0, 1, 2, 7 } } }, { 0, 1, 2, 3 }), "cell 0 refers to point id 7, outside [0, 4)");
}

TEST(MapperBadInput, FaceOfThreeTets)
{
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.2, 0.2, -1, 0.3, 0.3, 2 };
  expectRejected(
    gridOf(xyz, { { VTK_TETRA, { 0, 1, 2, 3 } }, { VTK_TETRA, { 0, 1, 2, 4 } }, { VTK_TETRA, { 0, 1, 2, 5 } } },
      { 0, 1, 2, 3, 1, 2 }),
    "is shared by 3 tets");
}

TEST(MapperBadInput, FaceOfThreeWedges)
{
  // Three wedges on one triangle (two of them overlapping): after the split, a face of
  // three tets, reported as found in the tetrahedralization.
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 0, 0, -1, 1, 0, -1, 0, 1, -1,
    0, 0, 2, 1, 0, 2, 0, 1, 2 };
  expectRejected(gridOf(xyz,
                   { { VTK_WEDGE, { 0, 1, 2, 3, 4, 5 } }, { VTK_WEDGE, { 0, 1, 2, 6, 7, 8 } },
                     { VTK_WEDGE, { 0, 1, 2, 9, 10, 11 } } },
                   { 0, 1, 2, 1, 2, 3, 1, 2, 3, 1, 2, 3 }),
    "in the tetrahedralization of the input: mesh: the face with points 0, 1, 2 is shared by 3 tets");
}

TEST(MapperBadInput, NoScalars)
{
  expectRejected(gridOf(kTetXYZ, { { VTK_TETRA, { 0, 1, 2, 3 } } }, {}), "has no scalars");
}

TEST(MapperBadInput, MissingArray)
{
  expectRejected(gridOf(kTetXYZ, { { VTK_TETRA, { 0, 1, 2, 3 } } }, { 0, 1, 2, 3 }),
    "the input has no point array named 'nope'", [](vtkVFRayMapper* m) {
      m->SetScalarModeToUsePointFieldData();
      m->SelectScalarArray("nope");
    });
}

TEST(MapperBadInput, Polyhedron)
{
  auto g = gridOf(kTetXYZ, {}, { 0, 1, 2, 3 });
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  // Its last face refers to a point the grid does not have.
  const vtkIdType faces[16] = { 3, 0, 2, 1, 3, 0, 1, 3, 3, 1, 2, 3, 3, 0, 9, 2 };
  g->InsertNextCell(VTK_POLYHEDRON, 4, ids, 4, faces);
  expectRejected(g, "cell 0 (a polyhedron) has a face with point id 9, outside [0, 4)");
}

TEST(MapperBadInput, UnsupportedCellType)
{
  // A 3D cell the mapper does not split is refused, saying what to do instead.
  std::vector<double> xyz;
  for (int i = 0; i < 10; ++i)
    xyz.insert(xyz.end(), { std::cos(1.2566 * (i % 5)), std::sin(1.2566 * (i % 5)), double(i / 5) });
  std::vector<vtkIdType> ids(10);
  for (int i = 0; i < 10; ++i)
    ids[std::size_t(i)] = i;
  expectRejected(gridOf(xyz, { { VTK_PENTAGONAL_PRISM, ids } }, std::vector<double>(10, 1.0)),
    "cell 0 has the unsupported type vtkPentagonalPrism (type 15); supported: tetrahedra, hexahedra, voxels, "
    "wedges, pyramids, polyhedra, quadratic tetrahedra, wedges and pyramids, quadratic and triquadratic hexahedra, "
    "Lagrange and Bezier tetrahedra, wedges and hexahedra (split the others into tetrahedra first");
}

TEST(MapperBadInput, LagrangeCellOfNoUniformOrder)
{
  std::vector<double> xyz;
  for (int i = 0; i < 26; ++i)
    xyz.insert(xyz.end(), { double(i % 3), double((i / 3) % 3), double(i / 9) });
  std::vector<vtkIdType> ids(26);
  for (int i = 0; i < 26; ++i)
    ids[std::size_t(i)] = i;
  expectRejected(gridOf(xyz, { { VTK_LAGRANGE_HEXAHEDRON, ids } }, std::vector<double>(26, 1.0)),
    "cell 0 (vtkLagrangeHexahedron (type 72)) has 26 points, not the number of a uniform order");
}

TEST(MapperBadInput, OnlyFlatCells)
{
  // Faces, lines and vertices only: nothing is a volume.
  expectRejected(
    gridOf(kTetXYZ, { { VTK_TRIANGLE, { 0, 1, 2 } }, { VTK_LINE, { 0, 3 } }, { VTK_VERTEX, { 1 } } }, { 0, 1, 2, 3 }),
    "the input has no 3D cell (its 3 cells are vtkTriangle, vtkLine, vtkVertex): it is empty as a volume");
}

TEST(MapperBadInput, OnlyCollapsedTets)
{
  // A tet that repeats a point is left out; with nothing else the grid is empty.
  expectRejected(gridOf(kTetXYZ, { { VTK_TETRA, { 0, 1, 2, 2 } } }, { 0, 1, 2, 3 }), "empty");
}

TEST(MapperBadInput, EmptyGrid)
{
  vtkNew<vtkUnstructuredGrid> empty;
  vtkNew<vtkPoints> pts;
  empty->SetPoints(pts);
  expectRejected(empty, "the input has no cells");
}

TEST(MapperInput, ZeroVolumeAndInvertedTetsAreNotErrors)
{
  // Tet 0 inverted, tet 1 flat (its apex in the plane of its base).
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0 };
  auto g = gridOf(xyz, { { VTK_TETRA, { 0, 2, 1, 3 } }, { VTK_TETRA, { 1, 2, 4, 0 } } }, { 0, 1, 2, 3, 2 });
  auto property = propertyOf(unitTF());
  Stage s(g, property, 32, 32);
  s.orbit(20, 10);
  EventLog errors(s.mapper);
  EventLog warnings(s.mapper, vtkCommand::WarningEvent);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(s.mapper->GetNumberOfReorientedTets(), 1);
  EXPECT_EQ(s.mapper->GetNumberOfZeroVolumeTets(), 1);
  EXPECT_TRUE(drew(s.mapper));
  // The flat and the inverted tet are reported once per layout build, as warnings.
  EXPECT_EQ(warnings.messages.size(), 2u) << warnings.all();
  EXPECT_TRUE(warnings.contains("the input has 1 zero-volume (flat) tetrahedra")) << warnings.all();
  EXPECT_TRUE(warnings.contains("the input has 1 inverted tetrahedra")) << warnings.all();
  s.renderer->GetActiveCamera()->Azimuth(10.0);
  s.window->Render();
  EXPECT_EQ(warnings.messages.size(), 2u) << warnings.all();
}

TEST(MapperInput, CollapsedTetsAreLeftOut)
{
  // Two tets sharing the face (0, 1, 2), and two that repeat a point: one lying on that
  // face (it would make the face look shared by four cells), one between points 1, 3, 4.
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.3, 0.3, -1 };
  const std::vector<double> s = { 0, 1, 2, 3, 1 };
  const std::vector<std::pair<int, std::vector<vtkIdType>>> proper = { { VTK_TETRA, { 0, 1, 2, 3 } },
    { VTK_TETRA, { 0, 2, 1, 4 } } };
  auto withCollapsed = proper;
  withCollapsed.insert(withCollapsed.begin() + 1, { VTK_TETRA, { 0, 1, 2, 2 } });
  withCollapsed.push_back({ VTK_TETRA, { 1, 1, 3, 4 } });
  auto property = propertyOf(unitTF());
  std::vector<float> images[2];
  for (int k = 0; k < 2; ++k)
  {
    Stage st(gridOf(xyz, k ? withCollapsed : proper, s), property, 40, 40);
    st.orbit(25, 15);
    EventLog errors(st.mapper);
    EventLog warnings(st.mapper, vtkCommand::WarningEvent);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    EXPECT_EQ(st.mapper->GetNumberOfTets(), 2);
    EXPECT_EQ(st.mapper->GetNumberOfCollapsedTets(), k ? 2 : 0);
    EXPECT_EQ(warnings.contains("the input has 2 tetrahedra that repeat a point"), k == 1) << warnings.all();
    EXPECT_TRUE(drew(st.mapper));
    images[k] = lastImage(st.mapper);
  }
  // Left out, they change nothing: the same layout, the same rays.
  EXPECT_EQ(rgbError(images[0], images[1]).max, 0.0);
}

TEST(MapperInput, HexahedraAndVoxelsSplitConformingly)
{
  // A conforming split of an n^3 grid has exactly two boundary triangles per boundary
  // quad (a non-conforming one leaves inner faces unmatched) and, the scalar being
  // linear, the same image as any other tessellation.
  const int n = 3;
  auto property = propertyOf(unitTF());
  std::vector<float> first;
  for (int type : { VTK_HEXAHEDRON, VTK_VOXEL })
  {
    auto g = cubeGrid(n, type);
    Stage s(g, property, 48, 48);
    s.orbit(30, 20);
    EventLog errors(s.mapper);
    s.window->Render();
    EXPECT_DRAWN_BY(s.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    EXPECT_EQ(s.mapper->GetNumberOfBoundaryFaces(), 2 * 6 * n * n) << type;
    EXPECT_GE(s.mapper->GetNumberOfTets(), 5 * n * n * n);
    const std::vector<float> img = lastImage(s.mapper);
    if (first.empty())
      first = img;
    else
      EXPECT_LT(rgbError(first, img).max, 1e-4);
  }
}

TEST(MapperInput, WedgesAndPyramidsSplitConformingly)
{
  // The unit cube as two wedges (sharing the quad x = y) and as six pyramids about its
  // centre (sharing triangles): 12 boundary triangles each time.
  const std::vector<double> cube = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
  std::vector<double> s;
  for (std::size_t i = 0; i < cube.size(); i += 3)
    s.push_back(cube[i] + cube[i + 1] + cube[i + 2]);
  auto wedges = gridOf(cube, { { VTK_WEDGE, { 0, 1, 2, 4, 5, 6 } }, { VTK_WEDGE, { 0, 2, 3, 4, 6, 7 } } }, s);
  std::vector<double> withCentre = cube;
  withCentre.insert(withCentre.end(), { 0.5, 0.5, 0.5 });
  std::vector<double> s2 = s;
  s2.push_back(1.5);
  auto pyramids = gridOf(withCentre,
    { { VTK_PYRAMID, { 0, 3, 2, 1, 8 } }, { VTK_PYRAMID, { 4, 5, 6, 7, 8 } }, { VTK_PYRAMID, { 0, 1, 5, 4, 8 } },
      { VTK_PYRAMID, { 1, 2, 6, 5, 8 } }, { VTK_PYRAMID, { 2, 3, 7, 6, 8 } }, { VTK_PYRAMID, { 3, 0, 4, 7, 8 } } },
    s2);
  auto property = propertyOf(unitTF());
  std::vector<float> first;
  for (vtkUnstructuredGrid* g : { wedges.Get(), pyramids.Get() })
  {
    Stage st(g, property, 48, 48);
    st.orbit(30, 20);
    EventLog errors(st.mapper);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    EXPECT_EQ(st.mapper->GetNumberOfBoundaryFaces(), 12);
    const std::vector<float> img = lastImage(st.mapper);
    if (first.empty())
      first = img;
    else
      EXPECT_LT(rgbError(first, img).max, 1e-4);
  }
}

TEST(MapperInput, CellScalarsAreConstantPerCell)
{
  // Cells of value 0 (transparent) and 3 (opaque-ish) in a checkerboard: the image
  // equals that of the value-3 cells alone with point scalars 3, and that of the whole
  // grid when every cell is 3.
  const int n = 3;
  auto property = propertyOf(unitTF());
  auto render = [&](vtkUnstructuredGrid* g, int mode) {
    Stage st(g, property, 48, 48);
    st.mapper->SetScalarMode(mode);
    st.renderer->ResetCamera(0, 1, 0, 1, 0, 1);
    st.renderer->GetActiveCamera()->Azimuth(30);
    st.renderer->GetActiveCamera()->Elevation(20);
    st.renderer->ResetCameraClippingRange();
    EventLog errors(st.mapper);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    return lastImage(st.mapper);
  };
  auto withCellValues = [&](bool checker) {
    auto g = cubeGrid(n, VTK_HEXAHEDRON);
    vtkNew<vtkDoubleArray> c;
    c->SetName("c");
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          c->InsertNextValue(!checker || (i + j + k) % 2 == 0 ? 3.0 : 0.0);
    g->GetCellData()->SetScalars(c);
    return g;
  };
  auto opaqueOnly = [&](bool checker) {
    auto full = cubeGrid(n, VTK_HEXAHEDRON);
    auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
    g->SetPoints(full->GetPoints());
    vtkNew<vtkIdList> ids;
    int c = 0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i, ++c)
          if (!checker || (i + j + k) % 2 == 0)
          {
            full->GetCellPoints(c, ids);
            g->InsertNextCell(VTK_HEXAHEDRON, ids);
          }
    vtkNew<vtkDoubleArray> s;
    s->SetNumberOfTuples(full->GetNumberOfPoints());
    s->Fill(3.0);
    g->GetPointData()->SetScalars(s);
    return g;
  };
  for (bool checker : { false, true })
  {
    const std::vector<float> cells = render(withCellValues(checker), VTK_SCALAR_MODE_USE_CELL_DATA);
    const std::vector<float> points = render(opaqueOnly(checker), VTK_SCALAR_MODE_USE_POINT_DATA);
    const Error e = rgbError(cells, points);
    EXPECT_LT(e.max, 1e-4) << (checker ? "checkerboard" : "all cells 3");
    float alpha = 0.0f;
    for (std::size_t p = 3; p < cells.size(); p += 4)
      alpha = std::max(alpha, cells[p]);
    EXPECT_GT(alpha, 0.3f);
  }
}

TEST(MapperInput, CellArraySwitchOnSplitCellsUpdatesTheScalars)
{
  // Hexahedra split into tets: each tet's value comes from its input cell, on a switch
  // of cell array as on a build, so the updated image is a fresh mapper's, bit for bit.
  const int n = 3;
  auto g = cubeGrid(n, VTK_HEXAHEDRON);
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkDoubleArray> c;
    c->SetName(k ? "b" : "a");
    for (vtkIdType t = 0; t < g->GetNumberOfCells(); ++t)
      c->InsertNextValue(k ? double((t * 7) % 4) : double(t % 4));
    g->GetCellData()->AddArray(c);
  }
  auto property = propertyOf(unitTF());
  auto stage = [&](Stage& st, const char* array) {
    st.mapper->SetScalarModeToUseCellFieldData();
    st.mapper->SelectScalarArray(array);
    st.orbit(30, 20);
  };
  std::vector<float> fresh;
  {
    Stage f(g, property, 48, 48);
    stage(f, "b");
    f.window->Render();
    EXPECT_DRAWN_BY(f.mapper);
    fresh = lastImage(f.mapper);
  }
  Stage st(g, property, 48, 48);
  stage(st, "a");
  EventLog errors(st.mapper);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  const std::vector<float> first = lastImage(st.mapper);
  st.mapper->SelectScalarArray("b");
  st.window->Render();
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(st.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(st.mapper->GetNumberOfScalarUpdates(), 1);
  EXPECT_GT(rgbError(first, fresh).max, 1e-3) << "the arrays should draw differently";
  EXPECT_EQ(lastImage(st.mapper), fresh);
}
