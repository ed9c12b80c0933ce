// vtkVFRayMapper on tangled meshes of hexahedra, as a crash simulation's folded regions
// give. The grid of vfray::foldedCube, folded in its middle and pushed through its top
// face, so that cells overlap and some tets are inverted after the split: the mapper
// warns once with the counts, and draws what the independent reference renderer draws
// of the same tets (cuda/README.md, "Tangled meshes"). The crushed shell
// (crushed_shell.h), a tube crushed into folds whose layers pass through each other,
// against the reference the same way. On the backend under test (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include "crushed_shell.h"

#include "vfray/generate.h"

#include <vtkCellType.h>
#include <vtkIdList.h>
#include <vtkPlane.h>
#include <vtkTableBasedClipDataSet.h>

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

namespace
{

/// RMSE over RGB of two flat RGBA images at the pixels where `mask` is `which`; the
/// number of those pixels in `count`.
Error maskedError(const std::vector<float>& a, const std::vector<float>& b, const std::vector<int>& mask, bool which,
  std::size_t& count)
{
  Error e;
  double sum = 0.0;
  count = 0;
  for (std::size_t p = 0; p < mask.size(); ++p)
    if ((mask[p] > 0) == which)
    {
      ++count;
      for (int k = 0; k < 3; ++k)
      {
        const double d = double(a[4 * p + k]) - double(b[4 * p + k]);
        sum += d * d;
        e.max = std::max(e.max, std::fabs(d));
      }
    }
  e.rmse = count ? std::sqrt(sum / (3.0 * double(count))) : 0.0;
  return e;
}

} // namespace

TEST(MapperTangled, CrushedShellAgainstTheReference)
{
  const CrushedShell shell;
  auto crushed = shell.grid();
  vtkNew<vtkDataSetTriangleFilter> split;
  split->SetInputData(crushed);
  split->TetrahedraOnlyOn();
  split->Update();
  const Tangledness tangle = tangledness(hostMesh(split->GetOutput()));
  std::printf("crushed shell: %lld hexahedra, %zu tets, %zu inverted; tets by the layers that hold their centroid:",
    static_cast<long long>(crushed->GetNumberOfCells()), tangle.tets, tangle.inverted);
  for (std::size_t d = 1; d < tangle.tetsAtDepth.size(); ++d)
    std::printf(" %zu deep %zu,", d, tangle.tetsAtDepth[d]);
  std::printf(" at most %d deep\n", tangle.maxDepth);
  EXPECT_GT(tangle.inverted, tangle.tets / 4) << "the crushed shell should be tangled";
  EXPECT_GE(tangle.maxDepth, 3) << "its folds should overlap three layers deep";

  for (const char* array : { "linear", "von_mises" })
  {
    vtkNew<vtkUnstructuredGrid> grid;
    grid->ShallowCopy(crushed);
    grid->GetPointData()->SetActiveScalars(array);
    const vfray::TransferFunction tf = crushedShellTF(grid);
    auto property = propertyOf(tf);
    split->SetInputData(grid);
    split->Update();
    vfray::Scene scene;
    scene.mesh = hostMesh(split->GetOutput());
    scene.tf = tf;
    for (const auto& view : kCrushedShellViews)
    {
      Stage st(grid, property, kCrushedShellSize, kCrushedShellSize);
      st.orbit(view[0], view[1]);
      EventLog errors(st.mapper);
      EventLog warnings(st.mapper, vtkCommand::WarningEvent);
      st.window->Render();
      EXPECT_DRAWN_BY(st.mapper);
      EXPECT_TRUE(errors.messages.empty()) << errors.all();
      EXPECT_EQ(st.mapper->GetNumberOfReorientedTets(), vtkIdType(tangle.inverted));
      EXPECT_GT(st.mapper->GetNumberOfFoldedFaces(), 1000);
      EXPECT_TRUE(warnings.contains("the mesh is tangled")) << warnings.all();
      scene.camera = cameraOf(st.renderer, st.mapper->GetLastImageSize()[0], st.mapper->GetLastImageSize()[1]);
      const vfref::Image ref = vfref::render(scene);
      const std::vector<float> expected = toFloat(ref.rgba), rays = lastImage(st.mapper), window = grab(st.window);
      // Pixels whose ray the reference found crossing overlapping cells, and the rest.
      std::size_t overlapped = 0, single = 0;
      const Error raysOver = maskedError(expected, rays, ref.overlaps, true, overlapped);
      const Error raysSingle = maskedError(expected, rays, ref.overlaps, false, single);
      const Error windowOver = maskedError(expected, window, ref.overlaps, true, overlapped);
      const Error windowSingle = maskedError(expected, window, ref.overlaps, false, single);
      const Error raysAll = rgbError(expected, rays), windowAll = rgbError(expected, window);
      std::printf("%s, view (%g, %g): %lld folded faces; RMSE(RGB) vs reference, rays / window: all %zu pixels %.3g "
                  "/ %.3g (max %.3g / %.3g); the %zu where cells overlap %.3g / %.3g (max %.3g / %.3g), the others "
                  "%.3g / %.3g\n",
        array, view[0], view[1], static_cast<long long>(st.mapper->GetNumberOfFoldedFaces()), overlapped + single,
        raysAll.rmse, windowAll.rmse, raysAll.max, windowAll.max, overlapped, raysOver.rmse, windowOver.rmse,
        raysOver.max, windowOver.max, raysSingle.rmse, windowSingle.rmse);
      EXPECT_GT(overlapped, std::size_t(kCrushedShellSize * kCrushedShellSize / 10));
      EXPECT_GT(maxAlpha(rays), 0.5f);
      // The bounds of the folded cube above, at every pixel. Where cells overlap, both
      // draw each point once with the largest scalar of the cells holding it, so the
      // stress, which differs from layer to layer (each its own material's), is held as
      // the linear field is.
      EXPECT_LE(raysAll.rmse, 5e-4);
      EXPECT_LE(windowAll.rmse, 2e-3);
    }
  }
}

