// What a frame is asked for and gives back, the same for every backend: its options,
// the output image and the counters of what it did.
#pragma once

#include "vfray/backend.h"
#include "vfray/integration_mode.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vfray
{

/// What a frame gives back on the host (RenderOptions::image, Image).
enum class ImageFormat
{
  /// The premultiplied float image (Image::rgba) and, with RenderOptions::depthImage, the
  /// depth of the first hit (Image::depth).
  Float,
  /// The same image rounded to 8 bits a channel (Image::rgba8) and nothing else: what an
  /// 8-bit framebuffer shows, a quarter of the bytes to bring back. The float image stays
  /// with the backend until its next frame (Renderer::floatImage).
  Rgba8
};

/// Every image format, in the order of its value.
inline constexpr EnumTable<ImageFormat, 2> kImageFormats{ {
  { ImageFormat::Float, "float", "Float", "Float" },
  { ImageFormat::Rgba8, "rgba8", "RGBA8", "RGBA8" },
} };
static_assert(indexedByValue(kImageFormats), "kImageFormats lists the formats in the order of their values");

struct RenderOptions
{
  /// Opacity at which a ray stops (early ray termination); 1 disables it.
  float earlyTermination = 0.999f;
  /// Tet visits per ray; 0: twice the tet count plus 64 (a line crosses a convex cell
  /// once, so only a broken mesh reaches the bound).
  uint32_t maxStepsPerRay = 0;
  /// How each segment is integrated (integration_mode.h; bounds in cuda/README.md).
  IntegrationMode integration = IntegrationMode::Exact;
  /// Segments whose scalars meet only zero opacity are traversed but not integrated
  /// (the image is the same up to float rounding); off: every segment is integrated.
  bool skipTransparent = true;
  /// Only pixels inside the mesh's footprint on the screen do work: faces wholly behind
  /// the eye or beside the view are culled in stage 1, and a face reaching behind a
  /// perspective eye is bounded by the pixels that can see it (the image is the same);
  /// off: such faces are kept, and get the whole screen as their box.
  bool cullFootprint = true;
  /// Run the per-ray code compiled for this frame's mode and features (frame_spec.h);
  /// off: the one that tests every feature at run time (what tests and benchmarks
  /// compare the specialisations with). The image is the same up to float rounding.
  bool specialise = true;
  /// OpenMP threads; 0: OpenMP's default.
  int numThreads = 0;
  /// OpenMP backend, pixel schedule: rays traced in packets of SIMD lanes
  /// (cuda/src/trace_packets.h); off: one ray at a time. The image is the same bit for
  /// bit. A frame whose eye is inside the mesh runs one ray at a time either way.
  bool packets = true;
  /// Per pixel, distance t along the ray to opaque geometry (width * height values), or
  /// null: rays stop there.
  const float* farDepth = nullptr;
  /// CUDA backend: stage 3's schedule, the device, and a cap on the device memory it may
  /// take (0: what the device has free).
  Schedule schedule = Schedule::Pixel;
  int cudaDevice = 0;
  std::size_t deviceMemoryLimit = 0;
  /// CUDA backend: keep the mesh, scalars, tables and buffers on the device between
  /// frames and move only what changed (residency.h). Off: the naive way, everything
  /// released, reallocated and uploaded every frame (to time the difference).
  bool reuseDeviceData = true;
  /// The image the frame gives back (ImageFormat); Float by default.
  ImageFormat image = ImageFormat::Float;
  /// Float frames: Image::depth filled too; off, it is left empty (and the CUDA backend
  /// copies back 16 bytes a pixel instead of 20).
  bool depthImage = true;
  /// CUDA backend, Rgba8 frames: memory of the device cudaDevice names, 4 * width *
  /// height bytes aligned to 4, that the 8-bit image is written to instead of being
  /// copied to the host (a display's buffer mapped for CUDA, say); Image::rgba8 is then
  /// null and Image::rgba8OnDevice true. Other backends, and Float frames, leave it
  /// unused. Anything but such device memory is refused with an Error.
  std::uint8_t* deviceRgba8 = nullptr;
};

/// A frame's image, row 0 at the bottom, in the format RenderOptions::image asked for.
struct Image
{
  int width = 0;
  int height = 0;
  /// Float frames: premultiplied RGBA, width * height pixels; empty otherwise.
  std::vector<glm::vec4> rgba;
  /// Float frames with RenderOptions::depthImage: the depth t of the first hit
  /// (+infinity where none); empty otherwise.
  std::vector<float> depth;
  /// Rgba8 frames: width * height pixels of 4 bytes (R, G, B, A), each channel the float
  /// image's rounded to 8 bits (toUnorm8, rgba8.h); null otherwise. The memory is the
  /// backend's (pinned host memory on CUDA), valid until the backend's next frame.
  const std::uint8_t* rgba8 = nullptr;
  /// Rgba8 frames: the bytes went to RenderOptions::deviceRgba8 (the CUDA backend ran),
  /// not to rgba8.
  bool rgba8OnDevice = false;
};

struct RenderStats
{
  std::size_t visibleFaces = 0;  ///< boundary faces stage 1 keeps
  std::size_t boxPixels = 0;     ///< pixels of the visible faces' boxes: stage 3a's entry tests
  std::size_t entries = 0;       ///< ray entries into the mesh (pixels inside visible faces)
  std::size_t raysHit = 0;       ///< pixels whose ray met the mesh
  std::size_t tetSteps = 0;      ///< tet visits, all rays
  std::size_t truncatedRays = 0; ///< rays stopped by the step bound (a broken mesh)
  /// Per-frame working memory the backend holds after the frame (entries, per-pixel
  /// lists, image, opaque depth; CUDA: every device buffer that is not meshBytes').
  std::size_t frameBytes = 0;
  /// The layout, transfer function and (CUDA, when held) Psi table as the backend holds
  /// them: on the device, the arrays this scene renders, at their buffers' capacity.
  std::size_t meshBytes = 0;
  /// Host to device bytes this frame (CUDA; 0 on OpenMP): the total and its parts.
  std::size_t uploadedBytes = 0;
  std::size_t uploadedMeshBytes = 0;   ///< a new layout, its scalars included
  std::size_t uploadedScalarBytes = 0; ///< new scalars alone (updateScalars)
  std::size_t uploadedTFBytes = 0;     ///< the transfer function's table
  std::size_t uploadedOtherBytes = 0;  ///< opaque depth and Psi table
  std::size_t deviceAllocations = 0;   ///< cudaMalloc calls this frame (CUDA)
  bool eyeInside = false;
  Backend backend = Backend::OpenMP; ///< what ran
  double milliseconds = 0.0;         ///< the whole call, image on the host
  double deviceMilliseconds = 0.0;   ///< CUDA: stages 1 to 3 on the device (events)
  /// Of milliseconds, the image brought into the format asked for and to the host once
  /// stage 3 is done: on CUDA the copy back (and the 8-bit conversion); on OpenMP the
  /// 8-bit conversion (0 for Float frames, already on the host).
  double copyBackMilliseconds = 0.0;
};

} // namespace vfray
