// vtkVFRayMapper in a scene: the volume's matrix, opaque geometry from the Z-buffer,
// several volumes in a renderer and several renderers (viewports) in a window. On the
// backend under test (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkMatrix4x4.h>
#include <vtkProperty.h>
#include <vtkTransform.h>
#include <vtkTransformFilter.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace mapper_test;

namespace
{

vfray::TransferFunction waveletTF()
{
  return vfray::rainbowTF(37.0f, 277.0f, 0.8f, 3.0f);
}

} // namespace

TEST(MapperScene, VolumeMatrixEqualsTransformedPoints)
{
  auto grid = wavelet(5);
  auto property = propertyOf(waveletTF());
  vtkNew<vtkTransform> xf;
  xf->Translate(3.0, -2.0, 1.0);
  xf->RotateWXYZ(30.0, 1.0, 2.0, 3.0);
  xf->Scale(1.7, 1.7, 1.7);

  // The grid in data coordinates under the matrix...
  Stage moved(grid, property, 64, 64);
  moved.volume->SetUserTransform(xf);
  moved.orbit(30, 20);
  moved.window->Render();
  EXPECT_DRAWN_BY(moved.mapper);
  ASSERT_NE(moved.mapper->GetActiveBackend(), -1) << "nothing drawn";

  // ... and the grid with its points moved, under the identity, seen by the same camera.
  vtkNew<vtkTransformFilter> tf;
  tf->SetInputData(grid);
  tf->SetTransform(xf);
  tf->Update();
  Stage plain(tf->GetOutput(), property, 64, 64);
  plain.renderer->SetActiveCamera(moved.renderer->GetActiveCamera());
  plain.window->Render();
  EXPECT_DRAWN_BY(plain.mapper);
  const Error e = rgbError(lastImage(moved.mapper), lastImage(plain.mapper));
  std::printf("matrix vs moved points: RMSE(RGB) %.3g, max %.3g\n", e.rmse, e.max);
  EXPECT_LT(e.max, 2e-4) << "rmse " << e.rmse;
  EXPECT_LT(e.rmse, 2e-5);

  // Moving the volume (a similarity) reuses the layout.
  EXPECT_EQ(moved.mapper->GetNumberOfLayoutBuilds(), 1);
  moved.show();
  xf->RotateZ(10.0);
  moved.window->Render();
  EXPECT_EQ(moved.mapper->GetNumberOfLayoutBuilds(), 1);

  // Non-uniform scale and shear go into the points: the same image as moved points, and
  // a rebuild when that matrix changes.
  vtkNew<vtkMatrix4x4> shear;
  shear->SetElement(0, 1, 0.4);
  shear->SetElement(1, 1, 1.8);
  shear->SetElement(2, 0, -0.2);
  shear->SetElement(0, 3, 2.0);
  vtkNew<vtkTransform> sheared;
  sheared->SetMatrix(shear);
  moved.volume->SetUserTransform(sheared);
  EventLog errors(moved.mapper);
  moved.window->Render();
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(moved.mapper->GetNumberOfLayoutBuilds(), 2);
  vtkNew<vtkTransformFilter> tf2;
  tf2->SetInputData(grid);
  tf2->SetTransform(sheared);
  tf2->Update();
  Stage plain2(tf2->GetOutput(), property, 64, 64);
  plain2.renderer->SetActiveCamera(moved.renderer->GetActiveCamera());
  plain2.window->Render();
  const Error e2 = rgbError(lastImage(moved.mapper), lastImage(plain2.mapper));
  EXPECT_LT(e2.max, 1e-6) << "rmse " << e2.rmse;
  moved.show();
  shear->SetElement(1, 1, 1.9);
  sheared->SetMatrix(shear);
  moved.window->Render();
  EXPECT_EQ(moved.mapper->GetNumberOfLayoutBuilds(), 3);

  // A singular matrix is refused, by name.
  vtkNew<vtkTransform> flat;
  flat->Scale(1.0, 0.0, 1.0);
  moved.volume->SetUserTransform(flat);
  moved.window->Render();
  EXPECT_TRUE(errors.contains("the volume's matrix is singular")) << errors.all();
  EXPECT_EQ(moved.mapper->GetActiveBackend(), -1);
}

namespace
{

/// Rays stop at an opaque plane through the focal point facing the camera: the mapper's
/// image against the reference given each ray's exact distance to the plane.
void checkIntermix(bool parallel)
{
  auto grid = wavelet(6);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 96, 96);
  s.orbit(30, 20);
  vtkCamera* cam = s.renderer->GetActiveCamera();
  cam->SetParallelProjection(parallel);
  cam->OrthogonalizeViewUp();
  addFacingPlane(s.renderer, 60.0);
  const glm::dvec3 f(cam->GetFocalPoint()[0], cam->GetFocalPoint()[1], cam->GetFocalPoint()[2]);
  const glm::dvec3 eye(cam->GetPosition()[0], cam->GetPosition()[1], cam->GetPosition()[2]);
  s.renderer->ResetCameraClippingRange();
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(s.mapper->GetLastZBufferRead());

