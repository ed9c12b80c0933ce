// The CUDA backend of a build without nvcc: it reports itself unusable, so Auto runs
// OpenMP and an explicit CUDA request gets a clear error.
#include "vfray/render_cuda.h"

namespace vfray
{

namespace
{
const char* kNoCuda = "this build has no CUDA backend (nvcc was not found when it was configured)";
}

bool cudaUsable(int, std::string* reason, std::string*)
{
  if (reason)
    *reason = kNoCuda;
  return false;
}

struct CudaRenderer::Impl
{
};

CudaRenderer::CudaRenderer(int)
{
  throw DeviceError(std::string("CUDA backend: ") + kNoCuda);
}
CudaRenderer::~CudaRenderer() = default;
CudaRenderer::CudaRenderer(CudaRenderer&&) noexcept = default;
CudaRenderer& CudaRenderer::operator=(CudaRenderer&&) noexcept = default;

void CudaRenderer::render(const Layout&, const TFTable&, const Camera&, const RenderOptions&, Image&, RenderStats*)
{
  throw DeviceError(std::string("CUDA backend: ") + kNoCuda);
}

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

} // namespace vfray
