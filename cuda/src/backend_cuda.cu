// The CUDA backend's host side: device ownership of the layout and transfer function,
// per-frame buffers kept between frames, and each stage's kernels (runFrame orders the
// stages).
#include "device_buffer.h"
#include "frame_kernels.h"

#include "vfray/backend_cuda.h"
#include "vfray/psi_table.h"
#include "vfray/residency.h"

#include <algorithm>
#include <cstdint>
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

int cudaDeviceCount()
{
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess)
  {
    cudaGetLastError();
    return 0;
  }
  return count;
}

namespace
{

/// RenderOptions::deviceRgba8 is device memory of `device` (mapped OpenGL buffers
/// included), aligned for the 4-byte pixels the conversion writes.
void checkDeviceRgba8(const std::uint8_t* p, int device)
{
  cudaPointerAttributes a{};
  const cudaError_t e = cudaPointerGetAttributes(&a, p);
  if (e != cudaSuccess)
  {
    cudaGetLastError();
    throw Error(std::string("RenderOptions::deviceRgba8 is not CUDA memory: ") + cudaGetErrorString(e));
  }
  if (a.type != cudaMemoryTypeDevice || a.device != device)
    throw Error("RenderOptions::deviceRgba8 is not device memory of CUDA device " + std::to_string(device) +
      "; pass memory of that device, or null for an image on the host");
  if (reinterpret_cast<std::uintptr_t>(p) % 4 != 0)
    throw Error("RenderOptions::deviceRgba8 is not aligned to 4 bytes");
}

} // namespace

struct CudaRenderer::Impl
{
  int Device = 0;
  MemoryBudget Budget; // declared before the buffers, which point to it
  CudaStream Stream;
  CudaEvent Start, Stop;
  Resident Held; // what the buffers below hold
  std::size_t LayoutUploads = 0, ScalarUploads = 0, BytesUploaded = 0;

  // The mesh on the device: the vertices and the compact topology (its records hold the
  // zero-volume flags), and only the other arrays the layout has (cell scalars and the
  // escape table are empty buffers where it has none).
  struct MeshBuffers
  {
    DeviceBuffer<glm::vec4> Verts;
    DeviceBuffer<uint32_t> Tets; ///< the records' words
    DeviceBuffer<uint64_t> EscapeSlots, EscapeTets;
    DeviceBuffer<BoundaryFace> Boundary;
    DeviceBuffer<float> CellScalars;
    DeviceBuffer<TFNode> Nodes;

    std::size_t bytes() const
    {
      return Verts.bytes() + Tets.bytes() + EscapeSlots.bytes() + EscapeTets.bytes() + Boundary.bytes() +
        CellScalars.bytes() + Nodes.bytes();
    }
  } M;
  /// PsiTable mode's table: uploaded on the first frame in that mode and kept across
  /// layouts and transfer functions, which it does not depend on, until a frame in
  /// another mode releases it.
  DeviceBuffer<float> Psi;
  MeshView Mesh;
  TFView TF;
  glm::vec3 Centre{ 0.0f };
  float Radius = 0.0f;

  // Per-frame buffers, kept from frame to frame; a schedule's own buffers only while
  // frames use that schedule.
  struct FrameBuffers
  {
    DeviceBuffer<uint32_t> Visible, Counts, Offsets, Cursor, Active, Numbers;
    DeviceBuffer<glm::ivec4> Bounds;
    DeviceBuffer<unsigned long long> Areas, Starts;
    DeviceBuffer<Entry> Entries;
    DeviceBuffer<Segment> Segments;
    DeviceBuffer<glm::vec4> Rgba;
    DeviceBuffer<uchar4> Rgba8; ///< only while frames ask for ImageFormat::Rgba8
    DeviceBuffer<float> Depth, Far;
    DeviceBuffer<unsigned char> Scratch;
    DeviceBuffer<kernels::Counters> Counters;

