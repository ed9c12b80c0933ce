// Shared pieces of the vtkVFRayMapper tests: a VTK scene (grid, property, volume,
// renderer, offscreen window), the same scene as a vfray::Scene for the kernel library
// and the reference renderer, framebuffer readback and image errors; the backend under
// test (VFRAY_TEST_BACKEND) and the check of the backend that drew a frame.
#pragma once

#include "camera_from_vtk.h"
#include "vtkVFRayMapper.h"

#include "reference_renderer.h"

#include "vfray/backend.h"
#include "vfray/backend_cuda.h"
#include "vfray/backend_openmp.h"
#include "vfray/scene.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRTAnalyticSource.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mapper_test
{

constexpr double kPi = 3.14159265358979323846;

/// The backend under test, which every Stage's mapper asks for: VFRAY_TEST_BACKEND, any
/// name of a row of vfray::kBackends (Auto, CUDA, OpenMP, in any case), Auto where it is
/// unset or empty. Anything else throws vfray::Error listing the names.
inline vfray::Backend testBackend()
{
  const char* b = std::getenv("VFRAY_TEST_BACKEND");
  return b && *b ? vfray::parseEnum(vfray::kBackends, b, "VFRAY_TEST_BACKEND value") : vfray::Backend::Auto;
}

/// Whether the CUDA backend can draw here: the build has it and device 0 (the mapper's)
/// is usable; if not, `why` says why. Asked once per program.
inline bool cudaHere(std::string* why = nullptr)
{
  static std::string reason;
  static const bool usable = vfray::cudaUsable(0, &reason);
  if (why)
    *why = reason;
  return usable;
}

/// The mapper asks for the backend under test.
inline void useTestBackend(vtkVFRayMapper* m)
{
  // vtkVFRayMapper's backend values are the rows of vfray::kBackends (asserted there).
  m->SetBackend(static_cast<int>(testBackend()));
}

/// The backend a mapper that asks for `requested` must draw with: that one, or for Auto
/// CUDA where a device is usable, else OpenMP.
inline int expectedBackend(int requested)
{
  if (requested != vtkVFRayMapper::Auto)
    return requested;
  return cudaHere() ? vtkVFRayMapper::CUDA : vtkVFRayMapper::OpenMP;
}

/// After a render: prints which backend drew it ("drawn by: CUDA (requested Auto)", as
/// GetActiveBackend reports it) and returns "" where that is the expected backend for
/// the request, else what is wrong. EXPECT_DRAWN_BY wraps it for GoogleTest.
inline std::string drawnBy(vtkVFRayMapper* m)
{
  const int active = m->GetActiveBackend(), requested = m->GetBackend(), expected = expectedBackend(requested);
  std::printf("drawn by: %s (requested %s)\n", vtkVFRayMapper::GetBackendAsString(active),
    vtkVFRayMapper::GetBackendAsString(requested));
  std::fflush(stdout);
  if (active == expected)
    return "";
  std::string why;
  const std::string device = cudaHere(&why) ? "a CUDA device is usable" : "no CUDA: " + why;
  return std::string("drawn by ") + vtkVFRayMapper::GetBackendAsString(active) + ", expected " +
    vtkVFRayMapper::GetBackendAsString(expected) + " (requested " + vtkVFRayMapper::GetBackendAsString(requested) +
    "; " + device + ")";
}

/// In a GoogleTest test, after a render: the line of drawnBy, and a failure where the
/// mapper did not draw with the backend expected for its request.
#define EXPECT_DRAWN_BY(mapper)                                                                                        \
  do                                                                                                                   \
  {                                                                                                                    \
    const std::string vfray_drawn_by_ = ::mapper_test::drawnBy(mapper);                                                \
    EXPECT_TRUE(vfray_drawn_by_.empty()) << vfray_drawn_by_;                                                           \
  } while (0)

/// The wavelet (vtkRTAnalyticSource) on [-n, n]^3, tetrahedralized: a scene every
/// machine can make.
inline vtkSmartPointer<vtkUnstructuredGrid> wavelet(int n)
{
  vtkNew<vtkRTAnalyticSource> src;
  src->SetWholeExtent(-n, n, -n, n, -n, n);
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->SetInputConnection(src->GetOutputPort());
  tets->TetrahedraOnlyOn();
  tets->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = tets->GetOutput();
  return out;
}

/// A VTK volume property holding the same functions as `tf`.
/// Blunt Fin (PLOT3D density) from VFRAY_BLUNTFIN_DIR, tetrahedralized by
/// vtkDataSetTriangleFilter; null where the data is not there.
inline vtkSmartPointer<vtkUnstructuredGrid> readBluntFin()
{
  const char* dir = std::getenv("VFRAY_BLUNTFIN_DIR");
  const std::string xyz = dir ? std::string(dir) + "/bluntfinxyz.bin" : "";
  const std::string q = dir ? std::string(dir) + "/bluntfinq.bin" : "";
  if (!dir || !std::ifstream(xyz) || !std::ifstream(q))
    return nullptr;
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(xyz.c_str());
  reader->SetQFileName(q.c_str());
  reader->AutoDetectFormatOn();
  reader->SetScalarFunctionNumber(100); // density
  reader->Update();
  vtkDataSet* block = vtkDataSet::SafeDownCast(reader->GetOutput()->GetBlock(0));
  if (!block)
    throw std::runtime_error("reading Blunt Fin failed");
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->SetInputData(block);
  tets->TetrahedraOnlyOn();
  tets->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = tets->GetOutput();
  return out;
}

inline vtkSmartPointer<vtkVolumeProperty> propertyOf(const vfray::TransferFunction& tf)
{
  vtkNew<vtkColorTransferFunction> color;
  for (const vfray::ColorPoint& c : tf.color)
    color->AddRGBPoint(c.s, c.r, c.g, c.b);
  vtkNew<vtkPiecewiseFunction> opacity;
  for (const vfray::OpacityPoint& o : tf.opacity)
    opacity->AddPoint(o.s, o.a);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(color);
  p->SetScalarOpacity(opacity);
  p->SetScalarOpacityUnitDistance(tf.unitDistance);
  p->SetInterpolationTypeToLinear();
  return p;
}

/// The grid's tets and active point scalars (component 0) as a HostMesh.
inline vfray::HostMesh hostMesh(vtkUnstructuredGrid* g)
{
  vfray::HostMesh m;
  vtkDataArray* s = g->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
  {
    double x[3];
    g->GetPoint(i, x);
    for (int k = 0; k < 3; ++k)
      m.points.push_back(float(x[k]));
    m.scalars.push_back(float(s->GetComponent(i, 0)));
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    g->GetCellPoints(c, ids);
    for (int k = 0; k < 4; ++k)
      m.tets.push_back(ids->GetId(k));
  }
  return m;
}

/// The renderer's camera as a vfray::CameraDesc for a w x h image: the rays through the
/// centres of a w x h viewport, which are those of vtkVFRayMapper's image of that size
/// (at ImageSampleDistance 1, the window's pixel centres).
inline vfray::CameraDesc cameraOf(vtkRenderer* ren, int w, int h)
{
  return vtkvfray::cameraFromVTK(ren->GetActiveCamera(), w, h, double(w) / double(h));
}

/// The framebuffer as premultiplied RGBA floats (alpha 0: not read), row 0 at the bottom.
/// An unlit black square of half-size `halfSize` through the camera's focal point,
/// facing the camera: opaque geometry for IntermixIntersectingGeometry, whose distance
/// along each ray the tests know exactly.
inline void addFacingPlane(vtkRenderer* ren, double halfSize)
{
  vtkCamera* cam = ren->GetActiveCamera();
  const glm::dvec3 f(cam->GetFocalPoint()[0], cam->GetFocalPoint()[1], cam->GetFocalPoint()[2]);
  const glm::dvec3 eye(cam->GetPosition()[0], cam->GetPosition()[1], cam->GetPosition()[2]);
  const glm::dvec3 up(cam->GetViewUp()[0], cam->GetViewUp()[1], cam->GetViewUp()[2]);
  const glm::dvec3 fwd = glm::normalize(f - eye);
  const glm::dvec3 right = glm::normalize(glm::cross(fwd, up));
  const glm::dvec3 u = halfSize * right, v = halfSize * glm::cross(right, fwd);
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
  ren->AddActor(actor);
}

/// An image's RGB (8-bit) as flat RGBA floats (alpha 0), row 0 at the bottom.
inline std::vector<float> rgbFloats(vtkImageData* im)
{
  vtkDataArray* px = im->GetPointData()->GetScalars();
  std::vector<float> out(4 * std::size_t(px->GetNumberOfTuples()), 0.0f);
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 3; ++k)
      out[4 * std::size_t(i) + k] = float(px->GetComponent(i, k) / 255.0);
  return out;
}

