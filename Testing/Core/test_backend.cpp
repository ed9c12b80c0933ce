// Backend choice on any machine: names, Auto's fallback, and CUDA's clear refusal where
// no device can be used.
#include "render_test_util.h"

#include "vfray/backend_cuda.h"
#include "vfray/generate.h"
#include "vfray/renderer.h"

#include <algorithm>

namespace
{
vfray::Scene smallScene()
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(4);
  const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 0.6f, 0.2f);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 40, 32);
  return s;
}
} // namespace

TEST(Backend, NamesRoundTrip)
{
  for (vfray::Backend b : vfray::enumValues(vfray::kBackends))
    EXPECT_EQ(vfray::parseBackend(vfray::backendName(b)), b);
  EXPECT_EQ(vfray::parseBackend("CUDA"), vfray::Backend::CUDA);
  EXPECT_THROW(vfray::parseBackend("vulkan"), vfray::Error);
  EXPECT_EQ(vfray::parseSchedule("face"), vfray::Schedule::Face);
  EXPECT_THROW(vfray::parseSchedule("tiles"), vfray::Error);
}

// Auto renders on whatever can run it and says which; where CUDA is not usable it says
// why, and the image is the OpenMP backend's.
TEST(Backend, AutoRendersAndReportsWhatRan)
{
  const vfray::Scene s = smallScene();
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  const vfray::TFTable tf(s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(s.camera);
  vfray::Renderer r;
  EXPECT_EQ(r.backend(), vfray::Backend::Auto);
  vfray::Image img, cpu;
  vfray::RenderStats stats;
  r.render(layout, tf, cam, {}, img, &stats);
  vfray::OpenMPRenderer().render(layout, tf, cam, {}, cpu);
  std::string why;
  if (vfray::cudaUsable(0, &why))
  {
    EXPECT_EQ(r.activeBackend(), vfray::Backend::CUDA);
    EXPECT_TRUE(r.fallbackReason().empty());
  }
  else
  {
    EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
    EXPECT_NE(r.fallbackReason().find(why), std::string::npos) << r.fallbackReason();
    EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(cpu));
  }
  EXPECT_EQ(stats.backend, r.activeBackend());
  EXPECT_LE(vfray_test::rmse(img, cpu), 1e-5);
}

TEST(Backend, ExplicitCudaWithoutDeviceThrowsDeviceError)
{
  std::string why;
  if (vfray::cudaUsable(0, &why))
    GTEST_SKIP() << "a CUDA device is usable here";
  EXPECT_FALSE(why.empty());
  EXPECT_THROW(vfray::CudaRenderer(), vfray::DeviceError);
  const vfray::Scene s = smallScene();
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  const vfray::TFTable tf(s.tf);
  vfray::Renderer r(vfray::Backend::CUDA);
  vfray::Image img;
  try
  {
    r.render(layout, tf, vfray::Camera::fromDesc(s.camera), {}, img);
    ADD_FAILURE() << "rendered on CUDA without a usable device";
  }
  catch (const vfray::DeviceError& e)
  {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
  // The caller falls back by asking for OpenMP.
  r.setBackend(vfray::Backend::OpenMP);
  EXPECT_NO_THROW(r.render(layout, tf, vfray::Camera::fromDesc(s.camera), {}, img));
  EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
}

TEST(Backend, OpenMPNeverTouchesTheDevice)
{
  const vfray::Scene s = smallScene();
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  const vfray::TFTable tf(s.tf);
  vfray::Renderer r(vfray::Backend::OpenMP);
  vfray::Image img;
  r.render(layout, tf, vfray::Camera::fromDesc(s.camera), {}, img);
  EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
  EXPECT_EQ(r.layoutUploads(), 0u);
  EXPECT_EQ(r.bytesUploaded(), 0u);
}