    std::size_t bytes() const
    {
      return Visible.bytes() + Counts.bytes() + Offsets.bytes() + Cursor.bytes() + Active.bytes() + Numbers.bytes() +
        Bounds.bytes() + Areas.bytes() + Starts.bytes() + Entries.bytes() + Segments.bytes() + Rgba.bytes() +
        Rgba8.bytes() + Depth.bytes() + Far.bytes() + Scratch.bytes() + Counters.bytes();
    }
  } Frame;
  /// Where an Rgba8 frame's bytes come back to (Image::rgba8 points here until the next
  /// frame): page-locked, so the copy runs at the link's speed.
  PinnedBuffer<std::uint8_t> HostRgba8;

  void releaseAll()
  {
    M = MeshBuffers{};
    Psi = DeviceBuffer<float>{};
    Frame = FrameBuffers{};
    HostRgba8.release();
    Held = Resident{};
  }

  std::size_t meshBytes() const { return M.bytes() + Psi.bytes(); }

  /// Every layout array, into the buffers held where they fit (fitBuffer).
  void uploadLayout(const Layout& L)
  {
    // Fails early, with the mesh's size, where the device cannot take it: the buffers
    // that must be allocated, less what reallocating them gives back.
    std::size_t grow = 0, freed = 0;
    auto count = [&](std::size_t capacity, std::size_t need, std::size_t size) {
      if (fitBuffer(capacity, need) == BufferFit::Allocate)
      {
        grow += need * size;
        freed += capacity * size;
      }
    };
    const CompactTopology& C = L.compact;
    count(M.Verts.capacity(), L.vertList.size(), sizeof(glm::vec4));
    count(M.Tets.capacity(), C.words.size(), sizeof(uint32_t));
    count(M.EscapeSlots.capacity(), C.escapeSlots.size(), sizeof(uint64_t));
    count(M.EscapeTets.capacity(), C.escapeTets.size(), sizeof(uint64_t));
    count(M.Boundary.capacity(), C.boundary.size(), sizeof(BoundaryFace));
    count(M.CellScalars.capacity(), L.cellScalars.size(), sizeof(float));
    std::size_t freeBytes = 0, total = 0;
    VFRAY_CUDA_CHECK(cudaMemGetInfo(&freeBytes, &total));
    if (grow > freeBytes + freed)
      throw DeviceMemoryError("the mesh needs " + mebibytes(L.bytes()) + " of device memory, " + mebibytes(freeBytes) +
        " free of " + mebibytes(total));
    cudaStream_t s = Stream.get();
    M.Verts.upload(L.vertList.data(), L.vertList.size(), Budget, "vertList", s);
    M.Tets.upload(C.words.data(), C.words.size(), Budget, "tet records", s);
    M.EscapeSlots.upload(C.escapeSlots.data(), C.escapeSlots.size(), Budget, "escape slots", s);
    M.EscapeTets.upload(C.escapeTets.data(), C.escapeTets.size(), Budget, "escape neighbours", s);
    M.Boundary.upload(C.boundary.data(), C.boundary.size(), Budget, "boundary faces", s);
    M.CellScalars.upload(L.cellScalars.data(), L.cellScalars.size(), Budget, "cell scalars", s);
    Mesh = L.frameView();
    Mesh.verts = M.Verts.data();
    Mesh.topo.words = M.Tets.data();
    Mesh.topo.escapes = { M.EscapeSlots.data(), M.EscapeTets.data(), C.escapeSlots.size() };
    Mesh.topo.boundary = M.Boundary.data();
    Mesh.cellScalars = L.cellScalars.empty() ? nullptr : M.CellScalars.data();
    const glm::vec3 lo = L.frame.boundsMin, hi = L.frame.boundsMax;
    Centre = 0.5f * (lo + hi);
    Radius = 0.5f * glm::length(hi - lo);
    ++LayoutUploads;
  }

  /// The scalars alone, into the buffers of the current layout: cell scalars as they
  /// are, point scalars into the w of each device vertex (one strided copy: 4 bytes
  /// every 16, from the host vertList's w).
  void uploadScalars(const Layout& L)
  {
    cudaStream_t s = Stream.get();
    if (!L.cellScalars.empty())
      VFRAY_CUDA_CHECK(cudaMemcpyAsync(
        M.CellScalars.data(), L.cellScalars.data(), L.cellScalars.size() * sizeof(float), cudaMemcpyHostToDevice, s));
    else
      VFRAY_CUDA_CHECK(cudaMemcpy2DAsync(&M.Verts.data()->w, sizeof(glm::vec4), &L.vertList.data()->w,
        sizeof(glm::vec4), sizeof(float), L.vertList.size(), cudaMemcpyHostToDevice, s));
    ++ScalarUploads;
  }

