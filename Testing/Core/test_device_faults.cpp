// Device faults and recovery: another process holding the device's memory, a memory cap
// below the scene's need, and a kernel launch that fails mid-frame. Under CUDA each is a
// DeviceError that says what failed; under Auto the frame is OpenMP's, the device keeps
// nothing of it, and the device is used again once the cause is gone. Skips (code 77)
// without a device; runs alone (the memory hog would starve other tests).
#include "device_fault_util.h"
#include "render_test_util.h"

#include "vfray/backend_cuda.h"
#include "vfray/generate.h"
#include "vfray/renderer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace
{
using Fixture = vfray_test::ShellFixture;
using vfray_test::InjectedFault;
using vfray_test::MemoryHog;

vfray::Image openmpImage(const Fixture& f, const vfray::TFTable& tf, const vfray::RenderOptions& opt = {})
{
  vfray::Image img;
  vfray::OpenMPRenderer().render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), opt, img);
  return img;
}

} // namespace

// A cap below the mesh's size, then lifted: the same layout goes back to the device on
// the next frame.
TEST(DeviceFaults, MemoryCapThenLifted)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  vfray::RenderOptions capped;
  capped.deviceMemoryLimit = f.layout.bytes() / 2;
  vfray::CudaRenderer cuda;
  vfray::Image img;
  EXPECT_THROW(cuda.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), capped, img), vfray::DeviceMemoryError);
  EXPECT_EQ(cuda.deviceBytes(), 0u);

  vfray::Renderer r(vfray::Backend::Auto);
  for (int frame = 0; frame < 3; ++frame)
  {
    r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), capped, img);
    EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
  }
  EXPECT_NE(r.fallbackReason().find("device memory limit"), std::string::npos) << r.fallbackReason();
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(openmpImage(f, tf, capped)));
  r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
  EXPECT_EQ(r.activeBackend(), vfray::Backend::CUDA);
  EXPECT_TRUE(r.fallbackReason().empty());
  EXPECT_LE(vfray_test::rmse(img, openmpImage(f, tf)), 1e-5);
}

// Another process holds all but half the mesh's size: CUDA says how much is free, Auto
// draws on OpenMP, and once that process ends the same layout is drawn on the device.
TEST(DeviceFaults, AnotherProcessHoldsTheMemory)
{
  Fixture f(40); // 1.5M tets, 24 MB on the device: above what the hog leaves by the margin

  const vfray::TFTable tf(f.s.tf);
  const vfray::Image cpu = openmpImage(f, tf);
  const std::size_t keepMiB = std::max<std::size_t>((f.layout.bytes() / 2) >> 20, 1);
  ASSERT_GT(f.layout.bytes(), (keepMiB + 8) << 20) << "the fixture's mesh must be larger than what the hog leaves";
  // This process's context first (the hog would leave no room to make it), then the
  // memory of that frame given back.
  vfray::Image img;
  {
    vfray::CudaRenderer first;
    first.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
  }
  MemoryHog hog(keepMiB);
  ASSERT_EQ(hog.said().rfind("held ", 0), 0u) << "the hog did not start: " << hog.said();

  vfray::CudaRenderer cuda;
  try
  {
    cuda.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
    ADD_FAILURE() << "rendered with the device's memory held elsewhere";
  }
  catch (const vfray::DeviceMemoryError& e)
  {
    EXPECT_NE(std::string(e.what()).find("free"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cuda.deviceBytes(), 0u);

  vfray::Renderer r(vfray::Backend::Auto);
  r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
  EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
  EXPECT_FALSE(r.fallbackReason().empty());
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(cpu));

  hog.release();
  r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
  EXPECT_EQ(r.activeBackend(), vfray::Backend::CUDA) << r.fallbackReason();
  EXPECT_LE(vfray_test::rmse(img, cpu), 1e-5);
  cuda.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
  EXPECT_LE(vfray_test::rmse(img, cpu), 1e-5);
}

// A launch that fails after the trace kernels, on each schedule: CUDA names the failed
// launch and keeps no memory; Auto draws OpenMP's image, stays on it for
// kDeviceRetryFrames frames of the layout, then is back on the device.
TEST(DeviceFaults, KernelFailsMidFrame)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  for (vfray::Schedule schedule : vfray::enumValues(vfray::kSchedules))
  {
    SCOPED_TRACE(vfray::scheduleName(schedule));
    vfray::RenderOptions opt;
    opt.schedule = schedule;
    const vfray::Image cpu = openmpImage(f, tf, opt);
    vfray::CudaRenderer cuda;
    vfray::Renderer r(vfray::Backend::Auto);
    vfray::Image img;
    {
      InjectedFault fault;
      try
      {
        cuda.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), opt, img);
        ADD_FAILURE() << "the injected fault did not fail the frame";
      }
      catch (const vfray::DeviceError& e)
      {
        EXPECT_NE(std::string(e.what()).find("kernel launch"), std::string::npos) << e.what();
      }
      EXPECT_EQ(cuda.deviceBytes(), 0u);
      r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), opt, img);
      EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
      EXPECT_NE(r.fallbackReason().find("kernel launch"), std::string::npos) << r.fallbackReason();
      EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(cpu));
    }
    for (uint32_t frame = 0; frame < vfray::kDeviceRetryFrames; ++frame)
    {
      r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), opt, img);
      ASSERT_EQ(r.activeBackend(), vfray::Backend::OpenMP) << "frame " << frame << " after the fault";
    }
    r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), opt, img);
    EXPECT_EQ(r.activeBackend(), vfray::Backend::CUDA);
    cuda.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), opt, img);
    if (schedule == vfray::Schedule::Pixel)
      EXPECT_LE(vfray_test::rmse(img, cpu), 1e-5);
    else
      EXPECT_LE(vfray_test::maxDifference(img, cpu), 1.0 - double(opt.earlyTermination) + 1e-5);
  }
}
