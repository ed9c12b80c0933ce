// The CUDA backend's own behaviour on a device: what it uploads when (each rule of
// residency.h with real bytes), what it holds, its memory cap,
// Auto's fallback when the cap is too small, and an 8-bit image written into the caller's
// device memory. Skips (code 77) without a device.
#include "render_test_util.h"

#include "vfray/generate.h"
#include "vfray/renderer.h"

#include <cuda_runtime_api.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace
{
using Fixture = vfray_test::ShellFixture;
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
// transfer functions and layouts while frames use it; other modes never upload it.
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
  // A new layout moves the layout alone: the table and the transfer function held stay.
  const vfray::Layout again = vfray::buildLayout(vfray::arraysOf(f.s.mesh));
  r.render(again, tf2, cam, psi, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, again.bytes());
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

namespace
{
/// Device memory of the test, freed however the test ends.
struct DeviceBytes
{
  std::uint8_t* p = nullptr;
  explicit DeviceBytes(std::size_t n)
  {
    if (cudaMalloc(reinterpret_cast<void**>(&p), n) != cudaSuccess)
      p = nullptr;
  }
  ~DeviceBytes() { cudaFree(p); }
  DeviceBytes(const DeviceBytes&) = delete;
  DeviceBytes& operator=(const DeviceBytes&) = delete;
};
} // namespace

// An 8-bit frame written into the caller's device memory (RenderOptions::deviceRgba8,
// as a display's mapped buffer takes it) holds the bytes a frame copied to the host
// gets, and nothing comes to the host; memory that is not the device's is refused.
TEST(CudaBackend, EightBitImageIntoDeviceMemory)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  const std::size_t n = 4 * std::size_t(cam.width) * std::size_t(cam.height);
  vfray::CudaRenderer r;
  vfray::RenderOptions opt;
  opt.image = vfray::ImageFormat::Rgba8;
  vfray::Image host;
  r.render(f.layout, tf, cam, opt, host);
  ASSERT_NE(host.rgba8, nullptr);
  EXPECT_FALSE(host.rgba8OnDevice);
  const std::vector<std::uint8_t> expected(host.rgba8, host.rgba8 + n);
  EXPECT_GT(std::count_if(expected.begin(), expected.end(), [](std::uint8_t b) { return b > 0 && b < 255; }), 100);

  DeviceBytes target(n);
  ASSERT_NE(target.p, nullptr);
  ASSERT_EQ(cudaMemset(target.p, 0x5a, n), cudaSuccess);
  opt.deviceRgba8 = target.p;
  vfray::Image onDevice;
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, opt, onDevice, &stats);
  EXPECT_TRUE(onDevice.rgba8OnDevice);
  EXPECT_EQ(onDevice.rgba8, nullptr);
  EXPECT_TRUE(onDevice.rgba.empty());
  std::vector<std::uint8_t> got(n);
  ASSERT_EQ(cudaMemcpy(got.data(), target.p, n, cudaMemcpyDeviceToHost), cudaSuccess);
  EXPECT_EQ(got, expected) << "the device's bytes are not those of the frame brought to the host";
  vfray::Image kept;
  r.floatImage(kept);
  EXPECT_EQ(kept.rgba.size(), n / 4) << "the float image stays on the device as after any 8-bit frame";

  // A Float frame leaves the memory alone.
  ASSERT_EQ(cudaMemset(target.p, 0x5a, n), cudaSuccess);
  opt.image = vfray::ImageFormat::Float;
  vfray::Image floats;
  r.render(f.layout, tf, cam, opt, floats);
  EXPECT_FALSE(floats.rgba8OnDevice);
  ASSERT_EQ(cudaMemcpy(got.data(), target.p, n, cudaMemcpyDeviceToHost), cudaSuccess);
  EXPECT_EQ(std::count(got.begin(), got.end(), std::uint8_t(0x5a)), std::ptrdiff_t(n));

  opt.image = vfray::ImageFormat::Rgba8;
  std::vector<std::uint8_t> hostMemory(n);
  opt.deviceRgba8 = hostMemory.data();
  vfray::Image refused;
  EXPECT_THROW(r.render(f.layout, tf, cam, opt, refused), vfray::Error) << "host memory";
  opt.deviceRgba8 = target.p + 1;
  EXPECT_THROW(r.render(f.layout, tf, cam, opt, refused), vfray::Error) << "misaligned";
  // The renderer goes on: the next frame draws.
  opt.deviceRgba8 = nullptr;
  vfray::Image again;
  r.render(f.layout, tf, cam, opt, again);
  ASSERT_NE(again.rgba8, nullptr);
  EXPECT_EQ(std::vector<std::uint8_t>(again.rgba8, again.rgba8 + n), expected);
}

