// vtkVFRayMapper on a tangled mesh of hexahedra, as a crash simulation's folded region
// gives: the grid of vfray::foldedCube, folded in its middle and pushed through its top
// face, so that cells overlap and some tets are inverted after the split. The mapper
// warns once with the counts, and draws what the independent reference renderer draws
// of the same tets (cuda/README.md, "Tangled meshes"). On the backend under test
// (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include "vfray/generate.h"

#include <vtkCellType.h>
#include <vtkIdList.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace mapper_test;

namespace
{

/// An n^3 grid of hexahedra over the folded cube, with the point scalars "s" of a smooth
/// field of the position.
vtkSmartPointer<vtkUnstructuredGrid> foldedHexahedra(int n)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        const glm::dvec3 p = vfray::foldedCube(glm::dvec3(i, j, k) / double(n));
        pts->InsertNextPoint(p.x, p.y, p.z);
        s->InsertNextValue(float(std::sin(5.0 * p.x) * std::cos(3.0 * p.y) + 0.8 * p.z));
      }
  g->SetPoints(pts);
  g->GetPointData()->SetScalars(s);
  auto id = [n](int i, int j, int k) { return vtkIdType(i + (n + 1) * (j + (n + 1) * k)); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
          id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        g->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      }
  return g;
}

} // namespace

TEST(MapperTangled, FoldedHexahedraAgainstTheReference)
{
  auto grid = foldedHexahedra(10);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  const vfray::TransferFunction tf = vfray::rainbowTF(float(range[0]), float(range[1]), 0.8f, 0.4f);
  auto property = propertyOf(tf);
  // The reference draws the tets the mapper draws: vtkDataSetTriangleFilter's split.
  vtkNew<vtkDataSetTriangleFilter> split;
  split->SetInputData(grid);
  split->TetrahedraOnlyOn();
  split->Update();
  const vfray::HostMesh tets = hostMesh(split->GetOutput());

  // Across the fold, from above onto the part pushed through the top face, obliquely.
  for (const auto& view : { std::pair{ 0.0, 0.0 }, std::pair{ 0.0, 80.0 }, std::pair{ 35.0, 25.0 } })
  {
    Stage st(grid, property, 96, 96);
    st.orbit(view.first, view.second);
    EventLog errors(st.mapper);
    EventLog warnings(st.mapper, vtkCommand::WarningEvent);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    EXPECT_GT(st.mapper->GetNumberOfFoldedFaces(), 50);
    EXPECT_GT(st.mapper->GetNumberOfReorientedTets(), 50);
    ASSERT_EQ(warnings.messages.size(), 1u) << warnings.all();
    EXPECT_TRUE(warnings.contains(
      "the mesh is tangled: " + std::to_string(st.mapper->GetNumberOfFoldedFaces()) + " faces are folded"))
      << warnings.all();
    EXPECT_TRUE(warnings.contains(std::to_string(st.mapper->GetNumberOfReorientedTets()) + " tetrahedra are inverted"))
      << warnings.all();

    vfray::Scene scene;
    scene.mesh = tets;
    scene.tf = tf;
    scene.camera = cameraOf(st.renderer, st.mapper->GetLastImageSize()[0], st.mapper->GetLastImageSize()[1]);
    const std::vector<float> ref = toFloat(vfref::render(scene).rgba);
    const Error rays = rgbError(ref, lastImage(st.mapper));
    // The window, 8 bits a channel over the renderer's black background: the
    // premultiplied colour rounded, so the reference's RGB.
    const Error window = rgbError(ref, grab(st.window));
    std::printf("view (%g, %g): %lld folded faces, %lld inverted tets; RMSE(RGB) vs reference: rays %.3g (max %.3g), "
                "window %.3g (max %.3g)\n",
      view.first, view.second, static_cast<long long>(st.mapper->GetNumberOfFoldedFaces()),
      static_cast<long long>(st.mapper->GetNumberOfReorientedTets()), rays.rmse, rays.max, window.rmse, window.max);
    EXPECT_GT(maxAlpha(lastImage(st.mapper)), 0.2f);
    // The kernel library's bound for tangled meshes (Testing/Core/test_tangled.cpp), and
    // the at 8 bits (rounding alone gives about 1.1e-3).
    EXPECT_LE(rays.rmse, 5e-4);
    EXPECT_LE(window.rmse, 2e-3);
  }
}
