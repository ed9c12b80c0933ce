// The CUDA backend: the frame's stages as kernels on the device (backend_cuda.cu;
// backend_cuda_unavailable.cpp in a build without nvcc). It keeps the layout, its
// scalars and the transfer function on the device and uploads each again only when its
// identity changes (residency.h), so camera-only frames move no mesh bytes, new scalars
// move only the scalars, and a new mesh of about the same size reuses the buffers.
#pragma once

#include "vfray/frame_pipeline.h"

#include <memory>
#include <string>
#include <vector>

namespace vfray
{

/// Whether this build has the CUDA backend and a usable device `device` exists; if not,
/// `reason` says why. Never throws.
bool cudaUsable(int device, std::string* reason, std::string* name = nullptr);

/// The CUDA devices this process sees (0 in a build without CUDA, without a driver or a
/// device). Never throws.
int cudaDeviceCount();

class CudaRenderer : public FrameBackend
{
public:
  /// Throws DeviceError when the build has no CUDA backend or device `device` cannot be
  /// used (see cudaUsable).
  explicit CudaRenderer(int device = 0);
  ~CudaRenderer() override;
  CudaRenderer(CudaRenderer&&) noexcept;
  CudaRenderer& operator=(CudaRenderer&&) noexcept;

  // render() (FrameBackend's) throws DeviceError for device failures (out of memory
  // included: the mesh is then released from the device) and Error for bad options.

  /// Since construction: layout uploads, scalars-only uploads, host-to-device bytes and
  /// device allocations (cudaMalloc calls).
  std::size_t layoutUploads() const override;
  std::size_t scalarUploads() const override;
  std::size_t bytesUploaded() const override;
  std::size_t deviceAllocations() const override;
  /// Device memory the backend holds now (mesh and frame buffers).
  std::size_t deviceBytes() const override;
  /// The mesh arrays, transfer function and Psi table held now, those of 0 bytes left out.
  std::vector<HeldArray> heldArrays() const override;

private:
  Backend kind() const override { return Backend::CUDA; }
  void checkFrame(const Layout& layout, const Camera& camera) const override;
  void beginFrame(const Layout& layout, const TFTable& tf, const RenderOptions& options, FrameParams& F) override;
  std::size_t selectVisible(const FrameParams& F, bool cullFootprint) override;
  void boundFaces(const FrameParams& F, bool cullFootprint) override;
  EntryCounts countEntries(const FrameParams& F) override;
  void groupEntries(const FrameParams& F) override;
  void tracePixels(const FrameParams& F) override;
  void traceSegments(const FrameParams& F) override;
  void compositeSegments(const FrameParams& F) override;
  void awaitTrace() override;
  TraceCounts finishFrame(const RenderOptions& options, Image& image) override;
  FrameCosts frameCosts(const FrameParams& F) const override;
  void abandonFrame() noexcept override;
  void keptFloatImage(Image& image) override;

  struct Impl;
  std::unique_ptr<Impl> P;
};

} // namespace vfray