namespace
{
/// The fixture's mesh with its scalars transformed (another array of the same points).
std::vector<float> otherScalars(const vfray::HostMesh& m)
{
  std::vector<float> s(m.scalars);
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = 0.7f * s[i] + 0.05f * float(i % 7);
  return s;
}

vfray::Image freshImage(
  const vfray::Layout& layout, const vfray::TFTable& tf, const vfray::Camera& cam, const vfray::RenderOptions& opt = {})
{
  vfray::CudaRenderer fresh;
  vfray::Image img;
  fresh.render(layout, tf, cam, opt, img);
  return img;
}
} // namespace

// Each rule of residency.h with the bytes the backend really moves: a camera change
// moves nothing and allocates nothing, a new transfer function its table and no mesh.
TEST(CudaUploads, CameraAndTransferFunctionChanges)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, vfray::Camera::fromDesc(f.s.camera), {}, img, &stats);
  EXPECT_GT(stats.deviceAllocations, 0u);
  EXPECT_EQ(stats.uploadedMeshBytes, f.layout.bytes());
  const vfray::Camera moved = vfray::Camera::fromDesc(vfray::azimuth(f.s.camera, 15.0));
  r.render(f.layout, tf, moved, {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, 0u);
  EXPECT_EQ(stats.deviceAllocations, 0u);
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(freshImage(f.layout, tf, moved)));

  vfray::TransferFunction other = f.s.tf;
  other.unitDistance *= 0.5f;
  const vfray::TFTable tf2(other);
  r.render(f.layout, tf2, moved, {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, tf2.storage().size() * sizeof(vfray::TFNode));
  EXPECT_EQ(stats.uploadedTFBytes, stats.uploadedBytes);
  EXPECT_EQ(stats.uploadedMeshBytes + stats.uploadedScalarBytes, 0u);
  EXPECT_EQ(stats.deviceAllocations, 0u) << "a table of the same size goes into the same buffer";
  EXPECT_EQ(r.layoutUploads(), 1u);
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(freshImage(f.layout, tf2, moved)));
}

// updateScalars: only the scalars go up (point scalars: 4 bytes a point, into the
// device vertices' w), no layout upload, and the image is a fresh renderer's.
TEST(CudaUploads, PointScalarUpdateMovesOnlyTheScalars)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, {}, img, &stats);
  const std::vector<float> values = otherScalars(f.s.mesh);
  vfray::updateScalars(f.layout, values.data(), values.size());
  r.render(f.layout, tf, cam, {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, f.layout.stats.numPoints * sizeof(float));
  EXPECT_EQ(stats.uploadedScalarBytes, stats.uploadedBytes);
  EXPECT_EQ(stats.deviceAllocations, 0u);
  EXPECT_EQ(r.layoutUploads(), 1u);
  EXPECT_EQ(r.scalarUploads(), 1u);
  vfray::HostMesh m = f.s.mesh;
  m.scalars = values;
  const vfray::Layout built = vfray::buildLayout(vfray::arraysOf(m));
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(freshImage(built, tf, cam)));
}

TEST(CudaUploads, CellScalarUpdateMovesOnlyTheScalars)
{
  Fixture f;
  vfray::HostMesh m;
  m.points = f.s.mesh.points;
  m.tets = f.s.mesh.tets;
  m.cellScalars.resize(m.numTets());
  const auto range = std::minmax_element(f.s.mesh.scalars.begin(), f.s.mesh.scalars.end());
  for (std::size_t t = 0; t < m.numTets(); ++t)
    m.cellScalars[t] = *range.first + (*range.second - *range.first) * float(t % 11) / 10.0f;
  vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(m));
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(layout, tf, cam, {}, img, &stats);
  std::vector<float> values(m.cellScalars.rbegin(), m.cellScalars.rend());
  vfray::updateScalars(layout, values.data(), values.size());
  r.render(layout, tf, cam, {}, img, &stats);
  EXPECT_EQ(stats.uploadedBytes, layout.stats.numTets * sizeof(float));
  EXPECT_EQ(stats.uploadedScalarBytes, stats.uploadedBytes);
  EXPECT_EQ(stats.deviceAllocations, 0u);
  EXPECT_EQ(r.layoutUploads(), 1u);
  EXPECT_EQ(r.scalarUploads(), 1u);
  m.cellScalars = values;
  const vfray::Layout built = vfray::buildLayout(vfray::arraysOf(m));
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(freshImage(built, tf, cam)));
}

// A new layout of the same size goes into the buffers held: an upload, no allocation.
// One under half the size gives the memory back (fitBuffer).
TEST(CudaUploads, NewMeshOfTheSameSizeReusesTheBuffers)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, {}, img, &stats);
  const std::size_t allocations = r.deviceAllocations();
  EXPECT_EQ(allocations, stats.deviceAllocations);
  vfray::HostMesh m = f.s.mesh;
  m.scalars = otherScalars(f.s.mesh);
  const vfray::Layout again = vfray::buildLayout(vfray::arraysOf(m));
  r.render(again, tf, cam, {}, img, &stats);
  EXPECT_EQ(r.layoutUploads(), 2u);
  EXPECT_EQ(stats.uploadedMeshBytes, again.bytes());
  EXPECT_EQ(stats.uploadedBytes, again.bytes());
  EXPECT_EQ(stats.deviceAllocations, 0u);
  EXPECT_EQ(r.deviceAllocations(), allocations);
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(freshImage(again, tf, cam)));

  vfray::Scene small;
  small.mesh = vfray::defaultSceneMesh(3);
  const vfray::Layout smaller = vfray::buildLayout(vfray::arraysOf(small.mesh));
  ASSERT_LT(2 * smaller.bytes(), again.bytes());
  r.render(smaller, tf, cam, {}, img, &stats);
  EXPECT_GT(stats.deviceAllocations, 0u);
  EXPECT_EQ(stats.meshBytes, smaller.bytes() + tf.storage().size() * sizeof(vfray::TFNode));
}

