// The scenes of the regression-image tests (baselines in Testing/Data/Baseline/), shared
// by the test that renders them with the mapper and the test that checks each baseline
// against the reference renderer.
#pragma once

#include "mapper_test_util.h"

#include <vtkActor.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include <stdexcept>
#include <string>

namespace mapper_test
{

struct RegressionScene
{
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vfray::TransferFunction tf;
  int size = 200;
  bool parallel = false;
  bool plane = false; ///< an opaque black plane through the focal point, facing the camera
};

/// "Wavelet": the tetrahedralized wavelet, perspective. "WaveletPlaneParallel": the same
/// in parallel projection, cut by an opaque plane.
inline RegressionScene regressionScene(const std::string& name)
{
  RegressionScene s;
  s.grid = wavelet(10);
  s.tf = vfray::rainbowTF(37.0f, 277.0f, 0.7f, 4.0f);
  if (name == "Wavelet")
    return s;
  if (name == "WaveletPlaneParallel")
  {
    s.parallel = true;
    s.plane = true;
    return s;
  }
  throw std::invalid_argument("unknown regression scene '" + name + "'");
}

/// The camera (VTK's ResetCamera, azimuth 30, elevation 20) and the plane.
inline void setUp(Stage& st, const RegressionScene& s)
{
  st.orbit(30.0, 20.0);
  vtkCamera* cam = st.renderer->GetActiveCamera();
  cam->SetParallelProjection(s.parallel);
  cam->OrthogonalizeViewUp();
  if (s.plane)
  {
    const glm::dvec3 f(cam->GetFocalPoint()[0], cam->GetFocalPoint()[1], cam->GetFocalPoint()[2]);
    const glm::dvec3 eye(cam->GetPosition()[0], cam->GetPosition()[1], cam->GetPosition()[2]);
    const glm::dvec3 up(cam->GetViewUp()[0], cam->GetViewUp()[1], cam->GetViewUp()[2]);
    const glm::dvec3 fwd = glm::normalize(f - eye);
    const glm::dvec3 right = glm::normalize(glm::cross(fwd, up));
    const glm::dvec3 u = 80.0 * right, v = 80.0 * glm::cross(right, fwd);
    vtkNew<vtkPlaneSource> plane;
    const glm::dvec3 o = f - u - v, p1 = f + u - v, p2 = f - u + v;
    plane->SetOrigin(o.x, o.y, o.z);
    plane->SetPoint1(p1.x, p1.y, p1.z);
    plane->SetPoint2(p2.x, p2.y, p2.z);
    vtkNew<vtkPolyDataMapper> pm;
    pm->SetInputConnection(plane->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(pm);
    actor->GetProperty()->SetColor(0.0, 0.0, 0.0);
    actor->GetProperty()->LightingOff();
    st.renderer->AddActor(actor);
  }
  st.renderer->ResetCameraClippingRange();
}

/// Per pixel of the window, the distance to the plane along its ray (+inf without one).
inline std::vector<double> planeDistance(vtkRenderer* ren, const vfray::CameraDesc& desc, bool plane)
{
  const vfray::Camera c = vfray::Camera::fromDesc(desc);
  std::vector<double> t(std::size_t(c.width) * c.height, INFINITY);
  if (!plane)
    return t;
  vtkCamera* cam = ren->GetActiveCamera();
  const double dist = cam->GetDistance();
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i)
      t[std::size_t(j) * c.width + i] =
        c.parallel ? dist : dist / double(glm::dot(c.ray(i, j).dir, c.forward));
  return t;
}

} // namespace mapper_test