  const int w = s.mapper->GetLastImageSize()[0], h = s.mapper->GetLastImageSize()[1];
  vfray::Scene scene;
  scene.mesh = hostMesh(grid);
  scene.tf = waveletTF();
  scene.camera = cameraOf(s.renderer, w, h);
  const vfray::Camera c = vfray::Camera::fromDesc(scene.camera);
  const double dist = glm::length(f - eye);
  std::vector<double> farT(std::size_t(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      farT[std::size_t(j) * w + i] = parallel ? dist : dist / double(glm::dot(c.ray(i, j).dir, c.forward));
  const vfref::Image ref = vfref::render(scene, {}, &farT);
  const std::vector<float> mine = lastImage(s.mapper);
  const Error e = rgbError(toFloat(ref.rgba), mine);
  std::printf("%s, plane through the focal point: RMSE(RGB) %.3g, max %.3g vs the reference\n",
    parallel ? "parallel" : "perspective", e.rmse, e.max);
  EXPECT_LT(e.rmse, 1e-4) << (parallel ? "parallel" : "perspective") << " max " << e.max;
  // Without the plane the image differs clearly (the test can fail).
  const vfref::Image open = vfref::render(scene);
  EXPECT_GT(rgbError(toFloat(open.rgba), mine).rmse, 1e-2);

  // The plane hidden, then translucent: no opaque geometry, so the Z-buffer is not read
  // and the rays go through.
  vtkActor* plane = s.renderer->GetActors()->GetLastActor();
  for (const bool translucent : { false, true })
  {
    plane->SetVisibility(translucent);
    plane->GetProperty()->SetOpacity(translucent ? 0.5 : 1.0);
    s.window->Render();
    EXPECT_FALSE(s.mapper->GetLastZBufferRead()) << (translucent ? "translucent plane" : "hidden plane");
    EXPECT_LT(rgbError(toFloat(open.rgba), lastImage(s.mapper)).rmse, 1e-5);
  }
  plane->GetProperty()->SetOpacity(1.0);
  s.window->Render();
  EXPECT_TRUE(s.mapper->GetLastZBufferRead());
  EXPECT_LT(rgbError(toFloat(ref.rgba), lastImage(s.mapper)).rmse, 1e-4);

  // IntermixIntersectingGeometry off: the rays go through.
  s.mapper->IntermixIntersectingGeometryOff();
  s.window->Render();
  EXPECT_FALSE(s.mapper->GetLastZBufferRead());
  EXPECT_LT(rgbError(toFloat(open.rgba), lastImage(s.mapper)).rmse, 1e-5);
}

} // namespace

TEST(MapperScene, OpaqueGeometryStopsRaysPerspective)
{
  checkIntermix(false);
}

TEST(MapperScene, OpaqueGeometryStopsRaysParallel)
{
  checkIntermix(true);
}

TEST(MapperScene, TwoViewportsShareOneMapper)
{
  auto grid = wavelet(5);
  auto property = propertyOf(waveletTF());
  Stage single(grid, property, 64, 64);
  single.orbit(30, 20);
  single.window->Render();
  EXPECT_DRAWN_BY(single.mapper);
  const std::vector<float> alone = grab(single.window);

  vtkNew<vtkVFRayMapper> mapper;
  mapper->SetInputData(grid);
  mapper->AutoAdjustSampleDistancesOff();
  useTestBackend(mapper);
  vtkRenderWindow* win = freshWindow(128, 64);
  vtkNew<vtkRenderer> left, right;
  vtkNew<vtkVolume> a, b;
  for (vtkVolume* v : { a.Get(), b.Get() })
  {
    v->SetMapper(mapper);
    v->SetProperty(property);
  }
  left->SetViewport(0.0, 0.0, 0.5, 1.0);
  right->SetViewport(0.5, 0.0, 1.0, 1.0);
  left->AddVolume(a);
  right->AddVolume(b);
  win->AddRenderer(left);
  win->AddRenderer(right);
  for (vtkRenderer* r : { left.Get(), right.Get() })
    r->SetActiveCamera(single.renderer->GetActiveCamera());
  win->Render();
  EXPECT_DRAWN_BY(mapper);
  EXPECT_EQ(mapper->GetNumberOfLayoutBuilds(), 1);
  const std::vector<float> both = grab(win);
  // Each half of the window is the single 64 x 64 image.
  for (int half = 0; half < 2; ++half)
  {
    std::vector<float> part;
    for (int j = 0; j < 64; ++j)
      part.insert(part.end(), both.begin() + 4 * (j * 128 + 64 * half), both.begin() + 4 * (j * 128 + 64 * half + 64));
    const Error e = rgbError(alone, part);
    EXPECT_LE(e.max, 1.5 / 255.0) << "half " << half;
  }
}

TEST(MapperScene, TwoVolumesInOneRenderer)
{
  // Two volumes apart on screen: the window shows each as it shows alone.
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  auto frame = [&](bool first, bool second) {
    Stage s(grid, property, 96, 64);
    s.volume->SetPosition(-6.0, 0.0, 0.0);
    s.volume->SetVisibility(first);
    vtkNew<vtkVFRayMapper> m2;
    m2->SetInputData(grid);
    m2->AutoAdjustSampleDistancesOff();
    useTestBackend(m2);
    vtkNew<vtkVolume> v2;
    v2->SetMapper(m2);
    v2->SetProperty(property);
    v2->SetPosition(6.0, 0.0, 0.0);
    v2->SetVisibility(second);
    s.renderer->AddVolume(v2);
    s.renderer->ResetCamera(-10.5, 10.5, -4.5, 4.5, -4.5, 4.5);
    s.window->Render();
    if (first)
      EXPECT_DRAWN_BY(s.mapper);
    if (second)
      EXPECT_DRAWN_BY(m2);
    return grab(s.window);
  };
  const std::vector<float> a = frame(true, false), b = frame(false, true), ab = frame(true, true);
  std::vector<float> sum(a.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    sum[k] = a[k] + b[k];
  EXPECT_GT(rgbError(a, b).max, 0.2); // they are in different places
  EXPECT_LE(rgbError(sum, ab).max, 1.5 / 255.0);
}
