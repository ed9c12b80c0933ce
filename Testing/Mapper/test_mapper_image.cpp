// vtkVFRayMapper's images against the kernel library's own image of the same scene (on
// the backend that drew the mapper's) and against the independent reference renderer:
// its internal image (the rays it casts) and what reaches the framebuffer.
#include "mapper_test_util.h"

#include "vfray/renderer.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace mapper_test;

namespace
{

/// The kernel library's image of `s` on `backend` (a row of vfray::kBackends).
vfray::Image renderLibrary(const vfray::Scene& s, int backend)
{
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  const vfray::TFTable tf(s.tf);
  vfray::Renderer r(vfray::kBackends.at(std::size_t(backend)).value);
  vfray::Image img;
  r.render(layout, tf, vfray::Camera::fromDesc(s.camera), {}, img);
  return img;
}

struct Result
{
  Error vsLibrary, vsReference, framebufferVsReference;
  /// At sample distance 1 the window shows each ray rounded to 8 bits, so it is as far
  /// from the reference as the rays are, plus half an 8-bit step.
  double framebufferBound() const { return 0.5 / 255.0 + vsReference.max + 1e-6; }
};

/// Renders `grid` with the mapper in a W x H window and compares.
Result check(vtkUnstructuredGrid* grid, const vfray::TransferFunction& tf, int W, int H, float sampleDistance = 1.0f)
{
  auto property = propertyOf(tf);
  Stage stage(grid, property, W, H);
  stage.mapper->SetImageSampleDistance(sampleDistance);
  stage.orbit(30.0, 20.0);
  stage.window->Render();
  EXPECT_DRAWN_BY(stage.mapper);
  const std::vector<float> fb = grab(stage.window);
  const std::vector<float> mine = lastImage(stage.mapper);
  const int w = stage.mapper->GetLastImageSize()[0], h = stage.mapper->GetLastImageSize()[1];
  std::printf("mapper: %d x %d image in a %d x %d window, %.1f ms (ray cast %.1f ms), layout "
              "build %.1f ms, %.2f bytes/tet\n",
    w, h, W, H, stage.mapper->GetLastRenderTimeMs(), stage.mapper->GetLastRayCastTimeMs(),
    stage.mapper->GetLastLayoutBuildTimeMs(), stage.mapper->GetBytesPerTet());

  vfray::Scene scene;
  scene.mesh = hostMesh(grid);
  scene.tf = tf;
  scene.camera = cameraOf(stage.renderer, w, h);
  Result r;
  // The library on the mapper's backend; none after a failed render, whose empty image
  // fails every comparison.
  const int backend = stage.mapper->GetActiveBackend();
  r.vsLibrary = backend < 0 ? Error{ INFINITY, INFINITY } : rgbError(flat(renderLibrary(scene, backend)), mine);
  const vfref::Image ref = vfref::render(scene);
  r.vsReference = rgbError(toFloat(ref.rgba), mine);

  // What the window shows, against the reference at the window's pixel centres.
  scene.camera = cameraOf(stage.renderer, W, H);
  const vfref::Image refWindow = vfref::render(scene);
  r.framebufferVsReference = rgbError(toFloat(refWindow.rgba), fb);
  std::printf("RMSE(RGB) / max: vs library %.3g / %.3g, vs reference %.3g / %.3g, framebuffer vs "
              "reference %.3g / %.3g\n",
    r.vsLibrary.rmse, r.vsLibrary.max, r.vsReference.rmse, r.vsReference.max, r.framebufferVsReference.rmse,
    r.framebufferVsReference.max);
  return r;
}

vfray::TransferFunction rainbow(vtkUnstructuredGrid* g, float maxOpacity, float unitDistance)
{
  double range[2];
  g->GetPointData()->GetScalars()->GetRange(range, 0);
  return vfray::rainbowTF(float(range[0]), float(range[1]), maxOpacity, unitDistance);
}

} // namespace

TEST(MapperImage, WaveletSquare)
{
  auto grid = wavelet(8);
  const Result r = check(grid, rainbow(grid, 0.8f, 4.0f), 128, 128);
  EXPECT_LT(r.vsLibrary.max, 1e-5);
  EXPECT_LT(r.vsReference.rmse, 1e-5);
  EXPECT_LE(r.framebufferVsReference.max, r.framebufferBound());
}

TEST(MapperImage, WaveletWide)
{
  // A wide viewport: one ray per pixel all the same.
  auto grid = wavelet(8);
  const Result r = check(grid, rainbow(grid, 0.8f, 4.0f), 160, 96);
  EXPECT_LT(r.vsLibrary.max, 1e-5);
  EXPECT_LT(r.vsReference.rmse, 1e-5);
  EXPECT_LE(r.framebufferVsReference.max, r.framebufferBound());
}

TEST(MapperImage, WaveletSampleDistance)
{
  // 2.5 screen pixels between rays: a 51 x 51 image in a 128 x 128 window, whose rays
  // are still exact (the window shows it magnified, so it is not compared).
  auto grid = wavelet(8);
  const Result r = check(grid, rainbow(grid, 0.8f, 4.0f), 128, 128, 2.5f);
  EXPECT_LT(r.vsLibrary.max, 1e-5);
  EXPECT_LT(r.vsReference.rmse, 1e-5);
}

TEST(MapperImage, BluntFin512)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = readBluntFin();
  if (!grid)
    GTEST_SKIP() << "Blunt Fin not available (VFRAY_BLUNTFIN_DIR with bluntfinxyz.bin, bluntfinq.bin)";
  ASSERT_EQ(grid->GetNumberOfCells(), 187395);
  // The acceptance scene of vfray-convert: rainbow, opacity 0.6, unit distance 0.5.
  const Result r = check(grid, rainbow(grid, 0.6f, 0.5f), 512, 512);
  EXPECT_LT(r.vsLibrary.max, 1e-5);
  EXPECT_LE(r.vsReference.rmse, 2e-3);
  EXPECT_LE(r.framebufferVsReference.max, r.framebufferBound());
}
