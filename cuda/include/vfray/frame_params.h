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

/// Tets of an eye's star that a frame holds (an eye on a vertex of more tets than this
/// loses the rays that start in the others).
constexpr int kEyeStar = 64;

/// Everything the per-pixel stage reads.
struct FrameParams
{
  TraceParams trace;
  Camera camera;                   ///< in the layout's frame (localCamera)
  const float* farDepth = nullptr; ///< per pixel t of opaque geometry (world lengths), or null
  uint32_t eyeTet = kNoTet;        ///< perspective camera inside the mesh: the tet holding the eye
  glm::ivec4 eyeIds{ 0 };          ///< its vertex ids (the host's tetList), which rays start from
  float eyeScalar = 0.0f;
  /// An eye on a vertex, edge or face lies in every tet of its star: each ray starts in
  /// the one it goes into, the one holding the point eyeStep along it (eyeTetOf). Empty
  /// for an eye inside one tet.
  uint32_t eyeStar[kEyeStar] = {};
  glm::ivec4 eyeStarIds[kEyeStar] = {}; ///< their vertex ids
  float eyeStarScalars[kEyeStar] = {};  ///< the scalar at the eye in each
  int eyeStarCount = 0;
  float eyeStep = 0.0f;
  bool specialise = true; ///< launchers: the frame's FrameSpec, or else the Unspecialised one
};
static_assert(std::is_trivially_copyable_v<FrameParams>);
static_assert(sizeof(FrameParams) <= 2048, "a kernel argument: CUDA takes 4 KB of them in all");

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

/// A camera in world coordinates moved into the layout's frame (LayoutFrame): the eye
/// moved and scaled, a parallel camera's pixel size scaled, the directions as they are.
/// Exact where the frame's origin is 0.
Camera localCamera(const LayoutFrame& frame, const Camera& world);
/// The same from the camera's description, in double precision: the eye keeps the
/// precision of the mesh's size for a mesh far from the origin, as its points do.
Camera localCamera(const LayoutFrame& frame, const CameraDesc& world);

/// Locates the tet holding a point, in the layout's frame (the smallest id if several share it; else the one
/// it is inside of to 1e-5 of the barycentric coordinates), or kNoTet; gives the
/// interpolated scalar there, and in `margin` the point's least barycentric coordinate
/// in that tet (0 on its boundary).
uint32_t locatePoint(const Layout& layout, const glm::vec3& p, float& scalar, double* margin = nullptr);

/// What every backend's frame starts from: the options checked (Error for a bad early
/// termination threshold), the per-ray parameters over the host layout and table, and
/// the tet holding a perspective eye inside the mesh. `camera` is in the layout's frame
/// (localCamera). A device backend swaps in its own
/// views of the mesh, table and far depth.
FrameParams frameParams(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& options);

} // namespace vfray
