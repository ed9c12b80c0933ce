// The CUDA backend's host side: device ownership of the layout and transfer function,
// per-frame buffers kept between frames, and the order of the kernels.
#include "device_buffer.h"
#include "frame_kernels.h"

#include "vfray/render_cuda.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace vfray
{

bool cudaUsable(int device, std::string* reason, std::string* name)
{
  auto fail = [&](const std::string& why) {
    if (reason)
      *reason = why;
    return false;
  };
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e == cudaErrorInsufficientDriver)
  {
    cudaGetLastError();
    int driver = 0;
    cudaDriverGetVersion(&driver);
    if (driver == 0)
      return fail("no NVIDIA driver found");
    return fail("the NVIDIA driver (CUDA " + std::to_string(driver / 1000) + "." + std::to_string(driver % 1000 / 10) +
      ") is older than this build's CUDA runtime " + std::to_string(CUDART_VERSION / 1000) + "." +
      std::to_string(CUDART_VERSION % 1000 / 10) + "; update the driver");
  }
  if (e == cudaErrorNoDevice || (e == cudaSuccess && count == 0))
  {
    cudaGetLastError();
    return fail("no CUDA device found");
  }
  if (e != cudaSuccess)
  {
    cudaGetLastError();
    return fail(std::string("CUDA is not usable: ") + cudaGetErrorString(e));
  }
  if (device < 0 || device >= count)
    return fail("CUDA device " + std::to_string(device) + " does not exist (" + std::to_string(count) + " found)");
  cudaDeviceProp prop{};
  if (cudaGetDeviceProperties(&prop, device) != cudaSuccess)
  {
    cudaGetLastError();
    return fail("cannot query CUDA device " + std::to_string(device));
  }
  if (name)
    *name = prop.name;
  if (prop.major * 10 + prop.minor < 75)
    return fail(std::string(prop.name) + " has compute capability " + std::to_string(prop.major) + "." +
      std::to_string(prop.minor) + "; this build needs 7.5 or newer");
  return true;
}

struct CudaRenderer::Impl
{
  int Device = 0;
  MemoryBudget Budget; // declared before the buffers, which point to it
  CudaStream Stream;
  CudaEvent Start, Stop;
  uint64_t LayoutId = 0, TFId = 0;
  std::size_t LayoutUploads = 0, BytesUploaded = 0;

  // The mesh on the device.
  struct MeshBuffers
  {
    DeviceBuffer<glm::vec4> Verts;
    DeviceBuffer<glm::ivec4> Tets, ConTet;
    DeviceBuffer<uint32_t> ExtFaces, ZeroVolume;
    DeviceBuffer<float> CellScalars;
    DeviceBuffer<TFNode> Nodes;

    std::size_t bytes() const
    {
      return Verts.bytes() + Tets.bytes() + ConTet.bytes() + ExtFaces.bytes() + ZeroVolume.bytes() +
        CellScalars.bytes() + Nodes.bytes();
    }
  } M;
  /// PsiTable mode's table: uploaded on the first frame in that mode and kept across
  /// layouts and transfer functions, which it does not depend on.
  DeviceBuffer<float> Psi;
  MeshView Mesh;
  TFView TF;
  glm::vec3 Centre{ 0.0f };
  float Radius = 0.0f;

  // Per-frame buffers, kept from frame to frame.
  struct FrameBuffers
  {
    DeviceBuffer<uint32_t> Visible, Counts, Offsets, Cursor, Active, Numbers;
    DeviceBuffer<glm::ivec4> Bounds;
    DeviceBuffer<unsigned long long> Areas, Starts;
    DeviceBuffer<Entry> Entries;
    DeviceBuffer<Segment> Segments;
    DeviceBuffer<glm::vec4> Rgba;
    DeviceBuffer<float> Depth, Far;
    DeviceBuffer<unsigned char> Scratch;
    DeviceBuffer<kernels::Counters> Counters;
  } Frame;

  void releaseMesh()
  {
    M = MeshBuffers{};
    LayoutId = TFId = 0;
  }