  void uploadTF(const TFTable& tf)
  {
    const auto& nodes = tf.storage();
    M.Nodes.upload(nodes.data(), nodes.size(), Budget, "transfer function", Stream.get());
    TF = TFView{ M.Nodes.data() + 1, int(nodes.size()) - 2 };
  }

  void uploadPsiTable()
  {
    const std::vector<float>& table = psiTable();
    Psi.upload(table.data(), table.size(), Budget, "Psi table", Stream.get());
  }

  // This frame's.
  UploadPlan Plan;
  std::size_t AllocationsBefore = 0;
  std::size_t NumPixels = 0;
  std::size_t Tiled = 0;
  uint32_t NumVisible = 0;
  uint32_t NumEntries = 0;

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
std::size_t CudaRenderer::scalarUploads() const
{
  return P->ScalarUploads;
}
std::size_t CudaRenderer::bytesUploaded() const
{
  return P->BytesUploaded;
}
std::size_t CudaRenderer::deviceAllocations() const
{
  return P->Budget.allocations;
}
std::size_t CudaRenderer::deviceBytes() const
{
  return P->Budget.held;
}
std::vector<HeldArray> CudaRenderer::heldArrays() const
{
  const Impl::MeshBuffers& m = P->M;
  std::vector<HeldArray> all = { { "vertList", m.Verts.bytes() }, { "tet records", m.Tets.bytes() },
    { "escape table", m.EscapeSlots.bytes() + m.EscapeTets.bytes() }, { "boundary faces", m.Boundary.bytes() },
    { "cell scalars", m.CellScalars.bytes() }, { "transfer function", m.Nodes.bytes() },
    { "Psi table", P->Psi.bytes() } };
  all.erase(std::remove_if(all.begin(), all.end(), [](const HeldArray& a) { return a.bytes == 0; }), all.end());
  return all;
}

void CudaRenderer::checkFrame(const Layout& layout, const Camera& camera) const
{
  const int W = camera.width, H = camera.height;
  const std::size_t numPixels = std::size_t(W) * std::size_t(H);
  if (W <= 0 || H <= 0 || numPixels >= std::numeric_limits<uint32_t>::max() / 2)
    throw Error("render: image size out of range");
  if (layout.stats.numTets == 0)
    throw Error("render: empty layout");
}

void CudaRenderer::beginFrame(const Layout& layout, const TFTable& tf, const RenderOptions& opt, FrameParams& F)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  VFRAY_CUDA_CHECK(cudaSetDevice(d.Device));
  d.Budget.limit = opt.deviceMemoryLimit;
  cudaStream_t s = d.Stream.get();
  const std::size_t numPixels = std::size_t(F.camera.width) * std::size_t(F.camera.height);
  d.NumPixels = numPixels;
  FrameNeeds need;
  need.layout = layout.id.value();
  need.scalars = layout.scalarsId.value();
  need.tf = tf.id();
  need.layoutBytes = layout.bytes();
  need.scalarBytes = (layout.cellScalars.empty() ? layout.vertList.size() : layout.cellScalars.size()) * sizeof(float);
  need.tfBytes = tf.storage().size() * sizeof(TFNode);
  need.psi = opt.integration == IntegrationMode::PsiTable;
  // Only a PsiTable frame asks for the table: the host builds it on first use.
  need.psiBytes = need.psi ? psiTable().size() * sizeof(float) : 0;
  need.farDepth = opt.farDepth != nullptr;
  need.farDepthBytes = numPixels * sizeof(float);
  need.reuse = opt.reuseDeviceData;
  const UploadPlan plan = planUploads(d.Held, need);
  d.Plan = plan;
  d.AllocationsBefore = d.Budget.allocations;
  if (plan.releaseAll)
    d.releaseAll();
  if (plan.layout)
    d.uploadLayout(layout);
  else if (plan.scalars)
    d.uploadScalars(layout);
  if (plan.tf)
    d.uploadTF(tf);
  if (plan.psi)
    d.uploadPsiTable();
  if (plan.releasePsi)
    d.Psi.release();
  if (plan.releaseFar)
    b.Far.release();
  d.Held = Resident{ layout.id.value(), layout.scalarsId.value(), tf.id(), need.psi };

