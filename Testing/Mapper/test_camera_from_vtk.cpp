// cameraFromVTK (camera_from_vtk.h), the one vtkCamera conversion of the mapper, the
// converter and the tests, checked independently: each pixel centre's ray of the
// library's camera must be the line that vtkCamera's own composite projection matrix
// sends to that pixel centre (inverted: the points at normalized depths -1 and 1).
#include "camera_from_vtk.h"

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkTransform.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace
{

struct Case
{
  const char* what;
  bool parallel = false;
  bool horizontalAngle = false;
  double angle = 30.0;
  double parallelScale = 1.0;
  int w = 64, h = 48;
  bool dataMatrix = false; ///< a similarity between world and data coordinates
};

glm::dvec3 mul(vtkMatrix4x4* m, const glm::dvec3& p, double w4 = 1.0)
{
  const double in[4] = { p.x, p.y, p.z, w4 };
  double out[4];
  m->MultiplyPoint(in, out);
  return glm::dvec3(out[0], out[1], out[2]) / (w4 != 0.0 ? out[3] : 1.0);
}

/// Distance from p to the line through a along the unit direction d.
double lineDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& d)
{
  const glm::dvec3 v = p - a;
  return glm::length(v - glm::dot(v, d) * d);
}

void check(const Case& c)
{
  SCOPED_TRACE(c.what);
  vtkNew<vtkCamera> cam;
  cam->SetPosition(2.0, -1.5, 4.0);
  cam->SetFocalPoint(0.25, 0.5, -0.5);
  cam->SetViewUp(0.2, 1.0, 0.3); // not orthogonal to the view direction: VTK fixes it
  cam->SetViewAngle(c.angle);
  cam->SetUseHorizontalViewAngle(c.horizontalAngle ? 1 : 0);
  cam->SetParallelProjection(c.parallel ? 1 : 0);
  cam->SetParallelScale(c.parallelScale);
  const double aspect = double(c.w) / double(c.h);

  // World to data: the inverse of a data-to-world similarity (rotation, scale 2.5,
  // translation), as the mapper has it for a vtkVolume's matrix.
  vtkNew<vtkMatrix4x4> worldToData;
  double scale = 1.0;
  if (c.dataMatrix)
  {
    vtkNew<vtkTransform> dataToWorld;
    dataToWorld->Translate(1.0, -2.0, 0.5);
    dataToWorld->RotateWXYZ(35.0, 0.3, 1.0, -0.4);
    dataToWorld->Scale(2.5, 2.5, 2.5);
    scale = 2.5;
    vtkMatrix4x4::Invert(dataToWorld->GetMatrix(), worldToData);
  }
  const vfray::CameraDesc desc =
    vtkvfray::cameraFromVTK(cam, c.w, c.h, aspect, c.dataMatrix ? worldToData.Get() : nullptr, scale);
  const vfray::Camera lib = vfray::Camera::fromDesc(desc);

  vtkNew<vtkMatrix4x4> ndcToWorld;
  vtkMatrix4x4::Invert(cam->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0), ndcToWorld);
  const glm::dvec3 eye =
    mul(worldToData, glm::dvec3(cam->GetPosition()[0], cam->GetPosition()[1], cam->GetPosition()[2]));
  const double size = glm::length(
    eye - mul(worldToData, glm::dvec3(cam->GetFocalPoint()[0], cam->GetFocalPoint()[1], cam->GetFocalPoint()[2])));

  double worstAngle = 0.0, worstOffset = 0.0;
  for (int j = 0; j < c.h; j += 7)
    for (int i = 0; i < c.w; i += 5)
    {
      const double x = 2.0 * (i + 0.5) / c.w - 1.0, y = 2.0 * (j + 0.5) / c.h - 1.0;
      const glm::dvec3 nearP = mul(worldToData, mul(ndcToWorld, glm::dvec3(x, y, -1.0)));
      const glm::dvec3 farP = mul(worldToData, mul(ndcToWorld, glm::dvec3(x, y, 1.0)));
      const glm::dvec3 dir = glm::normalize(farP - nearP);
      const vfray::Ray r = lib.ray(i, j);
      worstAngle = std::max(worstAngle, glm::length(glm::cross(glm::dvec3(r.dir), dir)));
      worstOffset = std::max(worstOffset, lineDistance(glm::dvec3(r.origin), nearP, dir) / size);
      EXPECT_GT(glm::dot(glm::dvec3(r.dir), dir), 0.0) << "pixel " << i << ", " << j;
    }
  // The library's camera is float: its rays are within a few float roundings (1e-7)
  // of VTK's. A wrong angle, aspect, scale or frame is off by 1e-3 or far more.
  EXPECT_LT(worstAngle, 1e-5);
  EXPECT_LT(worstOffset, 1e-5);
}

TEST(CameraFromVTK, Perspective)
{
  check({ "perspective" });
}

TEST(CameraFromVTK, PerspectiveTallAndWide)
{
  Case tall{ "perspective, taller than wide" };
  tall.angle = 50.0;
  tall.w = 40;
  tall.h = 70;
  check(tall);
  Case wide{ "perspective, 3:1" };
  wide.w = 90;
  wide.h = 30;
  check(wide);
}

TEST(CameraFromVTK, HorizontalViewAngle)
{
  Case c{ "horizontal view angle" };
  c.horizontalAngle = true;
  c.angle = 50.0;
  check(c);
}

TEST(CameraFromVTK, Parallel)
{
  Case c{ "parallel" };
  c.parallel = true;
  c.parallelScale = 1.75;
  check(c);
}

TEST(CameraFromVTK, DataCoordinates)
{
  Case p{ "perspective, world to data similarity" };
  p.dataMatrix = true;
  check(p);
  Case q{ "parallel, world to data similarity" };
  q.parallel = true;
  q.parallelScale = 3.0;
  q.dataMatrix = true;
  check(q);
}

} // namespace
