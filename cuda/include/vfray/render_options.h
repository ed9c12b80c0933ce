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
};

/// Premultiplied RGBA and the depth t of the first hit (+infinity where none); row 0 at
/// the bottom.
struct Image
{
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> rgba;
  std::vector<float> depth;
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
};

} // namespace vfray