  F.trace.mesh = d.Mesh;
  F.trace.tf = d.TF;
  if (need.psi)
    F.trace.psi = PsiTableView{ d.Psi.data(), kPsiTableCells };

  const std::size_t numExt = layout.compact.boundary.size();
  d.Tiled = kernels::tiledPixels(F.camera.width, F.camera.height);
  b.Visible.reserve(numExt, d.Budget, "visible faces");
  b.Bounds.reserve(numExt, d.Budget, "face bounds");
  b.Areas.reserve(numExt + 1, d.Budget, "face box areas");
  b.Starts.reserve(numExt + 1, d.Budget, "face box starts");
  b.Counts.reserve(numPixels + 1, d.Budget, "entry counts");
  b.Offsets.reserve(numPixels + 1, d.Budget, "entry offsets");
  b.Cursor.reserve(numPixels, d.Budget, "entry cursors");
  b.Rgba.reserve(numPixels, d.Budget, "image");
  b.Depth.reserve(numPixels, d.Budget, "depth image");
  if (opt.image == ImageFormat::Rgba8 && opt.deviceRgba8)
  {
    // The caller's device memory takes the bytes: no 8-bit buffer of our own, no copy.
    checkDeviceRgba8(opt.deviceRgba8, d.Device);
    b.Rgba8.release();
    d.HostRgba8.release();
  }
  else if (opt.image == ImageFormat::Rgba8)
  {
    b.Rgba8.reserve(numPixels, d.Budget, "8-bit image");
    d.HostRgba8.reserve(4 * numPixels);
  }
  else
  {
    b.Rgba8.release();
    d.HostRgba8.release();
  }
  b.Numbers.reserve(3, d.Budget, "counts");
  b.Counters.reserve(1, d.Budget, "counters");
  b.Scratch.reserve(kernels::scratchBytes(numExt, numPixels, d.Tiled), d.Budget, "CUB scratch");
  if (plan.farDepth)
    b.Far.upload(opt.farDepth, numPixels, d.Budget, "opaque depth", s);
  F.farDepth = opt.farDepth ? b.Far.data() : nullptr;
  VFRAY_CUDA_CHECK(cudaEventRecord(d.Start.get(), s));
}

std::size_t CudaRenderer::selectVisible(const FrameParams& F, bool cullFootprint)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  kernels::selectVisible(F.trace.mesh, F.camera, cullFootprint, b.Visible.data(), b.Numbers.data(), b.Scratch.data(),
    b.Scratch.bytes(), d.Stream.get());
  d.NumVisible = d.readCount(b.Numbers.data());
  return d.NumVisible;
}

void CudaRenderer::boundFaces(const FrameParams& F, bool cullFootprint)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  kernels::faceBounds(F.trace.mesh, F.camera, cullFootprint, b.Visible.data(), d.NumVisible, b.Bounds.data(),
    b.Areas.data(), b.Starts.data(), b.Scratch.data(), b.Scratch.bytes(), d.Stream.get());
}

