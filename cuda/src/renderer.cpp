// The renderer that picks a backend per frame.
#include "vfray/renderer.h"

namespace vfray
{

Renderer::Renderer(Backend backend)
  : Requested(backend)
  , Active(backend == Backend::OpenMP ? Backend::OpenMP : Backend::CUDA)
{
}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::setBackend(Backend backend)
{
  if (backend == Requested)
    return;
  Requested = backend;
  Active = backend == Backend::OpenMP ? Backend::OpenMP : Backend::CUDA;
  Reason.clear();
  FailedLayout = 0;
  if (backend == Backend::OpenMP)
    Cuda.reset(); // gives the device memory back
}

void Renderer::render(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options,
  Image& image, RenderStats* stats)
{
  if (Requested != Backend::OpenMP && !(Requested == Backend::Auto && FailedLayout == layout.id.value()))
  {
    try
    {
      if (!Cuda)
        Cuda = std::make_unique<CudaRenderer>(options.cudaDevice);
      Cuda->render(layout, tf, camera, options, image, stats);
      Active = Backend::CUDA;
      Reason.clear();
      return;
    }
    catch (const DeviceError& e)
    {
      if (Requested == Backend::CUDA)
        throw;
      Reason = e.what();
      // The CUDA backend gives back all device memory of a failed frame itself; the next
      // layout tries the device again (and a device that could not be opened, again to
      // open it).
      FailedLayout = layout.id.value();
    }
  }
  Active = Backend::OpenMP;
  OpenMP.render(layout, tf, camera, options, image, stats);
}

std::size_t Renderer::layoutUploads() const
{
  return Cuda ? Cuda->layoutUploads() : 0;
}

std::size_t Renderer::scalarUploads() const
{
  return Cuda ? Cuda->scalarUploads() : 0;
}

std::size_t Renderer::bytesUploaded() const
{
  return Cuda ? Cuda->bytesUploaded() : 0;
}

std::size_t Renderer::deviceAllocations() const
{
  return Cuda ? Cuda->deviceAllocations() : 0;
}

std::vector<HeldArray> Renderer::heldArrays() const
{
  return Cuda ? Cuda->heldArrays() : std::vector<HeldArray>{};
}

} // namespace vfray
