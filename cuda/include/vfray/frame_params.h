// A frame's per-ray parameters (FrameParams, what every per-pixel stage reads) and
// their set-up on the host from the layout, transfer function, camera and options,
// the same for every backend (frame_params.cpp).
#pragma once

#include "vfray/camera.h"
#include "vfray/transfer_function.h"
#include "vfray/traverse.h"

namespace vfray
{

struct RenderOptions;

/// Everything the per-pixel stage reads.
struct FrameParams
{
  TraceParams trace;
  Camera camera;
  const float* farDepth = nullptr; ///< per pixel t of opaque geometry, or null
  int eyeTet = -1;                 ///< perspective camera inside the mesh: the tet holding the eye
  float eyeScalar = 0.0f;
  bool specialise = true; ///< launchers: the frame's FrameSpec, or else the Unspecialised one
};
static_assert(std::is_trivially_copyable_v<FrameParams>);

/// What the launchers specialise a frame on.
inline FrameFeatures frameFeatures(const FrameParams& F)
{
  return { F.camera.parallel, F.trace.depth, F.trace.stopAlpha <= 1.0f, F.trace.mesh.cellScalars != nullptr };
}

/// Calls f(S{}) with the FrameSpec the frame runs: its mode and features (or the
/// Unspecialised one of its mode).
template <class F>
void withFrameSpec(const FrameParams& P, F&& f)
{
  withIntegrationMode(
    P.trace.integration, [&](auto mode) { withFrameSpec<decltype(mode)::value>(frameFeatures(P), P.specialise, f); });
}

/// Locates the tet holding a point (the smallest id if several share it), or -1;
/// gives the interpolated scalar there.
int locatePoint(const Layout& layout, const glm::vec3& p, float& scalar);

/// What every backend's frame starts from: the options checked (Error for a bad early
/// termination threshold), the per-ray parameters over the host layout and table, and
/// the tet holding a perspective eye inside the mesh. A device backend swaps in its own
/// views of the mesh, table and far depth.
FrameParams frameParams(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options);

} // namespace vfray
