// Camera set-up on the host: VTK's ResetCamera, Azimuth and Elevation, and the
// per-frame camera the rays come from.
#include "vfray/camera.h"
#include "vfray/error.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace vfray
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

glm::dvec3 rotateAbout(const glm::dvec3& p, const glm::dvec3& centre, double degrees, const glm::dvec3& axis)
{
  const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), degrees * kPi / 180.0, glm::normalize(axis));
  return centre + glm::dvec3(r * glm::dvec4(p - centre, 0.0));
}
} // namespace

CameraDesc resetCamera(const CameraDesc& cam, const double b[6])
{
  CameraDesc out = cam;
  const glm::dvec3 centre{ 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const glm::dvec3 w{ b[1] - b[0], b[3] - b[2], b[5] - b[4] };
  double radius = glm::dot(w, w);
  radius = radius == 0.0 ? 1.0 : radius;
  radius = std::sqrt(radius) * 0.5;

  // vtkRenderer::ResetCamera also resets the view angle to 30 degrees and fits at it.
  out.viewAngle = 30.0;
  double angle = 30.0 * kPi / 180.0;
  double parallelScale = radius;
  const double aspect = double(cam.width) / double(cam.height);
  if (aspect < 1.0)
  {
    angle = 2.0 * std::atan(std::tan(angle * 0.5) * aspect);
    parallelScale /= aspect;
  }
  const double distance = radius / std::sin(angle * 0.5);
  const glm::dvec3 normal = glm::normalize(cam.position - cam.focalPoint);
  if (std::fabs(glm::dot(glm::normalize(cam.viewUp), normal)) > 0.999)
    out.viewUp = { -cam.viewUp.z, cam.viewUp.x, cam.viewUp.y };
  out.focalPoint = centre;
  out.position = centre + distance * normal;
  out.parallelScale = parallelScale;
  return out;
}

CameraDesc azimuth(const CameraDesc& cam, double degrees)
{
  CameraDesc out = cam;
  out.position = rotateAbout(cam.position, cam.focalPoint, degrees, cam.viewUp);
  return out;
}

CameraDesc elevation(const CameraDesc& cam, double degrees)
{
  // vtkCamera rotates about minus the view transform's first row (the right vector)
  // and keeps the view up as it was.
  CameraDesc out = cam;
  const glm::dvec3 forward = glm::normalize(cam.focalPoint - cam.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, cam.viewUp));
  out.position = rotateAbout(cam.position, cam.focalPoint, degrees, -right);
  return out;
}

Camera Camera::fromDesc(const CameraDesc& d)
{
  if (d.width <= 0 || d.height <= 0)
    throw Error("camera: image size must be positive, got " + std::to_string(d.width) + "x" + std::to_string(d.height));
  const glm::dvec3 view = d.focalPoint - d.position;
  const double dist = glm::length(view);
  if (!(dist > 0.0) || !std::isfinite(dist))
    throw Error("camera: position and focal point coincide or are not finite");
  const glm::dvec3 forward = view / dist;
  const glm::dvec3 side = glm::cross(forward, d.viewUp);
  if (!(glm::length(side) > 1e-12 * glm::length(d.viewUp)))
    throw Error("camera: view up is parallel to the view direction");
  const glm::dvec3 right = glm::normalize(side);
  const glm::dvec3 up = glm::cross(right, forward);

  Camera c;
  c.eye = glm::vec3(d.position);
  if (!std::isfinite(c.eye.x) || !std::isfinite(c.eye.y) || !std::isfinite(c.eye.z))
    throw Error("camera: the position is beyond float's range (|x| < 3.4e38) where the rays are cast; bring the "
                "camera nearer the mesh");
  c.forward = glm::vec3(forward);
  c.right = glm::vec3(right);
  c.up = glm::vec3(up);
  c.width = d.width;
  c.height = d.height;
  c.parallel = d.parallel;
  if (d.parallel)
  {
    if (!(d.parallelScale > 0.0) || !std::isfinite(d.parallelScale))
      throw Error("camera: parallel scale must be positive");
    c.pixelSize = float(2.0 * d.parallelScale / double(d.height));
  }
  else
  {
    if (!(d.viewAngle > 0.0 && d.viewAngle < 180.0))
      throw Error("camera: view angle must be in (0, 180) degrees");
    c.pixelSize = float(2.0 * std::tan(0.5 * d.viewAngle * kPi / 180.0) / double(d.height));
  }
  return c;
}

} // namespace vfray