EntryCounts CudaRenderer::countEntries(const FrameParams& F)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  cudaStream_t s = d.Stream.get();
  const std::size_t numPixels = d.NumPixels;
  VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Counts.data(), 0, (numPixels + 1) * sizeof(uint32_t), s));
  VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Cursor.data(), 0, numPixels * sizeof(uint32_t), s));
  VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Counters.data(), 0, sizeof(kernels::Counters), s));
  kernels::countEntries(
    F.trace.mesh, F.camera, b.Visible.data(), b.Bounds.data(), b.Starts.data(), d.NumVisible, b.Counts.data(), s);
  kernels::scanOffsets(b.Counts.data(), b.Offsets.data(), numPixels, b.Scratch.data(), b.Scratch.bytes(), s);
  // The scan's last element is the boxes' total; read with the entry count's sync.
  unsigned long long boxPixels = 0;
  VFRAY_CUDA_CHECK(
    cudaMemcpyAsync(&boxPixels, b.Starts.data() + d.NumVisible, sizeof boxPixels, cudaMemcpyDeviceToHost, s));
  d.NumEntries = d.readCount(b.Offsets.data() + numPixels);
  return { d.NumEntries, std::size_t(boxPixels) };
}

void CudaRenderer::groupEntries(const FrameParams& F)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  b.Segments.release();
  b.Entries.reserve(std::max<std::size_t>(d.NumEntries, 1), d.Budget, "entries");
  b.Active.reserve(d.Tiled, d.Budget, "active pixels");
  kernels::fillEntries(F.trace.mesh, F.camera, b.Visible.data(), b.Bounds.data(), b.Starts.data(), d.NumVisible,
    b.Offsets.data(), b.Cursor.data(), b.Entries.data(), d.Stream.get());
}

void CudaRenderer::tracePixels(const FrameParams& F)
{
  // One thread per pixel with work.
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  cudaStream_t s = d.Stream.get();
  kernels::clearImage(b.Rgba.data(), b.Depth.data(), d.NumPixels, s);
  kernels::selectActivePixels(b.Counts.data(), F.camera.width, F.camera.height, F.eyeTet != kNoTet, b.Active.data(),
    b.Numbers.data() + 1, b.Scratch.data(), b.Scratch.bytes(), s);
  const uint32_t numActive = d.readCount(b.Numbers.data() + 1);
  // The pixels whose rays' layers overlap are listed in Cursor, whose count of entries
  // filled is spent, and traced again only where there are any.
  VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Numbers.data() + 2, 0, sizeof(uint32_t), s));
  kernels::tracePixels(F, b.Active.data(), numActive, b.Offsets.data(), b.Entries.data(), b.Rgba.data(), b.Depth.data(),
    b.Counters.data(), { b.Cursor.data(), b.Numbers.data() + 2 }, s);
  if (numActive)
    kernels::traceOverlaps(F, b.Cursor.data(), d.readCount(b.Numbers.data() + 2), b.Offsets.data(), b.Entries.data(),
      b.Rgba.data(), b.Counters.data(), s);
  kernels::injectedFault(s);
}

void CudaRenderer::traceSegments(const FrameParams& F)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  b.Entries.release();
  b.Active.release();
  b.Segments.reserve(std::max<std::size_t>(d.NumEntries, 1), d.Budget, "segments");
  kernels::traceFaces(F, b.Visible.data(), b.Bounds.data(), d.NumVisible, d.Centre, d.Radius, b.Offsets.data(),
    b.Cursor.data(), b.Segments.data(), b.Counters.data(), d.Stream.get());
  kernels::injectedFault(d.Stream.get());
}

void CudaRenderer::compositeSegments(const FrameParams& F)
{
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  cudaStream_t s = d.Stream.get();
  // As in tracePixels: Cursor, spent on the segments, lists the pixels to trace again.
  VFRAY_CUDA_CHECK(cudaMemsetAsync(b.Numbers.data() + 2, 0, sizeof(uint32_t), s));
  kernels::compositePixels(F, b.Offsets.data(), b.Segments.data(), b.Rgba.data(), b.Depth.data(), b.Counters.data(),
    { b.Cursor.data(), b.Numbers.data() + 2 }, s);
  kernels::traceOverlaps(F, b.Cursor.data(), d.readCount(b.Numbers.data() + 2), b.Offsets.data(), b.Segments.data(),
    b.Rgba.data(), b.Counters.data(), s);
}

void CudaRenderer::awaitTrace()
{
  Impl& d = *P;
  VFRAY_CUDA_CHECK(cudaEventRecord(d.Stop.get(), d.Stream.get()));
  VFRAY_CUDA_CHECK(cudaEventSynchronize(d.Stop.get()));
}

