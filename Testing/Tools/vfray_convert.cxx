// vfray-convert: writes a VF-Ray scene snapshot (vfray/scene.h) from anything VTK reads.
//
//   vfray-convert INPUT -o OUT.vfs [options]
//   vfray-convert --plot3d XYZFILE QFILE -o OUT.vfs [options]
//
// The input is tetrahedralized (vtkDataSetTriangleFilter, tetrahedra only); points go
// out as float, the chosen point scalars (first component) as float, the tets as int64.
// The camera is VTK's own: a vtkRenderer of aspect W/H with a default vtkCamera at the
// given view angle, ResetCamera(bounds), Azimuth, Elevation (ResetCamera forces a view
// angle of 30 degrees; the given one is set again after it). It is cross-checked against
// vfray::orbitCamera, the library's re-implementation of the same steps.
#include "camera_from_vtk.h"

#include "vfray/error.h"
#include "vfray/scene.h"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkDataSetReader.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkIdList.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLGenericDataObjectReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{

struct Options
{
  std::string input;
  std::string plot3dXYZ;
  std::string plot3dQ;
  std::string output;
  std::string array; // empty: the active point scalars
  int width = 512;
  int height = 512;
  double azimuth = 30.0;
  double elevation = 20.0;
  double viewAngle = 30.0;
  bool parallel = false;
  float opacity = 0.6f;
  float unitDistance = 0.5f;
};

void usage(std::ostream& os)
{
  os << "usage: vfray-convert INPUT -o OUT.vfs [options]\n"
        "       vfray-convert --plot3d XYZFILE QFILE -o OUT.vfs [options]\n"
        "\n"
        "INPUT: .vtu (XML unstructured grid), .vtk (legacy), or any other VTK XML dataset\n"
        "(.vti, .vts, .vtr, .vtp, .pvtu, ...). --plot3d reads a PLOT3D grid and solution\n"
        "(density, scalar function 100; block 0).\n"
        "\n"
        "options:\n"
        "  -o, --output OUT.vfs   snapshot to write (required)\n"
        "  --array NAME           point array to use (default: the active point scalars;\n"
        "                         first component)\n"
        "  --size WxH             image size (default 512x512)\n"
        "  --azimuth A            degrees (default 30)\n"
        "  --elevation E          degrees (default 20)\n"
        "  --view-angle V         vertical view angle, degrees (default 30)\n"
        "  --parallel             parallel projection\n"
        "  --opacity MAX          opacity at the top of the scalar range (default 0.6)\n"
        "  --unit-distance D      scalar opacity unit distance (default 0.5)\n"
        "  -h, --help             this text\n";
}

[[noreturn]] void fail(const std::string& message)
{
  throw vfray::Error(message);
}

double parseDouble(const std::string& option, const std::string& text)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    fail("option " + option + ": '" + text + "' is not a finite number");
  return v;
}

Options parseArgs(int argc, char* argv[])
{
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc)
      fail(std::string("option ") + argv[i] + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help")
    {
      usage(std::cout);
      std::exit(0);
    }
    else if (a == "-o" || a == "--output")
      o.output = value(i);
    else if (a == "--plot3d")
    {
      if (i + 2 >= argc)
        fail("option --plot3d needs two files: XYZFILE QFILE");
      o.plot3dXYZ = argv[++i];
      o.plot3dQ = argv[++i];
    }
    else if (a == "--array")
      o.array = value(i);
    else if (a == "--size")
    {
      const std::string s = value(i);
      int w = 0, h = 0;
      char extra = 0;
      if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0)
        fail("option --size: '" + s + "' is not WxH with positive W and H");
      o.width = w;
      o.height = h;
    }
    else if (a == "--azimuth")
      o.azimuth = parseDouble(a, value(i));
    else if (a == "--elevation")
      o.elevation = parseDouble(a, value(i));
    else if (a == "--view-angle")
    {
      o.viewAngle = parseDouble(a, value(i));
      if (!(o.viewAngle > 0.0 && o.viewAngle < 180.0))
        fail("option --view-angle: must be in (0, 180) degrees");
    }
    else if (a == "--parallel")
      o.parallel = true;
    else if (a == "--opacity")
    {
      const double v = parseDouble(a, value(i));
      if (v < 0.0)
        fail("option --opacity: must not be negative");
      o.opacity = float(v);
    }
    else if (a == "--unit-distance")
    {
      const double v = parseDouble(a, value(i));
      if (!(v > 0.0))
        fail("option --unit-distance: must be positive");
      o.unitDistance = float(v);
    }
    else if (!a.empty() && a[0] == '-')
      fail("unknown option '" + a + "' (see --help)");
    else if (o.input.empty())
      o.input = a;
    else
      fail("more than one input file given ('" + o.input + "' and '" + a + "')");
  }
  if (o.input.empty() == o.plot3dXYZ.empty())
    fail("give exactly one input: a file, or --plot3d XYZFILE QFILE (see --help)");
  if (o.output.empty())
    fail("no output file: give -o OUT.vfs");
  return o;
}