// reuseDeviceData off: the naive way, everything uploaded and allocated every frame,
// and the same image.
TEST(CudaUploads, WithoutReuseEverythingMovesEveryFrame)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  vfray::RenderOptions naive;
  naive.reuseDeviceData = false;
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  for (int k = 0; k < 2; ++k)
  {
    r.render(f.layout, tf, cam, naive, img, &stats);
    EXPECT_EQ(stats.uploadedBytes, f.layout.bytes() + tf.storage().size() * sizeof(vfray::TFNode)) << k;
    EXPECT_GT(stats.deviceAllocations, 0u) << k;
  }
  EXPECT_EQ(r.layoutUploads(), 2u);
  EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(freshImage(f.layout, tf, cam)));
}

// The device holds only what the scene renders: Exact without zero-volume tets holds
// the four layout arrays and the table; the Psi table goes with the last PsiTable frame,
// the opaque depth with the last frame that had some.
TEST(CudaMemory, HoldsOnlyWhatTheSceneRenders)
{
  Fixture f;
  ASSERT_EQ(f.layout.stats.numZeroVolume, 0u);
  ASSERT_TRUE(f.layout.zeroVolume.empty());
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  const std::size_t tfBytes = tf.storage().size() * sizeof(vfray::TFNode);
  // The vertices, the compact topology's tet records and boundary faces (no escapes in
  // a mesh this small), and the transfer function.
  ASSERT_TRUE(f.layout.compact.escapeSlots.empty());
  const std::size_t need = f.layout.vertList.size() * sizeof(glm::vec4) +
    f.layout.compact.words.size() * sizeof(uint32_t) + f.layout.compact.boundary.size() * sizeof(vfray::BoundaryFace) +
    tfBytes;
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, {}, img, &stats);
  EXPECT_EQ(stats.meshBytes, need);
  EXPECT_EQ(r.deviceBytes(), stats.meshBytes + stats.frameBytes);
  EXPECT_EQ(r.heldArrays().size(), 4u);

  vfray::RenderOptions psi;
  psi.integration = vfray::IntegrationMode::PsiTable;
  const std::vector<float> far(std::size_t(cam.width) * std::size_t(cam.height), 1e30f);
  psi.farDepth = far.data();
  r.render(f.layout, tf, cam, psi, img, &stats);
  const std::size_t tableBytes = vfray::psiTable().size() * sizeof(float);
  EXPECT_EQ(stats.meshBytes, need + tableBytes);
  const std::size_t frameWithFar = stats.frameBytes;
  const std::size_t heldWithPsi = r.deviceBytes();

  r.render(f.layout, tf, cam, {}, img, &stats);
  EXPECT_EQ(stats.meshBytes, need);
  EXPECT_EQ(stats.frameBytes + far.size() * sizeof(float), frameWithFar);
  EXPECT_EQ(r.deviceBytes() + tableBytes + far.size() * sizeof(float), heldWithPsi);
  for (const vfray::HeldArray& a : r.heldArrays())
    EXPECT_STRNE(a.name, "Psi table");
}

// A schedule's own buffers go when frames use the other one.
TEST(CudaMemory, ScheduleBuffersFollowTheSchedule)
{
  Fixture f;
  const vfray::TFTable tf(f.s.tf);
  const vfray::Camera cam = vfray::Camera::fromDesc(f.s.camera);
  vfray::RenderOptions pixel, face;
  face.schedule = vfray::Schedule::Face;
  vfray::CudaRenderer r;
  vfray::Image img;
  vfray::RenderStats stats;
  r.render(f.layout, tf, cam, pixel, img, &stats);
  const std::size_t pixelBytes = stats.frameBytes;
  r.render(f.layout, tf, cam, face, img, &stats);
  const std::size_t faceBytes = stats.frameBytes;
  r.render(f.layout, tf, cam, pixel, img, &stats);
  EXPECT_EQ(stats.frameBytes, pixelBytes) << "the face schedule's segments were released";
  r.render(f.layout, tf, cam, face, img, &stats);
  EXPECT_EQ(stats.frameBytes, faceBytes) << "the pixel schedule's entries and active list were released";
  EXPECT_EQ(r.deviceBytes(), stats.meshBytes + stats.frameBytes);
}
