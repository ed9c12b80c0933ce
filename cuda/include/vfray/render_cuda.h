// The CUDA backend: the paper's three kernels on the device. It keeps the layout, its
// scalars and the transfer function on the device and uploads each again only when its
// identity changes (residency.h), so camera-only frames move no mesh bytes, new scalars
// move only the scalars, and a new mesh of about the same size reuses the buffers.
#pragma once

#include "vfray/render.h"

#include <memory>
#include <vector>

namespace vfray
{

/// One array a backend holds for the mesh, and its bytes.
struct HeldArray
{
  const char* name;
  std::size_t bytes;
};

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

  /// Since construction: layout uploads, scalars-only uploads, host-to-device bytes and
  /// device allocations (cudaMalloc calls).
  std::size_t layoutUploads() const;
  std::size_t scalarUploads() const;
  std::size_t bytesUploaded() const;
  std::size_t deviceAllocations() const;
  /// Device memory the backend holds now (mesh and frame buffers).
  std::size_t deviceBytes() const;
  /// The mesh arrays, transfer function and Psi table held now, those of 0 bytes left out.
  std::vector<HeldArray> heldArrays() const;

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};

} // namespace vfray