// The crushed shell's tets cut by the plane x = 0, as ParaView cuts the pieces of its
// ranks at their regions' planes: vtkTableBasedClipDataSet leaves zero-volume slivers in
// the plane, where the grid's points lie within rounding of it. Also the same tube folded
// less (overfold 0.5: no tet inverted, no face folded), cut the same way. Before the
// faces that the flat tets fold over were cut, rays were lost there (RMSE up to 0.018,
// max 0.79).
TEST(MapperTangled, CrushedShellCutAgainstTheReference)
{
  for (double overfold : { 0.5, CrushedShell().overfold })
  {
    CrushedShell shell;
    shell.overfold = overfold;
    auto crushed = shell.grid();
    crushed->GetPointData()->SetActiveScalars("linear");
    vtkNew<vtkDataSetTriangleFilter> split;
    split->SetInputData(crushed);
    split->TetrahedraOnlyOn();
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(0.0, 0.0, 0.0);
    plane->SetNormal(1.0, 0.0, 0.0);
    vtkNew<vtkTableBasedClipDataSet> clip;
    clip->SetInputConnection(split->GetOutputPort());
    clip->SetClipFunction(plane);
    clip->InsideOutOn();
    vtkNew<vtkDataSetTriangleFilter> tets;
    tets->SetInputConnection(clip->GetOutputPort());
    tets->TetrahedraOnlyOn();
    tets->Update();
    vtkUnstructuredGrid* grid = tets->GetOutput();
    const vfray::TransferFunction tf = crushedShellTF(grid);
    auto property = propertyOf(tf);
    vfray::Scene scene;
    scene.mesh = hostMesh(grid);
    scene.tf = tf;
    for (const auto& view : kCrushedShellViews)
    {
      Stage st(grid, property, kCrushedShellSize, kCrushedShellSize);
      st.orbit(view[0], view[1]);
      st.window->Render();
      scene.camera = cameraOf(st.renderer, st.mapper->GetLastImageSize()[0], st.mapper->GetLastImageSize()[1]);
      const Error rays = rgbError(toFloat(vfref::render(scene).rgba), lastImage(st.mapper));
      std::printf("overfold %g cut at x = 0, view (%g, %g): %lld tets, %lld of zero volume, %lld inverted, %lld "
                  "folded faces; RMSE(RGB) %.3g, max %.3g\n",
        overfold, view[0], view[1], static_cast<long long>(st.mapper->GetNumberOfTets()),
        static_cast<long long>(st.mapper->GetNumberOfZeroVolumeTets()),
        static_cast<long long>(st.mapper->GetNumberOfReorientedTets()),
        static_cast<long long>(st.mapper->GetNumberOfFoldedFaces()), rays.rmse, rays.max);
      EXPECT_LE(rays.rmse, 5e-4);
    }
  }
}
