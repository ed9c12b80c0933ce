// The renderer that picks a backend per frame, and the one list of the backends that
// run frames.
#include "vfray/renderer.h"

#include "vfray/backend_cuda.h"
#include "vfray/backend_openmp.h"

namespace vfray
{

namespace
{
struct BackendMaker
{
  Backend backend;
  std::unique_ptr<FrameBackend> (*make)(const RenderOptions& options);
};

/// Every backend that runs frames, in the order Auto tries them. The last is Auto's
/// fallback: it must not fail with a DeviceError.
const BackendMaker kMakers[] = {
  { Backend::CUDA,
    [](const RenderOptions& o) -> std::unique_ptr<FrameBackend> {
      return std::make_unique<CudaRenderer>(o.cudaDevice);
    } },
  { Backend::OpenMP,
    [](const RenderOptions&) -> std::unique_ptr<FrameBackend> { return std::make_unique<OpenMPRenderer>(); } },
};
constexpr std::size_t kNumMakers = sizeof(kMakers) / sizeof(kMakers[0]);

std::size_t slot(Backend b)
{
  return static_cast<std::size_t>(b);
}

/// A count summed over the backends made so far.
template <class Backends>
std::size_t total(const Backends& backends, std::size_t (FrameBackend::*count)() const)
{
  std::size_t n = 0;
  for (const auto& b : backends)
    n += b ? ((*b).*count)() : 0;
  return n;
}

/// What a request runs first.
Backend firstTried(Backend requested)
{
  return requested == Backend::Auto ? kMakers[0].backend : requested;
}
} // namespace

Renderer::Renderer(Backend backend)
  : Requested(backend)
  , Active(firstTried(backend))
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
  Active = firstTried(backend);
  Reason.clear();
  FailedLayout.fill(0);
  RetryIn.fill(0);
  if (backend != Backend::Auto)
    for (std::size_t k = 0; k < Backends.size(); ++k)
      if (k != slot(backend))
        Backends[k].reset(); // gives a device's memory back
}

void Renderer::render(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options,
  Image& image, RenderStats* stats)
{
  renderLocal(layout, tf, localCamera(layout.frame, camera), options, image, stats);
}

void Renderer::render(const Layout& layout, const TFTable& tf, const CameraDesc& camera, const RenderOptions& options,
  Image& image, RenderStats* stats)
{
  renderLocal(layout, tf, localCamera(layout.frame, camera), options, image, stats);
}

void Renderer::renderLocal(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options,
  Image& image, RenderStats* stats)
{
  for (std::size_t k = 0; k < kNumMakers; ++k)
  {
    const BackendMaker& maker = kMakers[k];
    const std::size_t i = slot(maker.backend);
    const bool fallback = k + 1 == kNumMakers;
    if (Requested != Backend::Auto && maker.backend != Requested)
      continue;
    if (Requested == Backend::Auto && !fallback && FailedLayout[i] == layout.id.value() && RetryIn[i] > 0)
    {
      --RetryIn[i];
      continue;
    }
    // A backend on another device than the one asked for is made again on that one.
    if (maker.backend == Backend::CUDA && Backends[i] && MadeOnDevice != options.cudaDevice)
    {
      Backends[i].reset();
      FailedLayout[i] = 0;
      RetryIn[i] = 0;
    }
    try
    {
      if (!Backends[i])
      {
        Backends[i] = maker.make(options);
        if (maker.backend == Backend::CUDA)
          MadeOnDevice = options.cudaDevice;
      }
      if (fallback)
        Active = maker.backend;
      runFrame(*Backends[i], layout, tf, camera, options, image, stats);
      if (!fallback)
      {
        Active = maker.backend;
        Reason.clear();
      }
      return;
    }
    catch (const DeviceError& e)
    {
      if (Requested != Backend::Auto || fallback)
        throw;
      Reason = e.what();
      // The backend gives back all device memory of a failed frame itself. A shortage of
      // memory is found before anything is allocated, so the next frame asks again; any
      // other failure (a failed launch, a device that could not be opened) is tried
      // again with the next layout or after kDeviceRetryFrames frames.
      const bool memory = dynamic_cast<const DeviceMemoryError*>(&e) != nullptr;
      FailedLayout[i] = memory ? 0 : layout.id.value();
      RetryIn[i] = memory ? 0 : kDeviceRetryFrames;
    }
  }
  throw Error("render: no backend for " + std::string(backendName(Requested)));
}

std::size_t Renderer::layoutUploads() const
{
  return total(Backends, &FrameBackend::layoutUploads);
}

std::size_t Renderer::scalarUploads() const
{
  return total(Backends, &FrameBackend::scalarUploads);
}

std::size_t Renderer::bytesUploaded() const
{
  return total(Backends, &FrameBackend::bytesUploaded);
}

std::size_t Renderer::deviceAllocations() const
{
  return total(Backends, &FrameBackend::deviceAllocations);
}

void Renderer::floatImage(Image& image)
{
  const std::unique_ptr<FrameBackend>& b = Backends[slot(Active)];
  if (!b)
    throw Error("no float image kept: nothing was rendered");
  b->floatImage(image);
}

std::vector<HeldArray> Renderer::heldArrays() const
{
  std::vector<HeldArray> all;
  for (const auto& b : Backends)
    if (b)
    {
      const std::vector<HeldArray> held = b->heldArrays();
      all.insert(all.end(), held.begin(), held.end());
    }
  return all;
}

} // namespace vfray