  std::size_t meshBytes() const { return M.bytes() + Psi.bytes(); }

  std::size_t uploadLayout(const Layout& L)
  {
    if (L.id.value() == LayoutId && LayoutId != 0)
      return 0;
    releaseMesh();
    const std::size_t need = L.bytes();
    std::size_t freeBytes = 0, total = 0;
    VFRAY_CUDA_CHECK(cudaMemGetInfo(&freeBytes, &total));
    if (need > freeBytes)
      throw DeviceError("the mesh needs " + mebibytes(need) + " of device memory, " + mebibytes(freeBytes) +
        " free of " + mebibytes(total));
    cudaStream_t s = Stream.get();
    M.Verts.upload(L.vertList.data(), L.vertList.size(), Budget, "vertList", s);
    M.Tets.upload(L.tetList.data(), L.tetList.size(), Budget, "tetList", s);
    M.ConTet.upload(L.conTet.data(), L.conTet.size(), Budget, "conTet", s);
    M.ExtFaces.upload(L.extFaces.data(), L.extFaces.size(), Budget, "extFaces", s);
    M.ZeroVolume.upload(L.zeroVolume.data(), L.zeroVolume.size(), Budget, "zero-volume bits", s);
    M.CellScalars.upload(L.cellScalars.data(), L.cellScalars.size(), Budget, "cell scalars", s);
    Mesh = L.view();
    Mesh.verts = M.Verts.data();
    Mesh.tets = M.Tets.data();
    Mesh.conTet = M.ConTet.data();
    Mesh.extFaces = M.ExtFaces.data();
    Mesh.zeroVolume = L.zeroVolume.empty() ? nullptr : M.ZeroVolume.data();
    Mesh.cellScalars = L.cellScalars.empty() ? nullptr : M.CellScalars.data();
    const glm::vec3 lo = L.stats.boundsMin, hi = L.stats.boundsMax;
    Centre = 0.5f * (lo + hi);
    Radius = 0.5f * glm::length(hi - lo);
    LayoutId = L.id.value();
    ++LayoutUploads;
    return need;
  }

  std::size_t uploadTF(const TFTable& tf)
  {
    if (tf.id() == TFId && TFId != 0)
      return 0;
    const auto& nodes = tf.storage();
    M.Nodes.upload(nodes.data(), nodes.size(), Budget, "transfer function", Stream.get());
    TF = TFView{ M.Nodes.data() + 1, int(nodes.size()) - 2 };
    TFId = tf.id();
    return nodes.size() * sizeof(TFNode);
  }

  std::size_t uploadPsiTable(PsiTableView& view)
  {
    std::size_t bytes = 0;
    if (Psi.bytes() == 0)
    {
      const std::vector<float>& table = psiTable();
      Psi.upload(table.data(), table.size(), Budget, "Psi table", Stream.get());
      bytes = table.size() * sizeof(float);
    }
    view = PsiTableView{ Psi.data(), kPsiTableCells };
    return bytes;
  }

  uint32_t readCount(const uint32_t* d)
  {
    uint32_t v = 0;
    VFRAY_CUDA_CHECK(cudaMemcpyAsync(&v, d, sizeof v, cudaMemcpyDeviceToHost, Stream.get()));
    VFRAY_CUDA_CHECK(cudaStreamSynchronize(Stream.get()));
    return v;
  }
};

CudaRenderer::CudaRenderer(int device)
{
  std::string reason;
  if (!cudaUsable(device, &reason))
    throw DeviceError("CUDA backend: " + reason);
  VFRAY_CUDA_CHECK(cudaSetDevice(device));
  P = std::make_unique<Impl>();
  P->Device = device;
}

CudaRenderer::~CudaRenderer()
{
  if (P)
    cudaSetDevice(P->Device);
}
CudaRenderer::CudaRenderer(CudaRenderer&&) noexcept = default;
CudaRenderer& CudaRenderer::operator=(CudaRenderer&&) noexcept = default;

