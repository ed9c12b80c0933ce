// vtkVFRayMapper under device faults: a kernel launch that fails mid-frame and another
// process holding the device's memory. Under Auto the window is drawn on OpenMP, with no
// error, and the device is used again once the cause is gone; under CUDA the volume
// gives an error event naming what failed and draws nothing, and draws again on the
// device once the cause is gone. Needs a device (skips, code 77, without one); runs
// alone (the memory hog would starve other tests).
#include "device_fault_util.h"
#include "mapper_test_util.h"
#include "regression_scenes.h"

#include "vfray/generate.h"
#include "vfray/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace mapper_test;

namespace
{

/// One volume in the shared window, on a backend the test sets (not the one under test).
struct FaultStage
{
  Stage stage;
  EventLog errors;
  FaultStage(vtkDataSet* grid, vtkVolumeProperty* property, int w, int h)
    : stage(grid, property, w, h)
    , errors(stage.mapper)
  {
    stage.orbit(30.0, 20.0);
  }
  /// Renders on `backend`; the image (empty where nothing was drawn).
  std::vector<float> render(int backend)
  {
    stage.mapper->SetBackend(backend);
    stage.window->Render();
    return stage.mapper->GetLastImageSize()[0] > 0 ? lastImage(stage.mapper) : std::vector<float>{};
  }
};

} // namespace

// The trace kernel's launch fails (injected): Auto draws OpenMP's image without an error
// and is back on the device within kDeviceRetryFrames frames of the fault's end; CUDA
// reports the failed launch and draws nothing, then draws on the device again.
TEST(MapperDeviceFaults, KernelFailsMidFrame)
{
  RegressionScene scene = regressionScene("Default");
  auto property = propertyOf(scene.tf);
  FaultStage s(scene.grid, property, 96, 72);
  const std::vector<float> cuda = s.render(vtkVFRayMapper::CUDA);
  ASSERT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  const std::vector<float> openmp = s.render(vtkVFRayMapper::OpenMP);
  ASSERT_GT(maxAlpha(cuda), 0.2f);
  {
    vfray_test::InjectedFault fault;
    const std::vector<float> autoImage = s.render(vtkVFRayMapper::Auto);
    EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::OpenMP);
    EXPECT_EQ(autoImage, openmp) << "Auto's frame is OpenMP's";
    EXPECT_TRUE(s.errors.messages.empty()) << "Auto's fallback is not an error: " << s.errors.all();

    const std::vector<float> none = s.render(vtkVFRayMapper::CUDA);
    EXPECT_EQ(s.stage.mapper->GetActiveBackend(), -1);
    EXPECT_TRUE(none.empty());
    EXPECT_TRUE(s.errors.contains("kernel launch")) << s.errors.all();
    std::printf("CUDA under the fault: %s", s.errors.all().c_str());
  }
  s.errors.messages.clear();
  const std::vector<float> again = s.render(vtkVFRayMapper::CUDA);
  EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  EXPECT_TRUE(s.errors.messages.empty()) << s.errors.all();
  EXPECT_LE(rgbError(again, cuda).max, 1e-6) << "the device's image after the fault";

  // Auto waits out its retry frames on OpenMP after a device failure, then is back.
  {
    vfray_test::InjectedFault fault;
    s.render(vtkVFRayMapper::Auto);
    EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::OpenMP);
  }
  int frames = 0;
  while (frames < int(vfray::kDeviceRetryFrames) + 2)
  {
    ++frames;
    const std::vector<float> img = s.render(vtkVFRayMapper::Auto);
    EXPECT_FALSE(img.empty()) << "frame " << frames << " after the fault drew nothing";
    if (s.stage.mapper->GetActiveBackend() == vtkVFRayMapper::CUDA)
      break;
  }
  std::printf("Auto back on CUDA %d frames after the fault\n", frames);
  EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  EXPECT_LE(frames, int(vfray::kDeviceRetryFrames) + 1);
  EXPECT_TRUE(s.errors.messages.empty()) << s.errors.all();
}

// Another process holds all but half of what the volume needs: CUDA says how much is
// free and draws nothing, Auto draws on OpenMP; once that process ends both draw on the
// device.
TEST(MapperDeviceFaults, AnotherProcessHoldsTheMemory)
{
  // A small volume first: this process's CUDA context is made while there is room.
  RegressionScene small = regressionScene("Default");
  auto smallProperty = propertyOf(small.tf);
  {
    FaultStage first(small.grid, smallProperty, 32, 32);
    first.render(vtkVFRayMapper::CUDA);
    ASSERT_EQ(first.stage.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  }
  // 1.3 million tets, about 21 MB on the device.
  auto grid = gridOf(vfray::structuredTets(
    60, 60, 60, vfray::HexSplit::Six, [](const glm::dvec3& p) { return p; }, [](const glm::dvec3& p) { return p.x; }));
  auto property = propertyOf(vfray::rainbowTF(0.0f, 1.0f, 0.6f, 0.5f));
  FaultStage s(grid, property, 64, 64);
  const std::vector<float> openmp = s.render(vtkVFRayMapper::OpenMP);
  ASSERT_GT(maxAlpha(openmp), 0.2f);
  const std::size_t layoutBytes = std::size_t(s.stage.mapper->GetLayoutBytes());
  const std::size_t keepMiB = std::max<std::size_t>((layoutBytes / 2) >> 20, 1);
  ASSERT_GT(layoutBytes, (keepMiB + 8) << 20) << "the volume must need more than the hog leaves";

  vfray_test::MemoryHog hog(keepMiB);
  ASSERT_EQ(hog.said().rfind("held ", 0), 0u) << "the hog did not start: " << hog.said();
  const std::vector<float> none = s.render(vtkVFRayMapper::CUDA);
  EXPECT_EQ(s.stage.mapper->GetActiveBackend(), -1);
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(s.errors.contains("free")) << s.errors.all();
  std::printf("CUDA with the memory held: %s", s.errors.all().c_str());
  s.errors.messages.clear();
  const std::vector<float> autoImage = s.render(vtkVFRayMapper::Auto);
  EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::OpenMP);
  EXPECT_EQ(autoImage, openmp);
  EXPECT_TRUE(s.errors.messages.empty()) << s.errors.all();

  hog.release();
  const std::vector<float> back = s.render(vtkVFRayMapper::Auto);
  EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA) << "Auto tries the device every frame";
  EXPECT_LE(rgbError(back, openmp).rmse, 1e-5);
  const std::vector<float> cuda = s.render(vtkVFRayMapper::CUDA);
  EXPECT_EQ(s.stage.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  EXPECT_LE(rgbError(cuda, openmp).rmse, 1e-5);
  EXPECT_TRUE(s.errors.messages.empty()) << s.errors.all();
}
