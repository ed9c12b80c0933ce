// vtkVFRayMapper on a mesh in units of every size and far from the origin, in double
// coordinates as VTK holds them: the wavelet scaled by 1e-20 to 1e30 (its unit distance
// with it), and moved 1e6 to 1e11 times its size from the origin (beyond, double's
// rounding itself moves the points by more than 1e-4 of a cell). Each draws the image
// of the wavelet at unit scale, against the independent reference renderer, in the
// mapper's rays and in the window (cuda/README.md, "Coordinates at every scale"). On
// the backend under test (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace mapper_test;

namespace
{

/// The grid with its points at k p + offset, in double.
vtkSmartPointer<vtkUnstructuredGrid> moved(vtkUnstructuredGrid* g, double k, const glm::dvec3& offset)
{
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(g);
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(g->GetNumberOfPoints());
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
  {
    double x[3];
    g->GetPoint(i, x);
    pts->SetPoint(i, k * x[0] + offset.x, k * x[1] + offset.y, k * x[2] + offset.z);
  }
  out->SetPoints(pts);
  return out;
}

struct Case
{
  double scale;
  glm::dvec3 offset;
};

} // namespace

TEST(MapperScale, EveryScaleAndOffsetDrawsTheUnitImage)
{
  auto unit = wavelet(6);
  double range[2];
  unit->GetPointData()->GetScalars()->GetRange(range);
  const vfray::TransferFunction tf = vfray::rainbowTF(float(range[0]), float(range[1]), 0.8f, 3.0f);
  const int w = 80, h = 80;

  // The unit scene's reference, with the camera the mapper's view of it gives.
  vfray::Scene scene;
  scene.mesh = hostMesh(unit);
  scene.tf = tf;
  {
    Stage st(unit, propertyOf(tf), w, h);
    st.orbit(30.0, 20.0);
    scene.camera = cameraOf(st.renderer, w, h);
  }
  const std::vector<float> ref = toFloat(vfref::render(scene).rgba);
  ASSERT_GT(maxAlpha(ref), 0.3f);

  const double size = 12.0; // the wavelet's extent
  std::vector<Case> cases;
  // From 1e-20: VTK's camera keeps its near plane at least 1e-20 from the eye
  // (vtkCamera::SetClippingRange), so that a smaller scene is culled by the renderer
  // (vtkFrustumCoverageCuller) before any mapper is asked to draw it.
  for (int e = -20; e <= 30; e += 10)
    cases.push_back({ std::pow(10.0, e), glm::dvec3(0.0) });
  for (double d : { 1e6, 1e9, 1e11 })
    cases.push_back({ 1.0, d * size * glm::dvec3(0.6, -0.8, 0.3) });
  cases.push_back({ 1e-20, 1e6 * 1e-20 * size * glm::dvec3(-0.3, 0.5, 0.8) });
  for (const Case& c : cases)
  {
    vfray::TransferFunction scaledTF = tf;
    scaledTF.unitDistance = float(c.scale * double(tf.unitDistance));
    Stage st(moved(unit, c.scale, c.offset), propertyOf(scaledTF), w, h);
    st.orbit(30.0, 20.0);
    EventLog errors(st.mapper);
    st.window->Render();
    EXPECT_DRAWN_BY(st.mapper);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    if (!errors.messages.empty())
      std::printf("%s", errors.all().c_str());
    const Error rays = rgbError(ref, lastImage(st.mapper));
    const Error window = rgbError(ref, grab(st.window));
    std::printf("scale %g, offset %g: RMSE(RGB) vs reference at unit scale: rays %.3g (max %.3g), window %.3g (max "
                "%.3g)\n",
      c.scale, glm::length(c.offset), rays.rmse, rays.max, window.rmse, window.max);
    // The wavelet's bounds at unit scale (MapperImage.Wavelet*): the rays within float
    // rounding of the reference, and the window, which shows each ray rounded to 8 bits,
    // as far from it plus half an 8-bit step.
    EXPECT_LT(rays.rmse, 1e-5) << "scale " << c.scale << ", offset " << glm::length(c.offset);
    EXPECT_LE(window.max, 0.5 / 255.0 + rays.max + 1e-6) << "scale " << c.scale << ", offset " << glm::length(c.offset);
  }
}
