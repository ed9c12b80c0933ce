// vfray-convert: writes a VF-Ray scene snapshot (vfray/scene.h) from anything VTK reads.
//
//   vfray-convert INPUT -o OUT.vfs [options]
//   vfray-convert --plot3d XYZFILE QFILE -o OUT.vfs [options]
//
// The input becomes the grid vtkVFRayMapper takes: an unstructured grid as it is, any
// other dataset tetrahedralized by vtkDataSetTriangleFilter (as ParaView does for its
// unstructured volume mappers), the leaf datasets of a composite input (a multiblock
// .vtm, PLOT3D's blocks) each so and merged into one (vtkAppendFilter, coincident points
// merged). That grid goes through the mapper's own conversion (vtkvfray::convertInput,
// vtkVFRayMapper/mapper_input.h): the same tets, float points and float scalars, one per
// point or one per tet (cell scalars: a version-2 snapshot), as the mapper renders. The
// scalars: --array NAME (a point array, else a cell array), else the active point
// scalars, else the active cell scalars; of a multi-component array its magnitude (as
// ParaView colours vectors), or one component with --component K.
//
// The camera is VTK's own: a vtkRenderer of aspect W/H with a default vtkCamera at the
// given view angle, ResetCamera(bounds), Azimuth, Elevation (ResetCamera forces a view
// angle of 30 degrees; the given one is set again after it). It is cross-checked against
// vfray::orbitCamera, the library's re-implementation of the same steps.
#include "camera_from_vtk.h"
#include "mapper_input.h"

#include "vfray/error.h"
#include "vfray/host_memory.h"
#include "vfray/scene.h"

#include <vtkAppendFilter.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkDataSetReader.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkExecutive.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLGenericDataObjectReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <new>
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
  std::string array;  // empty: the active point scalars, else the active cell scalars
  int component = -1; // -1: the magnitude of a multi-component array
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
        "INPUT: .vtk (legacy), or any VTK XML file (.vtu, .vti, .vts, .vtr, .pvtu, ...);\n"
        "a multiblock (.vtm) has its datasets merged into one. --plot3d reads a PLOT3D grid\n"
        "and solution (density, scalar function 100; all blocks, merged).\n"
        "\n"
        "options:\n"
        "  -o, --output OUT.vfs   snapshot to write (required)\n"
        "  --array NAME           the array to render: a point array of that name, else a\n"
        "                         cell array (default: the active point scalars, else the\n"
        "                         active cell scalars)\n"
        "  --component K          of a multi-component array, component K (default: the\n"
        "                         magnitude of each tuple)\n"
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
    else if (a == "--component")
    {
      const std::string k = value(i);
      char* end = nullptr;
      const long v = std::strtol(k.c_str(), &end, 10);
      if (k.empty() || *end != '\0' || v < 0 || v > std::numeric_limits<int>::max())
        fail("option --component: '" + k +
          "' is not a component number (0, 1, ...); leave --component out for "
          "the magnitude");
      o.component = int(v);
    }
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
vtkSmartPointer<vtkDataObject> detached(vtkDataObject* d)
{
  auto copy = vtkSmartPointer<vtkDataObject>::Take(d->NewInstance());
  copy->ShallowCopy(d);
  return copy;
}

/// What the reader gives: a dataset, or a composite dataset (PLOT3D's blocks, a .vtm).
vtkSmartPointer<vtkDataObject> readInput(const Options& o, std::string& description)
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
    if (!mb || mb->GetNumberOfBlocks() == 0)
      fail("PLOT3D '" + o.plot3dXYZ + "': the reader produced no block");
    description = "PLOT3D " + o.plot3dXYZ;
    return detached(mb);
  }

  requireReadable(o.input);
  vtkSmartPointer<vtkDataObject> out;
  if (endsWith(o.input, ".vtk"))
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
    // The reader it delegates to reports its errors itself, not through this one: the
    // pipeline's outcome says whether it read the file.
    if (!reader->GetExecutive()->Update(0))
      fail("VTK's reader could not read '" + o.input + "' (its messages above say where): is the file whole, " +
        "and of the format its name says?");
    out = reader->GetOutputDataObject(0);
  }
  errors.check("reading '" + o.input + "'");
  if (!out)
    fail("'" + o.input + "': no VTK reader produced a dataset from it");
  if (!vtkDataSet::SafeDownCast(out) && !vtkCompositeDataSet::SafeDownCast(out))
    fail("'" + o.input + "' holds a " + out->GetClassName() + ", not a VTK dataset or a composite of datasets");
  description = o.input;
  return detached(out);
}