inline std::vector<float> grab(vtkRenderWindow* win)
{
  vtkNew<vtkWindowToImageFilter> w2i;
  w2i->SetInput(win);
  w2i->SetInputBufferTypeToRGB();
  w2i->Update();
  return rgbFloats(w2i->GetOutput());
}

/// The mapper's last image as flat RGBA floats.
inline std::vector<float> lastImage(vtkVFRayMapper* m)
{
  vtkNew<vtkFloatArray> a;
  m->GetLastImage(a);
  return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
}

inline std::vector<float> flat(const vfray::Image& img)
{
  std::vector<float> v;
  for (const glm::vec4& c : img.rgba)
    for (int k = 0; k < 4; ++k)
      v.push_back(c[k]);
  return v;
}

/// The largest alpha of a flat RGBA image: how far the image is from empty.
inline float maxAlpha(const std::vector<float>& img)
{
  float a = 0.0f;
  for (std::size_t p = 3; p < img.size(); p += 4)
    a = std::max(a, img[p]);
  return a;
}

/// RMSE and max over RGB of two flat RGBA images.
struct Error
{
  double rmse = 0.0, max = 0.0;
};
inline Error rgbError(const std::vector<float>& a, const std::vector<float>& b)
{
  Error e;
  if (a.size() != b.size() || a.empty())
    return { INFINITY, INFINITY };
  double sum = 0.0;
  for (std::size_t p = 0; p < a.size(); p += 4)
    for (int k = 0; k < 3; ++k)
    {
      const double d = double(a[p + k]) - double(b[p + k]);
      sum += d * d;
      e.max = std::max(e.max, std::fabs(d));
    }
  e.rmse = std::sqrt(sum / (3.0 * double(a.size() / 4)));
  return e;
}
inline std::vector<float> toFloat(const std::vector<double>& v)
{
  return std::vector<float>(v.begin(), v.end());
}

