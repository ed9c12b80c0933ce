// vtkCamera to the kernel library's camera: the one conversion, used by the mapper,
// by vfray-convert and by the tests. Header-only, so programs that do not link the
// module (the converter) use the same code.
#pragma once

#include "vfray/camera.h"

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>

#include <cmath>

namespace vtkvfray
{

/// `cam` for an image of w x h rays spanning the view's height, on a view of width /
/// height `aspect`. With `worldToData` (and its uniform scale `scale`, world length per
/// data length), in the data coordinates it maps to; else in world coordinates.
/// VTK's horizontal view angle becomes the vertical one the library takes.
inline vfray::CameraDesc cameraFromVTK(
  vtkCamera* cam, int w, int h, double aspect, vtkMatrix4x4* worldToData = nullptr, double scale = 1.0)
{
  auto toData = [&](const double p[3], double w4) {
    double out[4] = { p[0], p[1], p[2], w4 };
    if (worldToData)
    {
      const double in[4] = { p[0], p[1], p[2], w4 };
      worldToData->MultiplyPoint(in, out);
    }
    return glm::dvec3(out[0], out[1], out[2]);
  };
  vfray::CameraDesc d;
  d.position = toData(cam->GetPosition(), 1.0);
  d.focalPoint = toData(cam->GetFocalPoint(), 1.0);
  d.viewUp = toData(cam->GetViewUp(), 0.0);
  if (worldToData)
    d.viewUp = glm::normalize(d.viewUp);
  d.parallel = cam->GetParallelProjection() != 0;
  d.width = w;
  d.height = h;
  constexpr double kPi = 3.14159265358979323846;
  double halfTan = std::tan(0.5 * cam->GetViewAngle() * kPi / 180.0);
  if (cam->GetUseHorizontalViewAngle())
    halfTan /= aspect;
  d.viewAngle = cam->GetUseHorizontalViewAngle() ? 2.0 * std::atan(halfTan) * 180.0 / kPi : cam->GetViewAngle();
  d.parallelScale = cam->GetParallelScale() / scale;
  return d;
}

} // namespace vtkvfray
