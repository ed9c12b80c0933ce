// The scenes of the regression-image tests (baselines in Testing/Data/Baseline/), shared
// by the test that renders them with the mapper and the test that checks each baseline
// against the reference renderer.
#pragma once

#include "mapper_test_util.h"

#include "vfray/generate.h"

#include <vtkActor.h>
#include <vtkCellType.h>
#include <vtkIdTypeArray.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSphereSource.h>

#include <array>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

namespace mapper_test
{

/// Thrown for a scene whose data is not on this machine (the tests report a skip).
struct SceneDataMissing : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

struct Sphere
{
  glm::dvec3 centre{ 0.0 };
  double radius = 0.0;
  glm::dvec3 color{ 0.8 };
};

struct RegressionScene
{
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  /// The tets the reference renders; by default those of `grid` (which must then hold
  /// tets only).
  std::optional<vfray::HostMesh> referenceMesh;
  vfray::TransferFunction tf;
  int size = 200;
  bool parallel = false;
  bool plane = false;           ///< an opaque black plane through the focal point, facing the camera
  std::optional<Sphere> sphere; ///< an opaque, unlit sphere (IntermixIntersectingGeometry)
  /// Instead of the orbit: position, focal point, view up and view angle.
  std::optional<std::array<glm::dvec3, 3>> camera;
  double viewAngle = 30.0;
  float sampleDistance = 1.0f; ///< the mapper's ImageSampleDistance
};

/// A vfray::HostMesh as a vtkUnstructuredGrid of tets with point scalars `name`, its
/// cells in one array.
inline vtkSmartPointer<vtkUnstructuredGrid> gridOf(const vfray::HostMesh& m, const char* name = "s")
{
  if (m.scalars.size() != m.numPoints())
    throw std::invalid_argument("gridOf: the mesh has no scalar for every point");
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  pts->SetNumberOfPoints(vtkIdType(m.numPoints()));
  std::copy(m.points.begin(), m.points.end(), static_cast<float*>(pts->GetVoidPointer(0)));
  vtkNew<vtkFloatArray> s;
  s->SetName(name);
  s->SetNumberOfTuples(vtkIdType(m.numPoints()));
  std::copy(m.scalars.begin(), m.scalars.end(), s->GetPointer(0));
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(vtkIdType(m.numTets() + 1));
  for (std::size_t t = 0; t <= m.numTets(); ++t)
    offsets->SetValue(vtkIdType(t), vtkIdType(4 * t));
  connectivity->SetNumberOfTuples(vtkIdType(m.tets.size()));
  std::copy(m.tets.begin(), m.tets.end(), connectivity->GetPointer(0));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(pts);
  g->GetPointData()->SetScalars(s);
  g->SetCells(VTK_TETRA, cells);
  return g;
}

/// Blunt Fin, tetrahedralized; SceneDataMissing where the data is not there.
inline vtkSmartPointer<vtkUnstructuredGrid> bluntFin()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = readBluntFin();
  if (!g)
    throw SceneDataMissing("Blunt Fin not available (VFRAY_BLUNTFIN_DIR with bluntfinxyz.bin, bluntfinq.bin)");
  return g;
}

