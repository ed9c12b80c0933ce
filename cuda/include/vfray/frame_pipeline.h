// One frame, written once for every backend: stage 1 (visible faces), 2 (their screen
// bounds), 3a and 3b (entries grouped by pixel) and 3c (trace: the pixel schedule, or the
// face schedule's segments and their composite), and the frame's RenderStats. A backend
// implements only the stages (FrameBackend), as a launcher runs the shared per-face and
// per-pixel code of frame.h on CPU threads or on a device.
#pragma once

#include "vfray/frame_params.h"
#include "vfray/render_options.h"

#include <cstddef>
#include <vector>

namespace vfray
{

/// One array a backend holds for the mesh, and its bytes.
struct HeldArray
{
  const char* name;
  std::size_t bytes;
};

/// Stage 3a's totals. The boxes' pixels come with the entries: a device reads both after
/// one synchronisation.
struct EntryCounts
{
  std::size_t entries = 0;
  std::size_t boxPixels = 0;
};

/// Stage 3c's totals, all rays.
struct TraceCounts
{
  std::size_t raysHit = 0;
  std::size_t tetSteps = 0;
  std::size_t truncatedRays = 0;
};

/// What a frame cost the backend: RenderStats' fields of the same names.
struct FrameCosts
{
  std::size_t frameBytes = 0;
  std::size_t meshBytes = 0;
  std::size_t uploadedBytes = 0;
  std::size_t uploadedMeshBytes = 0;
  std::size_t uploadedScalarBytes = 0;
  std::size_t uploadedTFBytes = 0;
  std::size_t uploadedOtherBytes = 0;
  std::size_t deviceAllocations = 0;
  double deviceMilliseconds = 0.0;
};

class FrameBackend;

/// Renders a frame with `backend`'s stages, `camera` in the layout's frame
/// (localCamera); throws Error for bad options or a frame the backend cannot take, and
/// DeviceError for a device failure (after abandonFrame).
void runFrame(FrameBackend& backend, const Layout& layout, const TFTable& tf, const Camera& camera,
  const RenderOptions& options, Image& image, RenderStats* stats = nullptr);

/// A backend: its stages of a frame, run by runFrame in order, and what it holds across
/// frames. The stages keep their buffers between frames; each reads what the earlier ones
/// of the same frame left.
class FrameBackend
{
public:
  virtual ~FrameBackend() = default;

  /// A frame of the world camera `camera` (its description keeps a far eye's precision).
  void render(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options, Image& image,
    RenderStats* stats = nullptr)
  {
    runFrame(*this, layout, tf, localCamera(layout.frame, camera), options, image, stats);
  }
  void render(const Layout& layout, const TFTable& tf, const CameraDesc& camera, const RenderOptions& options,
    Image& image, RenderStats* stats = nullptr)
  {
    runFrame(*this, layout, tf, localCamera(layout.frame, camera), options, image, stats);
  }

  /// Since construction (0 where nothing moves to a device): layout uploads, scalars-only
  /// uploads, host-to-device bytes and device allocations.
  virtual std::size_t layoutUploads() const { return 0; }
  virtual std::size_t scalarUploads() const { return 0; }
  virtual std::size_t bytesUploaded() const { return 0; }
  virtual std::size_t deviceAllocations() const { return 0; }
  /// Device memory held now.
  virtual std::size_t deviceBytes() const { return 0; }
  /// The mesh arrays a device holds now, those of 0 bytes left out.
  virtual std::vector<HeldArray> heldArrays() const { return {}; }

  /// The float image of the last frame when it was an ImageFormat::Rgba8 frame, which the
  /// backend keeps until its next frame (CUDA: on the device, copied back here): `image`
  /// gets its size, rgba and depth, as a Float frame with depthImage would have. Throws
  /// Error when the last frame was not an Rgba8 frame (a Float frame's image is its
  /// caller's already) or failed, or before any frame.
  void floatImage(Image& image);

protected:
  friend void runFrame(
    FrameBackend&, const Layout&, const TFTable&, const Camera&, const RenderOptions&, Image&, RenderStats*);

  /// What ran (RenderStats::backend).
  virtual Backend kind() const = 0;
  /// Before anything else: Error for a frame this backend cannot take (its image size).
  virtual void checkFrame(const Layout& layout, const Camera& camera) const = 0;
  /// Mesh, table and buffers made ready; F's views pointed at the backend's copies.
  virtual void beginFrame(const Layout& layout, const TFTable& tf, const RenderOptions& options, FrameParams& F) = 0;
  /// Stage 1: the boundary faces rays may enter through; gives their count.
  virtual std::size_t selectVisible(const FrameParams& F, bool cullFootprint) = 0;
  /// Stage 2: each visible face's screen box.
  virtual void boundFaces(const FrameParams& F, bool cullFootprint) = 0;
  /// Stage 3a: each pixel's entries counted, and where they start.
  virtual EntryCounts countEntries(const FrameParams& F) = 0;
  /// Pixel schedule: stage 3b, the entries at their pixels; 3c, each pixel traced into
  /// the backend's own float image (host or device memory).
  virtual void groupEntries(const FrameParams& F) = 0;
  virtual void tracePixels(const FrameParams& F) = 0;
  /// Face schedule, stage 3c: each visible face's entries traced into segments at their
  /// pixels, then each pixel's segments composited into the backend's float image.
  virtual void traceSegments(const FrameParams& F) = 0;
  virtual void compositeSegments(const FrameParams& F) = 0;
  /// Stage 3 done: a device backend waits for its kernels (so what finishFrame takes is
  /// the image's alone).
  virtual void awaitTrace() {}
  /// The image on the host in the format `options` ask for (ImageFormat, depthImage),
  /// `image` sized by runFrame; stage 3c's totals. After an Rgba8 frame the float image
  /// stays with the backend until its next frame (keptFloatImage).
  virtual TraceCounts finishFrame(const RenderOptions& options, Image& image) = 0;
  /// After finishFrame, for RenderStats.
  virtual FrameCosts frameCosts(const FrameParams& F) const = 0;
  /// After a DeviceError: nothing half-made kept, the device memory given back.
  virtual void abandonFrame() noexcept {}
  /// The float image kept from the last (Rgba8) frame into image.rgba and image.depth,
  /// sized by floatImage.
  virtual void keptFloatImage(Image& image) = 0;

private:
  /// Set by runFrame: the last frame was an Rgba8 frame that succeeded, of this size.
  bool FloatKept = false;
  int KeptWidth = 0, KeptHeight = 0;
};

} // namespace vfray