void requireReadable(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
    fail("cannot open input file '" + path + "'");
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  if (s.size() < suffix.size())
    return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

/// Collects the error messages VTK algorithms emit, so that a failed read becomes a
/// clear error rather than a message on the output window and an empty dataset.
class ErrorCatcher
{
public:
  ErrorCatcher()
  {
    Callback->SetCallback(&ErrorCatcher::onError);
    Callback->SetClientData(this);
  }
  void watch(vtkObject* o) { o->AddObserver(vtkCommand::ErrorEvent, Callback); }
  void check(const std::string& what) const
  {
    if (!Messages.empty())
      fail(what + " failed: " + Messages);
  }

private:
  static void onError(vtkObject*, unsigned long, void* client, void* callData)
  {
    auto* self = static_cast<ErrorCatcher*>(client);
    std::string m = callData ? static_cast<const char*>(callData) : "unknown error";
    while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
      m.pop_back();
    if (!self->Messages.empty())
      self->Messages += "; ";
    self->Messages += m;
  }
  vtkNew<vtkCallbackCommand> Callback;
  std::string Messages;
};

/// A shallow copy that no longer refers to the reader that made it.
vtkSmartPointer<vtkDataSet> detached(vtkDataSet* ds)
{
  auto copy = vtkSmartPointer<vtkDataSet>::Take(ds->NewInstance());
  copy->ShallowCopy(ds);
  return copy;
}

vtkSmartPointer<vtkDataSet> readInput(const Options& o, std::string& description)
{
  ErrorCatcher errors;
  if (!o.plot3dXYZ.empty())
  {
    requireReadable(o.plot3dXYZ);
    requireReadable(o.plot3dQ);
    vtkNew<vtkMultiBlockPLOT3DReader> reader;
    errors.watch(reader);
    reader->SetXYZFileName(o.plot3dXYZ.c_str());
    reader->SetQFileName(o.plot3dQ.c_str());
    reader->AutoDetectFormatOn();
    reader->SetScalarFunctionNumber(100); // density
    reader->Update();
    errors.check("reading PLOT3D '" + o.plot3dXYZ + "', '" + o.plot3dQ + "'");
    vtkMultiBlockDataSet* mb = reader->GetOutput();
    vtkDataSet* block = mb && mb->GetNumberOfBlocks() > 0 ? vtkDataSet::SafeDownCast(mb->GetBlock(0)) : nullptr;
    if (!block)
      fail("PLOT3D '" + o.plot3dXYZ + "': the reader produced no block 0");
    description = "PLOT3D " + o.plot3dXYZ;
    return detached(block);
  }

  requireReadable(o.input);
  vtkSmartPointer<vtkDataObject> out;
  if (endsWith(o.input, ".vtu"))
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    errors.watch(reader);
    reader->SetFileName(o.input.c_str());
    reader->Update();
    out = reader->GetOutputDataObject(0);
  }
  else if (endsWith(o.input, ".vtk"))
  {
    vtkNew<vtkDataSetReader> reader;
    errors.watch(reader);
    reader->SetFileName(o.input.c_str());
    reader->Update();
    out = reader->GetOutputDataObject(0);
  }
  else
  {
    vtkNew<vtkXMLGenericDataObjectReader> reader;
    errors.watch(reader);
    reader->SetFileName(o.input.c_str());
    reader->Update();
    out = reader->GetOutputDataObject(0);
  }
  errors.check("reading '" + o.input + "'");
  if (!out)
    fail("'" + o.input + "': no VTK reader produced a dataset from it");
  if (vtkCompositeDataSet::SafeDownCast(out))
    fail(
      "'" + o.input + "' holds a composite dataset (" + out->GetClassName() + "); only single datasets are supported");
  vtkDataSet* ds = vtkDataSet::SafeDownCast(out);
  if (!ds)
    fail("'" + o.input + "' holds a " + out->GetClassName() + ", not a VTK dataset");
  description = o.input;
  return detached(ds);
}