/// An n^3 grid of hexahedra over a sheared box with a linear field. Hex faces are planar
/// and the field is linear, so every tetrahedralization of it is the same volume with the
/// same field: the reference renders the library's own 6-tet split (structuredTets), not
/// the mapper's (vtkDataSetTriangleFilter).
inline glm::dvec3 shearedBox(const glm::dvec3& p)
{
  return { 2.0 * p.x + 0.6 * p.y - 1.3, 1.5 * p.y + 0.4 * p.z - 0.95, 1.2 * p.z - 0.3 * p.x - 0.45 };
}
inline double linearField(const glm::dvec3& x)
{
  return x.x + 2.0 * x.y - 0.7 * x.z;
}
inline vtkSmartPointer<vtkUnstructuredGrid> hexGrid(int n)
{
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  auto id = [n](int i, int j, int k) { return vtkIdType((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        const glm::dvec3 x = shearedBox(glm::dvec3(i, j, k) / double(n));
        const glm::vec3 xf(x); // as structuredTets stores them
        pts->InsertNextPoint(xf.x, xf.y, xf.z);
        s->InsertNextValue(float(linearField(x)));
      }
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(pts);
  g->GetPointData()->SetScalars(s);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType ids[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
          id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        g->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
      }
  return g;
}

inline vfray::TransferFunction rainbowOf(vtkDataSet* g, float maxOpacity, float unitDistance)
{
  double range[2];
  g->GetPointData()->GetScalars()->GetRange(range, 0);
  return vfray::rainbowTF(float(range[0]), float(range[1]), maxOpacity, unitDistance);
}

/// "Wavelet": the tetrahedralized wavelet, perspective. "WaveletPlaneParallel": the same
/// in parallel projection, cut by an opaque plane. "WaveletSphere": cut by an opaque
/// sphere that sticks out of it.
/// "Default", "DefaultParallel", "DefaultSampleDistance2", "DefaultInside": the
/// embedded default scene (vfray::defaultSceneMesh(16), the non-convex C shell of make
/// demo), also in parallel projection, at ImageSampleDistance 2 and with the camera
/// inside its wall. "Hexahedra": a hexahedral grid. "BluntFin": Blunt Fin, 256 x 256 (throws
/// SceneDataMissing without the data).
inline RegressionScene regressionScene(const std::string& name)
{
  RegressionScene s;
  s.tf = vfray::rainbowTF(37.0f, 277.0f, 0.7f, 4.0f);
  if (name.rfind("Wavelet", 0) == 0)
  {
    s.grid = wavelet(10);
    if (name == "Wavelet")
      return s;
    if (name == "WaveletPlaneParallel")
    {
      s.parallel = true;
      s.plane = true;
      return s;
    }
    if (name == "WaveletSphere")
    {
      // Half a cube width behind the centre and off to the side: volume in front of it,
      // and it sticks out of two faces.
      s.sphere = Sphere{ { 3.0, -2.0, -3.0 }, 8.0, { 0.8, 0.8, 0.8 } };
      return s;
    }
  }
  if (name == "Default" || name == "DefaultParallel" || name == "DefaultInside" || name == "DefaultSampleDistance2")
  {
    // As vfray-bench --scene default (make demo): rainbow, opacity 0.6, unit distance 0.2.
    const vfray::HostMesh m = vfray::defaultSceneMesh(16);
    s.grid = gridOf(m);
    s.tf = rainbowOf(s.grid, 0.6f, 0.2f);
    s.parallel = name == "DefaultParallel";
    if (name == "DefaultSampleDistance2")
      s.sampleDistance = 2.0f;
    if (name == "DefaultInside")
    {
      // In the C's wall near its inner side (radius 0.6, at 135 degrees), looking across
      // the hole towards the C's opening (315 degrees): the rays start inside, leave
      // into the hole and enter the shell again, or pass through the opening.
      const glm::dvec3 eye(0.6 * std::cos(0.75 * kPi), 0.6 * std::sin(0.75 * kPi), 0.1);
      s.camera = std::array<glm::dvec3, 3>{ eye, glm::dvec3(0.0, 0.0, 0.0), glm::dvec3(0.0, 0.0, 1.0) };
      s.viewAngle = 70.0;
    }
    return s;
  }
  if (name == "Hexahedra")
  {
    const int n = 6;
    s.grid = hexGrid(n);
    s.referenceMesh = vfray::structuredTets(n, n, n, vfray::HexSplit::Six, shearedBox, linearField);
    s.tf = rainbowOf(s.grid, 0.8f, 0.5f);
    return s;
  }
  if (name == "BluntFin")
  {
    // The acceptance scene of vfray-convert: rainbow, opacity 0.6, unit distance 0.5.
    s.grid = bluntFin();
    s.tf = rainbowOf(s.grid, 0.6f, 0.5f);
    s.size = 256;
    return s;
  }
  throw std::invalid_argument("unknown regression scene '" + name + "'");
}

/// The camera (VTK's ResetCamera, azimuth 30, elevation 20, or the scene's own), the
/// sample distance, the plane and the sphere.
inline void setUp(Stage& st, const RegressionScene& s)
{
  st.orbit(30.0, 20.0);
  st.mapper->SetImageSampleDistance(s.sampleDistance);
  vtkCamera* cam = st.renderer->GetActiveCamera();
  if (s.camera)
  {
    const std::array<glm::dvec3, 3>& c = *s.camera;
    cam->SetPosition(c[0].x, c[0].y, c[0].z);
    cam->SetFocalPoint(c[1].x, c[1].y, c[1].z);
    cam->SetViewUp(c[2].x, c[2].y, c[2].z);
    cam->SetViewAngle(s.viewAngle);
  }
  cam->SetParallelProjection(s.parallel);
  cam->OrthogonalizeViewUp();
  if (s.plane)
    addFacingPlane(st.renderer, 80.0);
  if (s.sphere)
  {
    vtkNew<vtkSphereSource> src;
    src->SetCenter(s.sphere->centre.x, s.sphere->centre.y, s.sphere->centre.z);
    src->SetRadius(s.sphere->radius);
    // Fine enough that the polygons lie within 0.1% of the radius of the sphere the
    // reference intersects.
    src->SetThetaResolution(96);
    src->SetPhiResolution(96);
    vtkNew<vtkPolyDataMapper> pm;
    pm->SetInputConnection(src->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(pm);
    // Unlit: the window shows exactly this colour where the volume is clear.
    actor->GetProperty()->SetColor(s.sphere->color.x, s.sphere->color.y, s.sphere->color.z);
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
      t[std::size_t(j) * c.width + i] = c.parallel ? dist : dist / double(glm::dot(c.ray(i, j).dir, c.forward));
  return t;
}

} // namespace mapper_test