/// A dataset as vtkVFRayMapper takes it: an unstructured grid as it is (the mapper splits
/// its cells), any other dataset tetrahedralized by vtkDataSetTriangleFilter.
vtkSmartPointer<vtkUnstructuredGridBase> unstructured(vtkDataSet* ds, const std::string& input)
{
  if (auto* ug = vtkUnstructuredGridBase::SafeDownCast(ds))
    return ug;
  // VTK's filter does not survive running out of memory: refused before it starts.
  vfray::checkHostMemory(
    vtkvfray::conversionBytes(double(ds->GetNumberOfCells()), double(ds->GetNumberOfPoints()), true),
    "out of host memory tetrahedralizing '" + input + "' (" + std::to_string(ds->GetNumberOfCells()) + " cells)",
    vtkvfray::kOutOfMemoryAdvice);
  ErrorCatcher errors;
  vtkNew<vtkDataSetTriangleFilter> tetra;
  errors.watch(tetra);
  tetra->SetInputData(ds);
  tetra->Update();
  errors.check("tetrahedralizing '" + input + "'");
  vtkSmartPointer<vtkUnstructuredGridBase> out = tetra->GetOutput();
  return out;
}

/// The input as one grid: a dataset as unstructured() makes it; of a composite dataset
/// every leaf so, merged into one vtkUnstructuredGrid (vtkAppendFilter, exactly
/// coincident points merged, so that blocks sharing points join there; the merged grid
/// keeps the point and cell arrays that every block has). One leaf is taken as it is.
/// `blocks` receives the number of leaf datasets (0 for a dataset).
vtkSmartPointer<vtkUnstructuredGridBase> inputGrid(vtkDataObject* data, const std::string& input, int& blocks)
{
  blocks = 0;
  auto* composite = vtkCompositeDataSet::SafeDownCast(data);
  if (!composite)
    return unstructured(vtkDataSet::SafeDownCast(data), input);
  std::vector<vtkSmartPointer<vtkUnstructuredGridBase>> leaves;
  vtkSmartPointer<vtkCompositeDataIterator> it =
    vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    auto* ds = vtkDataSet::SafeDownCast(leaf);
    if (!ds)
      fail("'" + input + "': block " + std::to_string(leaves.size()) + " is a " + leaf->GetClassName() +
        ", not a VTK dataset");
    leaves.push_back(unstructured(ds, input));
  }
  blocks = int(leaves.size());
  if (leaves.empty())
    fail("'" + input + "' holds a " + data->GetClassName() + " without any dataset");
  if (leaves.size() == 1)
    return leaves[0];
  ErrorCatcher errors;
  vtkNew<vtkAppendFilter> merge;
  errors.watch(merge);
  merge->MergePointsOn();
  for (const auto& leaf : leaves)
    merge->AddInputData(leaf);
  merge->Update();
  errors.check("merging the " + std::to_string(leaves.size()) + " blocks of '" + input + "'");
  vtkSmartPointer<vtkUnstructuredGridBase> out = merge->GetOutput();
  return out;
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

/// The scalars the scene is coloured by, as the mapper is given them: the array, whether
/// it is cell data, and the component (vtkvfray::kMagnitude: the magnitude).
struct Scalars
{
  vtkDataArray* array = nullptr;
  bool cells = false;
  int component = 0;
  std::string label; ///< what is rendered, for the summary
};

