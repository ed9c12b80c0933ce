#include "ref_camera.h"

#include <cmath>
#include <stdexcept>

namespace vfref
{

namespace
{
constexpr double kPi = 3.14159265358979323846;
}

RayCamera RayCamera::fromDesc(const vfray::CameraDesc& d)
{
  if (d.width <= 0 || d.height <= 0)
    throw std::invalid_argument("reference camera: image size must be positive");
  const Vec3 pos{ d.position.x, d.position.y, d.position.z };
  const Vec3 foc{ d.focalPoint.x, d.focalPoint.y, d.focalPoint.z };
  const Vec3 vup{ d.viewUp.x, d.viewUp.y, d.viewUp.z };
  const Vec3 f = foc - pos;
  if (!(norm(f) > 0.0) || !std::isfinite(norm(f)))
    throw std::invalid_argument("reference camera: position and focal point coincide");
  RayCamera c;
  c.eye = pos;
  c.forward = normalize(f);
  const Vec3 r = cross(c.forward, vup);
  if (!(norm(r) > 1e-12 * norm(vup)))
    throw std::invalid_argument("reference camera: view up is parallel to the view direction");
  c.right = normalize(r);
  c.up = cross(c.right, c.forward);
  c.width = d.width;
  c.height = d.height;
  c.parallel = d.parallel;
  if (d.parallel)
  {
    if (!(d.parallelScale > 0.0) || !std::isfinite(d.parallelScale))
      throw std::invalid_argument("reference camera: parallel scale must be positive");
    c.pixelSize = 2.0 * d.parallelScale / double(d.height);
  }
  else
  {
    if (!(d.viewAngle > 0.0 && d.viewAngle < 180.0))
      throw std::invalid_argument("reference camera: view angle must be in (0, 180) degrees");
    const double halfAngle = 0.5 * d.viewAngle * (kPi / 180.0);
    c.pixelSize = 2.0 * std::tan(halfAngle) / double(d.height);
  }
  return c;
}

void RayCamera::ray(int i, int j, Vec3& origin, Vec3& dir) const
{
  const double cx = (double(i) + 0.5 - 0.5 * double(width)) * pixelSize;
  const double cy = (double(j) + 0.5 - 0.5 * double(height)) * pixelSize;
  const Vec3 offset = cx * right + cy * up;
  if (parallel)
  {
    origin = eye + offset;
    dir = forward;
  }
  else
  {
    origin = eye;
    dir = normalize(forward + offset);
  }
}

void RayCamera::project(const Vec3& p, double& px, double& py) const
{
  const Vec3 v = p - eye;
  double scale = 1.0 / pixelSize;
  if (!parallel)
    scale /= dot(v, forward);
  px = dot(v, right) * scale + 0.5 * double(width);
  py = dot(v, up) * scale + 0.5 * double(height);
}

} // namespace vfref