std::string arrayList(vtkFieldData* fd)
{
  std::string s;
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
  {
    const char* name = fd->GetArrayName(i);
    if (!fd->GetArray(i))
      continue; // not a numeric array
    s += (s.empty() ? "" : ", ") + std::string("'") + (name ? name : "(unnamed)") + "'";
  }
  return s.empty() ? "none" : s;
}

/// The point array the scene colours by: the named one, else the active scalars.
vtkDataArray* chooseScalars(vtkDataSet* ds, const std::string& name, const std::string& input)
{
  vtkPointData* pd = ds->GetPointData();
  vtkCellData* cd = ds->GetCellData();
  if (!name.empty())
  {
    if (vtkDataArray* a = pd->GetArray(name.c_str()))
      return a;
    if (cd->GetArray(name.c_str()))
      fail("'" + input + "': '" + name + "' is a cell array; cell scalars are not supported yet");
    fail("'" + input + "' has no point array '" + name + "' (point arrays: " + arrayList(pd) + ")");
  }
  if (vtkDataArray* a = pd->GetScalars())
    return a;
  if (cd->GetScalars())
    fail("'" + input + "' has cell scalars only; cell scalars are not supported yet");
  fail("'" + input + "' has no active point scalars; choose a point array with --array NAME " +
    "(point arrays: " + arrayList(pd) + ")");
}

/// VTK's camera for these bounds: what a vtkRenderWindow of W x H shows after
/// SetViewAngle(V), ResetCamera, SetViewAngle(V), Azimuth(A), Elevation(E).
vfray::CameraDesc orbitCameraOfVTK(const double bounds[6], const Options& o)
{
  vtkNew<vtkRenderer> renderer;
  // Without a window ComputeAspect keeps the aspect set here; ResetCamera reads it.
  renderer->SetAspect(double(o.width) / double(o.height), 1.0);
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->SetViewAngle(o.viewAngle);
  cam->SetParallelProjection(o.parallel ? 1 : 0);
  renderer->ResetCamera(bounds);
  // vtkRenderer::ResetCamera fits the distance at, and sets, a view angle of 30 degrees
  // whatever the camera had ("reset the perspective zoom"); set V again afterwards, as a
  // VTK program must. For V != 30 the result is a zoom of the 30-degree fit.
  cam->SetViewAngle(o.viewAngle);
  cam->Azimuth(o.azimuth);
  cam->Elevation(o.elevation);

  return vtkvfray::cameraFromVTK(cam, o.width, o.height, double(o.width) / double(o.height));
}

/// Largest relative difference between two cameras: points against the viewing
/// distance, view up against its length, the scalars against themselves.
double cameraDifference(const vfray::CameraDesc& a, const vfray::CameraDesc& ref)
{
  const double L = std::max(glm::length(ref.position - ref.focalPoint), 1e-300);
  double d = glm::length(a.position - ref.position) / L;
  d = std::max(d, glm::length(a.focalPoint - ref.focalPoint) / L);
  d = std::max(d, glm::length(a.viewUp - ref.viewUp) / std::max(glm::length(ref.viewUp), 1e-300));
  d = std::max(d, std::fabs(a.viewAngle - ref.viewAngle) / ref.viewAngle);
  d = std::max(d, std::fabs(a.parallelScale - ref.parallelScale) / ref.parallelScale);
  return d;
}

std::string vec(const glm::dvec3& v)
{
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return buf;
}