/// The named array (a point array, else a cell array), else the active point scalars,
/// else the active cell scalars; of a multi-component array its magnitude, or the
/// component asked for.
Scalars chooseScalars(vtkDataSet* ds, const Options& o, const std::string& input, int blocks)
{
  vtkPointData* pd = ds->GetPointData();
  vtkCellData* cd = ds->GetCellData();
  const std::string arrays = "point arrays: " + arrayList(pd) + "; cell arrays: " + arrayList(cd);
  const std::string merged = blocks > 1
    ? " (of its " + std::to_string(blocks) + " blocks merged, which keep the arrays that every block has)"
    : "";
  Scalars s;
  if (!o.array.empty())
  {
    s.array = pd->GetArray(o.array.c_str());
    if (!s.array)
    {
      s.array = cd->GetArray(o.array.c_str());
      s.cells = s.array != nullptr;
    }
    if (!s.array)
      fail("'" + input + "'" + merged + " has no point or cell array '" + o.array + "' (" + arrays + ")");
  }
  else if ((s.array = pd->GetScalars()))
    s.cells = false;
  else if ((s.array = cd->GetScalars()))
    s.cells = true;
  else if (arrayList(pd) == "none" && arrayList(cd) == "none")
    fail("'" + input + "'" + merged +
      " has no point or cell array to render: a volume is coloured by the scalars of one (add a point or cell array "
      "to the file)");
  else
    fail("'" + input + "'" + merged + " has no active point or cell scalars; choose an array with --array NAME (" +
      arrays + ")");

  const std::string name = s.array->GetName() ? s.array->GetName() : "";
  const std::string kind = s.cells ? "cell" : "point";
  const int n = s.array->GetNumberOfComponents();
  if (o.component >= n)
    fail("--component " + std::to_string(o.component) + ": the " + kind + " array '" + name + "' has " +
      std::to_string(n) +
      (n == 1
          ? " component: the only one is 0"
          : " components: give K from 0 to " + std::to_string(n - 1) + ", or leave --component out for the magnitude"));
  if (n == 1)
  {
    s.component = 0;
    s.label = kind + " scalars '" + name + "'";
  }
  else if (o.component < 0)
  {
    s.component = vtkvfray::kMagnitude;
    s.label = "the magnitude of the " + std::to_string(n) + "-component " + kind + " array '" + name + "'";
  }
  else
  {
    s.component = o.component;
    s.label = "component " + std::to_string(o.component) + " of the " + std::to_string(n) + "-component " + kind +
      " array '" + name + "'";
  }
  return s;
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
  vtkSmartPointer<vtkDataObject> data = readInput(o, input);
  int blocks = 0;
  vtkSmartPointer<vtkUnstructuredGridBase> grid = inputGrid(data, input, blocks);
  const Scalars scalars = chooseScalars(grid, o, input, blocks);

  // The mapper's conversion: its tets (cells split, cells that are not 3D and collapsed
  // tets left out), points and scalars.
  vfray::Scene scene;
  vfray::HostMesh& mesh = scene.mesh;
  std::size_t collapsed = 0, leftOut = 0;
  std::string leftOutTypes;
  try
  {
    mesh = vtkvfray::convertInput(grid, scalars.array, scalars.cells, scalars.component, {}, nullptr, nullptr,
      &collapsed, nullptr, &leftOut, &leftOutTypes);
  }
  catch (const vfray::Error& e)
  {
    fail("'" + input + "': " + e.what());
  }
  catch (const std::bad_alloc&)
  {
    fail("'" + input + "': " + vtkvfray::outOfMemoryConverting(grid) + ": " + vtkvfray::kOutOfMemoryAdvice);
  }
  if (mesh.tets.empty())
    fail("'" + input + "': no tetrahedra are left (every one repeats a point)");
  if (leftOut)
    std::cerr << "vfray-convert: warning: left out " << leftOut << " cells that are not 3D (" << leftOutTypes
              << "): a volume is drawn of its 3D cells\n";
  if (collapsed)
    std::cerr << "vfray-convert: warning: left out " << collapsed
              << " tetrahedra that repeat a point (collapsed cells, for example from merged coincident points)\n";

  const std::vector<float>& values = scalars.cells ? mesh.cellScalars : mesh.scalars;
  const auto range = std::minmax_element(values.begin(), values.end()); // finite: convertInput checks
  const float smin = *range.first, smax = *range.second;
  if (smin == smax)
    std::cerr << "vfray-convert: warning: the scalars (" << scalars.label
              << ") are constant; the transfer function has an empty range\n";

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
  std::printf("vfray-convert: %s -> %s: %zu points, %zu tets, %s [%.9g, %.9g], "
              "camera %dx%d %s position %s focal point %s view up %s view angle %.9g "
              "parallel scale %.9g (orbitCamera %s VTK, max rel diff %.3g)\n",
    input.c_str(), o.output.c_str(), mesh.numPoints(), mesh.numTets(), scalars.label.c_str(), double(smin),
    double(smax), c.width, c.height, c.parallel ? "parallel" : "perspective", vec(c.position).c_str(),
    vec(c.focalPoint).c_str(), vec(c.viewUp).c_str(), c.viewAngle, c.parallelScale,
    diff <= 1e-6 ? "matches" : "DIFFERS FROM", diff);
  return 0;
}

} // namespace

int main(int argc, char* argv[])
{
  try
  {
    return run(argc, argv);
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << "vfray-convert: error: out of host memory: free memory, or convert a smaller mesh\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "vfray-convert: error: " << e.what() << "\n";
    return 1;
  }
}
