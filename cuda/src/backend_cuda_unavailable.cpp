// The CUDA backend of a build without nvcc: it reports itself unusable, so Auto runs
// OpenMP and an explicit CUDA request gets a clear error. No object is ever made, so
// its stages are never run.
#include "vfray/backend_cuda.h"

namespace vfray
{

namespace
{
const char* kNoCuda = "this build has no CUDA backend (nvcc was not found when it was configured)";

[[noreturn]] void noCuda()
{
  throw DeviceError(std::string("CUDA backend: ") + kNoCuda);
}
} // namespace

bool cudaUsable(int, std::string* reason, std::string*)
{
  if (reason)
    *reason = kNoCuda;
  return false;
}

int cudaDeviceCount()
{
  return 0;
}

struct CudaRenderer::Impl
{
};

CudaRenderer::CudaRenderer(int)
{
  noCuda();
}
CudaRenderer::~CudaRenderer() = default;
CudaRenderer::CudaRenderer(CudaRenderer&&) noexcept = default;
CudaRenderer& CudaRenderer::operator=(CudaRenderer&&) noexcept = default;

std::size_t CudaRenderer::layoutUploads() const
{
  return 0;
}
std::size_t CudaRenderer::bytesUploaded() const
{
  return 0;
}
std::size_t CudaRenderer::scalarUploads() const
{
  return 0;
}
std::size_t CudaRenderer::deviceAllocations() const
{
  return 0;
}
std::size_t CudaRenderer::deviceBytes() const
{
  return 0;
}
std::vector<HeldArray> CudaRenderer::heldArrays() const
{
  return {};
}

void CudaRenderer::checkFrame(const Layout&, const Camera&) const
{
  noCuda();
}
void CudaRenderer::beginFrame(const Layout&, const TFTable&, const RenderOptions&, FrameParams&)
{
  noCuda();
}
std::size_t CudaRenderer::selectVisible(const FrameParams&, bool)
{
  noCuda();
}
void CudaRenderer::boundFaces(const FrameParams&, bool)
{
  noCuda();
}
EntryCounts CudaRenderer::countEntries(const FrameParams&)
{
  noCuda();
}
void CudaRenderer::groupEntries(const FrameParams&)
{
  noCuda();
}
void CudaRenderer::tracePixels(const FrameParams&)
{
  noCuda();
}
void CudaRenderer::traceSegments(const FrameParams&)
{
  noCuda();
}
void CudaRenderer::compositeSegments(const FrameParams&)
{
  noCuda();
}
void CudaRenderer::awaitTrace()
{
  noCuda();
}
TraceCounts CudaRenderer::finishFrame(const RenderOptions&, Image&)
{
  noCuda();
}
FrameCosts CudaRenderer::frameCosts(const FrameParams&) const
{
  noCuda();
}
void CudaRenderer::abandonFrame() noexcept {}
void CudaRenderer::keptFloatImage(Image&)
{
  noCuda();
}

} // namespace vfray
