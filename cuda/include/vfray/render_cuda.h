// The CUDA backend: the paper's three kernels on the device. It keeps the layout and
// the transfer function on the device and uploads them again only when their identity
// changes, so camera-only frames move no mesh bytes.
#pragma once

#include "vfray/render.h"

#include <memory>

namespace vfray
{

class CudaRenderer
{
public:
  /// Throws DeviceError when the build has no CUDA backend or device `device` cannot be
  /// used (see cudaUsable).
  explicit CudaRenderer(int device = 0);
  ~CudaRenderer();
  CudaRenderer(CudaRenderer&&) noexcept;
  CudaRenderer& operator=(CudaRenderer&&) noexcept;

  /// Throws DeviceError for device failures (out of memory included: the mesh is then
  /// released from the device) and Error for bad options.
  void render(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options,
    Image& image, RenderStats* stats = nullptr);

  /// Layout uploads and host-to-device bytes since construction.
  std::size_t layoutUploads() const;
  std::size_t bytesUploaded() const;
  /// Device memory the backend holds now (mesh and frame buffers).
  std::size_t deviceBytes() const;

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};

} // namespace vfray
