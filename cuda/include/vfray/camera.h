// Camera: VTK's conventions (position, focal point, view up, vertical view angle in
// degrees, parallel scale = half the view height), image size, pixel centres at
// (i + 0.5, j + 0.5) with row 0 at the bottom. Perspective rays start at the eye;
// parallel rays start on the plane through the camera position. Ray parameter t is
// the distance along the unit direction.
#pragma once

#include "vfray/config.h"
#include "vfray/math.h"

#include <glm/glm.hpp>

#include <type_traits>

namespace vfray
{

struct CameraDesc
{
  glm::dvec3 position{ 0.0, 0.0, 1.0 };
  glm::dvec3 focalPoint{ 0.0, 0.0, 0.0 };
  glm::dvec3 viewUp{ 0.0, 1.0, 0.0 };
  double viewAngle = 30.0;
  double parallelScale = 1.0;
  bool parallel = false;
  int width = 256;
  int height = 256;
};

/// VTK's vtkRenderer::ResetCamera on these bounds (xmin, xmax, ymin, ymax, zmin, zmax),
/// keeping the current view direction and view up; like VTK it sets the view angle to
/// 30 degrees and fits the bounds at that angle.
CameraDesc resetCamera(const CameraDesc& cam, const double bounds[6]);
/// vtkCamera::Azimuth and vtkCamera::Elevation (degrees, about the focal point).
CameraDesc azimuth(const CameraDesc& cam, double degrees);
CameraDesc elevation(const CameraDesc& cam, double degrees);

struct Ray
{
  glm::vec3 origin;
  glm::vec3 dir; ///< unit length
};

/// Trivially copyable camera for per-ray code.
struct Camera
{
  glm::vec3 eye{ 0.0f };
  glm::vec3 forward{ 0.0f, 0.0f, -1.0f }; ///< unit
  glm::vec3 right{ 1.0f, 0.0f, 0.0f };    ///< unit
  glm::vec3 up{ 0.0f, 1.0f, 0.0f };       ///< unit
  float pixelSize = 1.0f;                 ///< at unit distance (perspective) or in world units (parallel)
  int width = 0;
  int height = 0;
  bool parallel = false;

  /// Throws vfray::Error for a degenerate camera (coincident position and focal point,
  /// view up parallel to the view direction, non-positive size, angle or scale).
  static Camera fromDesc(const CameraDesc& d);

  /// Offsets of pixel (i, j)'s centre from the image centre, in pixels (unfused, as ray()).
  VFRAY_HD glm::vec2 centreOffset(int i, int j) const
  {
    using math::addRn;
    using math::mulRn;
    return { addRn(addRn(float(i), 0.5f), -mulRn(0.5f, float(width))),
      addRn(addRn(float(j), 0.5f), -mulRn(0.5f, float(height))) };
  }

  VFRAY_HD Ray ray(int i, int j) const { return ray(i, j, parallel); }

  /// The ray with the projection given (a specialised launcher knows it at compile time).
  /// Every product and sum rounded on its own (math::mulRn): stage 3a and stage 3c
  /// build each pixel's ray apart, and must build the same one.
  VFRAY_HD Ray ray(int i, int j, bool parallelRays) const
  {
    using math::addRn;
    using math::mulRn;
    const glm::vec2 offset = centreOffset(i, j);
    const float cx = mulRn(offset.x, pixelSize), cy = mulRn(offset.y, pixelSize);
    auto along = [&](const glm::vec3& o) -> glm::vec3 {
      return { addRn(addRn(o.x, mulRn(cx, right.x)), mulRn(cy, up.x)),
        addRn(addRn(o.y, mulRn(cx, right.y)), mulRn(cy, up.y)),
        addRn(addRn(o.z, mulRn(cx, right.z)), mulRn(cy, up.z)) };
    };
    if (parallelRays)
      return { along(eye), forward };
    const glm::vec3 v = along(forward);
    const float inv = 1.0f / math::sqrt(addRn(addRn(mulRn(v.x, v.x), mulRn(v.y, v.y)), mulRn(v.z, v.z)));
    return { eye, { mulRn(v.x, inv), mulRn(v.y, inv), mulRn(v.z, inv) } };
  }

  /// Continuous pixel coordinates of a world point (pixel centres at k + 0.5).
  /// Returns false when the point is not in front of the eye (perspective only).
  VFRAY_HD bool project(const glm::vec3& p, glm::vec2& pix) const
  {
    const glm::vec3 v = p - eye;
    float scale = 1.0f / pixelSize;
    if (!parallel)
    {
      const float z = glm::dot(v, forward);
      if (!(z > 0.0f))
        return false;
      scale /= z;
    }
    pix.x = glm::dot(v, right) * scale + 0.5f * float(width);
    pix.y = glm::dot(v, up) * scale + 0.5f * float(height);
    return true;
  }
};
static_assert(std::is_trivially_copyable_v<Camera>);

} // namespace vfray