TraceCounts CudaRenderer::finishFrame(const RenderOptions& opt, Image& image)
{
  // Only what the caller asked for comes back; the float image stays on the device until
  // the next frame (keptFloatImage).
  Impl& d = *P;
  Impl::FrameBuffers& b = d.Frame;
  cudaStream_t s = d.Stream.get();
  const std::size_t numPixels = d.NumPixels;
  kernels::Counters counters{};
  const bool eightBit = opt.image == ImageFormat::Rgba8;
  if (eightBit)
  {
    image.rgba.clear();
    image.depth.clear();
    if (opt.deviceRgba8)
      kernels::convertRgba8(b.Rgba.data(), reinterpret_cast<uchar4*>(opt.deviceRgba8), numPixels, s);
    else
    {
      kernels::convertRgba8(b.Rgba.data(), b.Rgba8.data(), numPixels, s);
      VFRAY_CUDA_CHECK(
        cudaMemcpyAsync(d.HostRgba8.data(), b.Rgba8.data(), numPixels * sizeof(uchar4), cudaMemcpyDeviceToHost, s));
    }
  }
  else
  {
    image.rgba.resize(numPixels);
    VFRAY_CUDA_CHECK(
      cudaMemcpyAsync(image.rgba.data(), b.Rgba.data(), numPixels * sizeof(glm::vec4), cudaMemcpyDeviceToHost, s));
    if (opt.depthImage)
    {
      image.depth.resize(numPixels);
      VFRAY_CUDA_CHECK(
        cudaMemcpyAsync(image.depth.data(), b.Depth.data(), numPixels * sizeof(float), cudaMemcpyDeviceToHost, s));
    }
    else
      image.depth.clear();
  }
  VFRAY_CUDA_CHECK(cudaMemcpyAsync(&counters, b.Counters.data(), sizeof counters, cudaMemcpyDeviceToHost, s));
  VFRAY_CUDA_CHECK(cudaStreamSynchronize(s));
  if (eightBit && opt.deviceRgba8)
    image.rgba8OnDevice = true;
  else if (eightBit)
    image.rgba8 = d.HostRgba8.data();
  d.BytesUploaded += d.Plan.totalBytes();
  return { std::size_t(counters.raysHit), std::size_t(counters.tetSteps), std::size_t(counters.truncated) };
}

void CudaRenderer::keptFloatImage(Image& image)
{
  Impl& d = *P;
  cudaStream_t s = d.Stream.get();
  VFRAY_CUDA_CHECK(cudaSetDevice(d.Device));
  VFRAY_CUDA_CHECK(cudaMemcpyAsync(
    image.rgba.data(), d.Frame.Rgba.data(), image.rgba.size() * sizeof(glm::vec4), cudaMemcpyDeviceToHost, s));
  VFRAY_CUDA_CHECK(cudaMemcpyAsync(
    image.depth.data(), d.Frame.Depth.data(), image.depth.size() * sizeof(float), cudaMemcpyDeviceToHost, s));
  VFRAY_CUDA_CHECK(cudaStreamSynchronize(s));
}

FrameCosts CudaRenderer::frameCosts(const FrameParams&) const
{
  const Impl& d = *P;
  float ms = 0.0f;
  VFRAY_CUDA_CHECK(cudaEventElapsedTime(&ms, d.Start.get(), d.Stop.get()));
  FrameCosts c;
  c.meshBytes = d.meshBytes();
  c.frameBytes = d.Frame.bytes();
  c.uploadedBytes = d.Plan.totalBytes();
  c.uploadedMeshBytes = d.Plan.meshBytes;
  c.uploadedScalarBytes = d.Plan.scalarBytes;
  c.uploadedTFBytes = d.Plan.tfBytes;
  c.uploadedOtherBytes = d.Plan.otherBytes;
  c.deviceAllocations = d.Budget.allocations - d.AllocationsBefore;
  c.deviceMilliseconds = ms;
  return c;
}

void CudaRenderer::abandonFrame() noexcept
{
  P->releaseAll();
}

} // namespace vfray