std::size_t CudaRenderer::layoutUploads() const
{
  return P->LayoutUploads;
}
std::size_t CudaRenderer::bytesUploaded() const
{
  return P->BytesUploaded;
}
std::size_t CudaRenderer::deviceBytes() const
{
  return P->Budget.held;
}

void CudaRenderer::render(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& opt,
  Image& image, RenderStats* stats)
{
  const auto start = std::chrono::steady_clock::now();
  const int W = camera.width, H = camera.height;
  const std::size_t numPixels = std::size_t(W) * std::size_t(H);
  if (W <= 0 || H <= 0 || numPixels >= std::numeric_limits<uint32_t>::max() / 2)
    throw Error("render: image size out of range");
  if (layout.tetList.empty())
    throw Error("render: empty layout");
  FrameParams F = frameParams(layout, tf, camera, opt);

  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  VFRAY_CUDA_CHECK(cudaSetDevice(d.Device));
  d.Budget.limit = opt.deviceMemoryLimit;
  cudaStream_t s = d.Stream.get();
  try
  {
    std::size_t uploaded = d.uploadLayout(layout) + d.uploadTF(tf);

    F.trace.mesh = d.Mesh;
    F.trace.tf = d.TF;
    if (opt.integration == IntegrationMode::PsiTable)
      uploaded += d.uploadPsiTable(F.trace.psi);

    const std::size_t numExt = layout.extFaces.size();
    const std::size_t tiled = kernels::tiledPixels(W, H);
    b.Visible.reserve(numExt, d.Budget, "visible faces");
    b.Bounds.reserve(numExt, d.Budget, "face bounds");
    b.Areas.reserve(numExt + 1, d.Budget, "face box areas");
    b.Starts.reserve(numExt + 1, d.Budget, "face box starts");
    b.Counts.reserve(numPixels + 1, d.Budget, "entry counts");
    b.Offsets.reserve(numPixels + 1, d.Budget, "entry offsets");
    b.Cursor.reserve(numPixels, d.Budget, "entry cursors");
    b.Rgba.reserve(numPixels, d.Budget, "image");
    b.Depth.reserve(numPixels, d.Budget, "depth image");
    b.Numbers.reserve(2, d.Budget, "counts");
    b.Counters.reserve(1, d.Budget, "counters");
    b.Scratch.reserve(kernels::scratchBytes(numExt, numPixels, tiled), d.Budget, "CUB scratch");
    if (opt.farDepth)
    {
      b.Far.upload(opt.farDepth, numPixels, d.Budget, "opaque depth", s);
      uploaded += numPixels * sizeof(float);
    }
    F.farDepth = opt.farDepth ? b.Far.data() : nullptr;
    const MeshView& m = F.trace.mesh;

    VFRAY_CUDA_CHECK(cudaEventRecord(d.Start.get(), s));
    // Stage 1 and 2.
    kernels::selectVisible(m, camera, opt.cullFootprint, b.Visible.data(), b.Numbers.data(), b.Scratch.data(),
      b.Scratch.bytes(), s);
    const uint32_t numVisible = d.readCount(b.Numbers.data());
    kernels::faceBounds(m, camera, opt.cullFootprint, b.Visible.data(), numVisible, b.Bounds.data(), b.Areas.data(),
      b.Starts.data(), b.Scratch.data(), b.Scratch.bytes(), s);
    // Stage 3a: entries per pixel, their offsets.
    VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Counts.data(), 0, (numPixels + 1) * sizeof(uint32_t), s));
    VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Cursor.data(), 0, numPixels * sizeof(uint32_t), s));
    VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Counters.data(), 0, sizeof(kernels::Counters), s));
    kernels::countEntries(m, camera, b.Visible.data(), b.Bounds.data(), b.Starts.data(), numVisible, b.Counts.data(),
      s);
    kernels::scanOffsets(b.Counts.data(), b.Offsets.data(), numPixels, b.Scratch.data(), b.Scratch.bytes(), s);
    // The scan's last element is the boxes' total; read with the entry count's sync.
    unsigned long long boxPixels = 0;
    if (stats)
      VFRAY_CUDA_CHECK(cudaMemcpyAsync(&boxPixels, b.Starts.data() + numVisible, sizeof boxPixels,
        cudaMemcpyDeviceToHost, s));
    const uint32_t numEntries = d.readCount(b.Offsets.data() + numPixels);

    if (opt.schedule == Schedule::Pixel)
    {
      // Stage 3b and 3c: entries grouped by pixel, then one thread per pixel with work.
      b.Entries.reserve(std::max<std::size_t>(numEntries, 1), d.Budget, "entries");
      b.Active.reserve(tiled, d.Budget, "active pixels");
      kernels::fillEntries(m, camera, b.Visible.data(), b.Bounds.data(), b.Starts.data(), numVisible,
        b.Offsets.data(), b.Cursor.data(), b.Entries.data(), s);
      kernels::clearImage(b.Rgba.data(), b.Depth.data(), numPixels, s);
      kernels::selectActivePixels(b.Counts.data(), W, H, F.eyeTet >= 0, b.Active.data(), b.Numbers.data() + 1,
        b.Scratch.data(), b.Scratch.bytes(), s);
      const uint32_t numActive = d.readCount(b.Numbers.data() + 1);
      kernels::tracePixels(F, b.Active.data(), numActive, b.Offsets.data(), b.Entries.data(), b.Rgba.data(),
        b.Depth.data(), b.Counters.data(), s);
    }
    else
    {
      b.Segments.reserve(std::max<std::size_t>(numEntries, 1), d.Budget, "segments");
      kernels::traceFaces(F, b.Visible.data(), b.Bounds.data(), numVisible, d.Centre, d.Radius, b.Offsets.data(),
        b.Cursor.data(), b.Segments.data(), b.Counters.data(), s);
      kernels::compositePixels(F, b.Offsets.data(), b.Segments.data(), b.Rgba.data(), b.Depth.data(),
        b.Counters.data(), s);
    }
    VFRAY_CUDA_CHECK(cudaEventRecord(d.Stop.get(), s));

    image.width = W;
    image.height = H;
    image.rgba.resize(numPixels);
    image.depth.resize(numPixels);
    kernels::Counters counters{};
    VFRAY_CUDA_CHECK(cudaMemcpyAsync(image.rgba.data(), b.Rgba.data(), numPixels * sizeof(glm::vec4),
      cudaMemcpyDeviceToHost, s));
    VFRAY_CUDA_CHECK(cudaMemcpyAsync(image.depth.data(), b.Depth.data(), numPixels * sizeof(float),
      cudaMemcpyDeviceToHost, s));
    VFRAY_CUDA_CHECK(cudaMemcpyAsync(&counters, b.Counters.data(), sizeof counters, cudaMemcpyDeviceToHost, s));
    VFRAY_CUDA_CHECK(cudaStreamSynchronize(s));
    d.BytesUploaded += uploaded;

    if (stats)
    {
      float ms = 0.0f;
      VFRAY_CUDA_CHECK(cudaEventElapsedTime(&ms, d.Start.get(), d.Stop.get()));
      stats->visibleFaces = numVisible;
      stats->boxPixels = boxPixels;
      stats->entries = numEntries;
      stats->raysHit = counters.raysHit;
      stats->tetSteps = counters.tetSteps;
      stats->truncatedRays = counters.truncated;
      stats->eyeInside = F.eyeTet >= 0;
      stats->backend = Backend::CUDA;
      stats->meshBytes = d.meshBytes();
      stats->uploadedBytes = uploaded;
      stats->frameBytes = d.Budget.held - d.meshBytes();
      stats->deviceMilliseconds = ms;
      stats->milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
  }
  catch (const DeviceError&)
  {
    // Whatever failed (memory, say), the device keeps nothing half-made: the next frame
    // starts afresh, and a caller falling back to OpenMP gets the memory back.
    d.releaseMesh();
    d.Psi = DeviceBuffer<float>{};
    d.Frame = Impl::FrameBuffers{};
    throw;
  }
}

} // namespace vfray
