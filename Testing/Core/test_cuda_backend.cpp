// The CUDA backend's own behaviour on a device: what it uploads when, its memory cap
// and Auto's fallback when the cap is too small. Skips (code 77) without a device.
#include "render_test_util.h"

#include "vfray/generate.h"
#include "vfray/renderer.h"

#include <algorithm>

namespace
{
struct Fixture
{
  vfray::Scene s;
  vfray::Layout layout;
  Fixture()
  {
    s.mesh = vfray::defaultSceneMesh(8);
    const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
    s.tf = vfray::rainbowTF(*range.first, *range.second, 0.6f, 0.2f);
    s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 64, 48);
    layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  }
};
} // namespace

// The mesh goes up once; camera changes move nothing; a new transfer function moves
// only its table.
TEST(CudaBackend, UploadsOnlyWhatChanged)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img, &stats);
  EXPECT_EQ(r.layoutUploads(), 1u);
  const std::size_t tfBytes = tf.storage().size() * sizeof(vfray::TFNode);
  EXPECT_EQ(stats.uploadedBytes, f.layout.bytes() + tfBytes);
  EXPECT_EQ(r.bytesUploaded(), f.layout.bytes() + tfBytes);
  EXPECT_EQ(stats.meshBytes, f.layout.bytes() + tfBytes) << "the device holds the layout at its own size";

  r.render(f.layout, tf, vfray::Camera::fromDesc(vfray::azimuth(f.s.camera, 10.0)), {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, 0u);
  EXPECT_EQ(r.layoutUploads(), 1u);

  vfray::TransferFunction other = f.s.tf;
  other.unitDistance *= 2.0f;
  const vfray::TFTable tf2(other);
  r.render(f.layout, tf2, vfray::Camera::fromDesc(f.s.camera), {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, tf2.storage().size() * sizeof(vfray::TFNode));
  EXPECT_EQ(r.layoutUploads(), 1u);
}

// PsiTable's table goes up on the first frame in that mode only, and stays across new
// transfer functions and layouts; other modes never upload it.
TEST(CudaBackend, PsiTableUploadedOnce)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  const std::size_t tableBytes = vfray::psiTable().size() * sizeof(float);
  const std::size_t tfBytes = tf.storage().size() * sizeof(vfray::TFNode);
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, f.layout.bytes() + tfBytes);
  vfray::RenderOptions psi;
  psi.integration = vfray::IntegrationMode::PsiTable;
  r.render(f.layout, tf, cam, psi, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, tableBytes);
  EXPECT_EQ(stats.meshBytes, f.layout.bytes() + tfBytes + tableBytes);
  r.render(f.layout, tf, cam, psi, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, 0u);
  vfray::TransferFunction other = f.s.tf;
  other.unitDistance *= 2.0f;
  const vfray::TFTable tf2(other);
  r.render(f.layout, tf2, cam, psi, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, tf2.storage().size() * sizeof(vfray::TFNode));
  const vfray::Layout again = vfray::buildLayout(vfray::arraysOf(f.s.mesh));
  r.render(again, tf2, cam, psi, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, again.bytes() + tf2.storage().size() * sizeof(vfray::TFNode));
}

// A cap below the mesh's size: CUDA says so, Auto falls back to OpenMP with the reason
// and the same image, and memory is given back.
TEST(CudaBackend, MemoryCapFallsBackCleanly)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  vfray::RenderOptions opt;
  opt.deviceMemoryLimit = f.layout.bytes() / 2;
  vfray::CudaRenderer cuda;
  vfray::Image img;
  try
  {
    cuda.render(f.layout, tf, cam, opt, img);
    ADD_FAILURE() << "rendered past the memory cap";
  }
  catch (const vfray::DeviceError& e)
  {
    EXPECT_NE(std::string(e.what()).find("device memory limit"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cuda.deviceBytes(), 0u) << "a failed frame keeps no device memory";

  vfray::Renderer r(vfray::Backend::Auto);
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, opt, img, &stats);
  EXPECT_EQ(r.activeBackend(), vfray::Backend::OpenMP);
  EXPECT_NE(r.fallbackReason().find("device memory limit"), std::string::npos) << r.fallbackReason();
  vfray::Image cpu;
  vfray::OpenMPRenderer().render(f.layout, tf, cam, opt, cpu);
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(cpu));

  // Without the cap the same renderer goes back to the device for a new layout.
  const vfray::Layout again = vfray::buildLayout(vfray::arraysOf(f.s.mesh));
  r.render(again, tf, cam, {}, img, &stats);
  EXPECT_EQ(r.activeBackend(), vfray::Backend::CUDA);
}

// The frame's buffers are kept: a second frame of the same size allocates nothing.
TEST(CudaBackend, FrameBuffersAreReused)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  vfray::CudaRenderer r;
  vfray::Image img;
  r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img);
  const std::size_t held = r.deviceBytes();
  r.render(f.layout, tf, vfray::Camera::fromDesc(vfray::azimuth(f.s.camera, 1.0)), {}, img);
  EXPECT_EQ(r.deviceBytes(), held);
}
