// Camera of the reference renderer: VTK conventions, rays through pixel centres, and
// projection of world points to continuous pixel coordinates (for binning).
#pragma once

#include "ref_vec.h"

#include "vfray/camera.h"

namespace vfref
{

struct RayCamera
{
  Vec3 eye;               ///< position (perspective rays start here; parallel rays start on the plane through it)
  Vec3 forward;           ///< unit, towards the focal point
  Vec3 right;             ///< unit
  Vec3 up;                ///< unit
  double pixelSize = 1.0; ///< at unit distance (perspective) or in world units (parallel)
  int width = 0;
  int height = 0;
  bool parallel = false;

  /// Throws std::invalid_argument for a degenerate camera or image size.
  static RayCamera fromDesc(const vfray::CameraDesc& d);

  /// Ray through the centre of pixel (i, j), row 0 at the bottom; dir is unit length.
  void ray(int i, int j, Vec3& origin, Vec3& dir) const;

  /// Distance of p in front of the eye plane, along forward.
  double viewDepth(const Vec3& p) const { return dot(p - eye, forward); }

  /// Continuous pixel coordinates of p (pixel centres at k + 0.5). Perspective: only for
  /// points with viewDepth(p) > 0.
  void project(const Vec3& p, double& px, double& py) const;
};

} // namespace vfref
