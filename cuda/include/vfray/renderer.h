// One renderer for every backend: the user sets a Backend, the frame says which one ran.
// Auto takes CUDA where a usable device exists and falls back to OpenMP, with the reason
// kept, when there is none or a frame fails on the device (out of memory, say).
#pragma once

#include "vfray/frame_pipeline.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace vfray
{

/// Frames Auto draws on its fallback, after a device failure other than memory, before it
/// tries the device again on the same layout.
constexpr uint32_t kDeviceRetryFrames = 32;

class Renderer
{
public:
  explicit Renderer(Backend backend = Backend::Auto);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  void setBackend(Backend backend);
  Backend backend() const { return Requested; }
  /// The backend of the last frame (before any: what the next one will try).
  Backend activeBackend() const { return Active; }
  /// Why Auto ran OpenMP (empty when it did not need to).
  const std::string& fallbackReason() const { return Reason; }
  /// The CUDA device of the last frame where the CUDA backend drew it (the options'
  /// cudaDevice), else -1.
  int activeDevice() const
  {
    return Active == Backend::CUDA && Backends[std::size_t(Backend::CUDA)] ? MadeOnDevice : -1;
  }

  /// As FrameBackend::render, on the device RenderOptions::cudaDevice names (the CUDA
  /// backend is made again where it changes). With Backend::CUDA a device failure throws DeviceError;
  /// with Auto it falls back to OpenMP for this frame, and tries the device again: every
  /// frame after a DeviceMemoryError (memory may be free now), and after any other
  /// failure on the next layout or kDeviceRetryFrames frames later.
  void render(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options, Image& image,
    RenderStats* stats = nullptr);
  /// The same from the camera's description, which keeps the precision of an eye far from
  /// the origin (see localCamera).
  void render(const Layout& layout, const TFTable& tf, const CameraDesc& camera, const RenderOptions& options,
    Image& image, RenderStats* stats = nullptr);

  /// Since construction (0 on OpenMP): layout uploads, scalars-only uploads, bytes moved
  /// to the device and device allocations. A switch to one backend drops the others (the
  /// CUDA backend on a switch to OpenMP) and with them these counts.
  std::size_t layoutUploads() const;
  std::size_t scalarUploads() const;
  std::size_t bytesUploaded() const;
  std::size_t deviceAllocations() const;
  /// The mesh arrays the device holds now (empty on OpenMP).
  std::vector<HeldArray> heldArrays() const;

  /// The float image of the last frame when it was an ImageFormat::Rgba8 frame, from the
  /// backend that rendered it (FrameBackend::floatImage; the CUDA backend copies it back
  /// from the device now). Throws Error otherwise.
  void floatImage(Image& image);

private:
  /// `camera` in the layout's frame.
  void renderLocal(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options,
    Image& image, RenderStats* stats);

  Backend Requested;
  Backend Active;
  std::string Reason;
  /// Indexed by Backend (kBackends; Auto's row unused), each made on first use.
  std::array<std::unique_ptr<FrameBackend>, kBackends.size()> Backends;
  /// Auto: per backend, the layout it could not take and the frames left before it is
  /// tried again on that layout.
  std::array<uint64_t, kBackends.size()> FailedLayout{};
  std::array<uint32_t, kBackends.size()> RetryIn{};
  int MadeOnDevice = -1; ///< the device the CUDA backend was made on
};

} // namespace vfray