int run(int argc, char* argv[])
{
  const Options o = parseArgs(argc, argv);

  std::string input;
  vtkSmartPointer<vtkDataSet> ds = readInput(o, input);

  // Name and check the scalars before tetrahedralizing, so that a missing array fails
  // fast; the filter passes point data through.
  const std::string scalarName = [&] {
    vtkDataArray* a = chooseScalars(ds, o.array, input);
    return std::string(a->GetName() ? a->GetName() : "");
  }();

  ErrorCatcher errors;
  vtkNew<vtkDataSetTriangleFilter> tetra;
  errors.watch(tetra);
  tetra->SetInputData(ds);
  tetra->TetrahedraOnlyOn();
  tetra->Update();
  errors.check("tetrahedralizing '" + input + "'");
  vtkUnstructuredGrid* ug = tetra->GetOutput();

  vtkDataArray* scalars =
    scalarName.empty() ? ug->GetPointData()->GetScalars() : ug->GetPointData()->GetArray(scalarName.c_str());
  if (!scalars)
    fail("'" + input + "': the point scalars were lost in tetrahedralization");

  const std::string scalarLabel = "'" + scalarName + "'" +
    (scalars->GetNumberOfComponents() > 1 ? " (component 0 of " + std::to_string(scalars->GetNumberOfComponents()) + ")"
                                          : std::string());

  vfray::Scene scene;
  vfray::HostMesh& mesh = scene.mesh;

  // Tets.
  const vtkIdType numCells = ug->GetNumberOfCells();
  vtkCellArray* cells = ug->GetCells();
  vtkNew<vtkIdList> scratch;
  mesh.tets.reserve(std::size_t(numCells) * 4);
  vtkIdType skipped = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    cells->GetCellAtId(c, n, ids, scratch);
    if (ug->GetCellType(c) != VTK_TETRA || n != 4)
    {
      ++skipped;
      continue;
    }
    for (int k = 0; k < 4; ++k)
      mesh.tets.push_back(int64_t(ids[k]));
  }
  if (mesh.tets.empty())
    fail("'" + input + "': tetrahedralization gave no tetrahedra (the input has no 3D cells)");
  if (skipped)
    std::cerr << "vfray-convert: warning: skipped " << skipped << " non-tetrahedral cells\n";

  // Points, as float.
  const vtkIdType numPoints = ug->GetNumberOfPoints();
  vtkPoints* pts = ug->GetPoints();
  mesh.points.resize(std::size_t(numPoints) * 3);
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    double x[3];
    pts->GetPoint(i, x);
    for (int k = 0; k < 3; ++k)
      mesh.points[std::size_t(i) * 3 + k] = float(x[k]);
  }

  // Scalars, first component, as float.
  mesh.scalars.resize(std::size_t(numPoints));
  float smin = std::numeric_limits<float>::infinity();
  float smax = -std::numeric_limits<float>::infinity();
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    const float s = float(scalars->GetComponent(i, 0));
    mesh.scalars[std::size_t(i)] = s;
    if (std::isfinite(s))
    {
      smin = std::min(smin, s);
      smax = std::max(smax, s);
    }
  }
  if (!(smin <= smax))
    fail("'" + input + "': the scalars '" + scalarName + "' have no finite value");
  if (smin == smax)
    std::cerr << "vfray-convert: warning: the scalars '" << scalarName
              << "' are constant; the transfer function has an empty range\n";

  scene.tf = vfray::rainbowTF(smin, smax, o.opacity, o.unitDistance);

  // Camera: VTK's, on the bounds of the points we store (float, as VTK holds them
  // for Blunt Fin; ResetCamera without arguments would use the same).
  double bounds[6];
  vfray::meshBounds(mesh, bounds);
  scene.camera = orbitCameraOfVTK(bounds, o);

  vfray::CameraDesc ours = vfray::orbitCamera(mesh, o.azimuth, o.elevation, o.viewAngle, o.width, o.height);
  ours.parallel = o.parallel;
  const double diff = cameraDifference(ours, scene.camera);
  if (!(diff <= 1e-6))
  {
    std::cerr << "vfray-convert: warning: vfray::orbitCamera disagrees with VTK's camera "
              << "(max relative difference " << diff << "): ours position " << vec(ours.position) << " focal point "
              << vec(ours.focalPoint) << " view up " << vec(ours.viewUp) << " parallel scale " << ours.parallelScale
              << "\n";
  }

  vfray::Camera::fromDesc(scene.camera); // throws for a degenerate camera (elevation 90)
  vfray::writeSnapshot(o.output, scene);

  const vfray::CameraDesc& c = scene.camera;
  std::printf("vfray-convert: %s -> %s: %zu points, %zu tets, scalars %s [%.9g, %.9g], "
              "camera %dx%d %s position %s focal point %s view up %s view angle %.9g "
              "parallel scale %.9g (orbitCamera %s VTK, max rel diff %.3g)\n",
    input.c_str(), o.output.c_str(), mesh.numPoints(), mesh.numTets(), scalarLabel.c_str(), double(smin), double(smax),
    c.width, c.height, c.parallel ? "parallel" : "perspective", vec(c.position).c_str(), vec(c.focalPoint).c_str(),
    vec(c.viewUp).c_str(), c.viewAngle, c.parallelScale, diff <= 1e-6 ? "matches" : "DIFFERS FROM", diff);
  return 0;
}

} // namespace

int main(int argc, char* argv[])
{
  try
  {
    return run(argc, argv);
  }
  catch (const std::exception& e)
  {
    std::cerr << "vfray-convert: error: " << e.what() << "\n";
    return 1;
  }
}