/// Collects the messages of error (or warning) events of an object.
class EventLog
{
public:
  explicit EventLog(vtkObject* o, unsigned long event = vtkCommand::ErrorEvent)
  {
    Callback->SetCallback(&EventLog::on);
    Callback->SetClientData(this);
    o->AddObserver(event, Callback);
  }
  std::vector<std::string> messages;
  bool contains(const std::string& s) const
  {
    for (const std::string& m : messages)
      if (m.find(s) != std::string::npos)
        return true;
    return false;
  }
  std::string all() const
  {
    std::string s;
    for (const std::string& m : messages)
      s += m + "\n";
    return s;
  }

private:
  static void on(vtkObject*, unsigned long, void* client, void* data)
  {
    static_cast<EventLog*>(client)->messages.push_back(data ? static_cast<const char*>(data) : "");
  }
  vtkNew<vtkCallbackCommand> Callback;
};

/// One offscreen window for the whole test program. Opening many X connections one
/// after another makes Xvfb refuse one now and then (seen with plain VTK windows, about
/// one in two hundred), so the tests open one and swap renderers in it.
inline vtkRenderWindow* sharedWindow()
{
  static vtkSmartPointer<vtkRenderWindow> window = [] {
    auto w = vtkSmartPointer<vtkRenderWindow>::New();
    w->SetOffScreenRendering(1);
    w->SetMultiSamples(0);
    return w;
  }();
  return window;
}

/// Empties the shared window and sizes it.
inline vtkRenderWindow* freshWindow(int w, int h)
{
  vtkRenderWindow* win = sharedWindow();
  win->GetRenderers()->RemoveAllItems();
  win->SetSize(w, h);
  return win;
}

/// One volume in the (shared) offscreen window, sized w x h; its mapper asks for the
/// backend under test.
struct Stage
{
  vtkNew<vtkVFRayMapper> mapper;
  vtkNew<vtkVolume> volume;
  vtkNew<vtkRenderer> renderer;
  vtkRenderWindow* window = nullptr;

  Stage(vtkDataSet* grid, vtkVolumeProperty* property, int w, int h)
  {
    mapper->SetInputData(grid);
    mapper->AutoAdjustSampleDistancesOff();
    useTestBackend(mapper);
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    renderer->AddVolume(volume);
    size[0] = w;
    size[1] = h;
    show();
  }
  /// The window shows this stage alone.
  void show()
  {
    window = freshWindow(size[0], size[1]);
    window->AddRenderer(renderer);
  }
  int size[2] = { 0, 0 };
  ~Stage() { window->RemoveRenderer(renderer); }
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;

  /// VTK's view of the acceptance scenes: ResetCamera, then azimuth and elevation.
  void orbit(double az, double el)
  {
    renderer->ResetCamera();
    renderer->GetActiveCamera()->Azimuth(az);
    renderer->GetActiveCamera()->Elevation(el);
    renderer->ResetCameraClippingRange();
  }
};

} // namespace mapper_test
