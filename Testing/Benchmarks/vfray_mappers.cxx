// vfray-mappers (make bench): error against run time of every unstructured-grid volume
// mapper we know, on the same scenes, cameras and transfer functions in one run.
//   vfray-mappers [--size N] [--frames N] [--vtk-frames N] [--slow-frames N]
//     [--threads N] [--scenes a,b,...] [--resample 64,128,256] [--bluntfin DIR]
//     [--mappers vfray,pt,bunyk,zsweep,resample] [--out DIR]
// Scenes: bluntfin (skipped with a message where the data is not there), cshell (the
// embedded default scene), cube (a linear field on the unit cube: analytic reference),
// stiff and transparent (the C shell at unit distance 1e-3 and 1e3), and crater (the
// wavelet with a ball cut out, through VTK's filters; not in the default list).
// Mappers: vtkVFRayMapper for each backend that runs here, integration mode,
// ImageSampleDistance 1 and 2 and early-termination threshold; VTK's projected tetra,
// Bunyk ray caster (default and linear integrator), Z sweep, and resampling to images
// of several sizes drawn by vtkGPUVolumeRayCastMapper.
// Every window is read back as float premultiplied RGBA (bench::FloatTarget) and
// compared with the reference renderer at the window's pixel centres; VF-Ray's own
// image is also compared with the reference at its rays. A slab of constant colour and
// opacity, whose image has a closed form, checks first that each mapper's read-back is
// premultiplied colour and alpha.
// Writes DIR/mappers.csv, DIR/slab.csv and DIR/conditions.txt; Testing/Benchmarks/
// bench_report.py turns them into a table and a plot. Exit status 1 when any image holds
// a NaN or an infinity, or a mapper fails. Run it under an X server (xvfb-run -a).
#include "bench_args.h"
#include "bench_window.h"
#include "regression_scenes.h"

#include "vfray/backend.h"
#include "vfray/backend_cuda.h"

#include "ref_analytic.h"
#include "ref_transfer.h"

#include <vtkClipDataSet.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkRTAnalyticSource.h>
#include <vtkResampleToImage.h>
#include <vtkSphere.h>
#include <vtkUnstructuredGridLinearRayIntegrator.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkUnstructuredGridVolumeZSweepMapper.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVersion.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>
#include <utility>

using namespace mapper_test;

namespace
{

struct Args
{
  int size = 256;
  int frames = 5;     ///< timed frames of VF-Ray
  int vtkFrames = 3;  ///< timed frames of VTK's projected tetra, Bunyk and the image mapper
  int slowFrames = 1; ///< timed frames of Z sweep (tens of seconds each on Blunt Fin)
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> scenes = { "bluntfin", "cshell", "cube", "stiff", "transparent" };
  std::vector<int> resample = { 64, 128, 256 };
  std::vector<std::string> mappers = { "vfray", "pt", "bunyk", "zsweep", "resample" };
  std::string bluntfin;
  std::string out = ".";
};

std::vector<std::string> split(const std::string& s)
{
  std::vector<std::string> v;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty())
      v.push_back(x);
  return v;
}

Args parse(int argc, char** argv)
{
  Args a;
  const auto list = [](std::vector<std::string>& x) { return [&x](const std::string& v) { x = split(v); }; };
  bench::parseOptions(argc, argv,
    { { "--size", bench::intOption(a.size) }, { "--frames", bench::intOption(a.frames) },
      { "--vtk-frames", bench::intOption(a.vtkFrames) }, { "--slow-frames", bench::intOption(a.slowFrames) },
      { "--threads", bench::intOption(a.threads) }, { "--scenes", list(a.scenes) },
      { "--resample",
        [&a](const std::string& v) {
          a.resample.clear();
          for (const std::string& n : split(v))
            a.resample.push_back(std::stoi(n));
        } },
      { "--mappers", list(a.mappers) }, { "--bluntfin", bench::stringOption(a.bluntfin) },
      { "--out", bench::stringOption(a.out) } });
  if (a.size < 8 || a.frames < 1 || a.vtkFrames < 1 || a.slowFrames < 1 || a.threads < 1)
    throw std::invalid_argument("--size must be at least 8; --frames, --vtk-frames, --slow-frames "
                                "and --threads positive");
  for (int n : a.resample)
    if (n < 2)
      throw std::invalid_argument("--resample sizes must be at least 2");
  return a;
}

/// vtkVFRayMapper's integration modes: (value, VTK name) of each row of the library's table.
std::vector<std::pair<int, std::string>> integrationModes()
{
  std::vector<std::pair<int, std::string>> v;
  for (int m = 0; m < vtkVFRayMapper::GetNumberOfIntegrationModes(); ++m)
    v.emplace_back(m, vtkVFRayMapper::GetIntegrationModeAsString(m));
  return v;
}

double cubeField(const glm::dvec3& p)
{
  return p.x + 2.0 * p.y + 3.0 * p.z;
}

constexpr double kSlabX = 0.5123, kSlabY = 0.4871; ///< the slab's view centre

struct BenchScene
{
  std::string name, what;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vfray::TransferFunction tf;
  double (*analytic)(const glm::dvec3&) = nullptr; ///< a field linear on the unit cube
  bool parallel = false;
  std::array<glm::dvec3, 3> camera{}; ///< with parallel: position, focal point, view up
  double parallelScale = 1.0;
};

/// Throws SceneDataMissing for Blunt Fin without its data.
BenchScene makeScene(const std::string& name)
{
  BenchScene s;
  s.name = name;
  if (name == "bluntfin")
  {
    const RegressionScene r = regressionScene("BluntFin");
    s.grid = r.grid;
    s.tf = r.tf;
    s.what = "Blunt Fin (PLOT3D density), rainbow, opacity 0.6, unit distance 0.5";
  }
  else if (name == "cshell" || name == "stiff" || name == "transparent")
  {
    // One grid for the three, so that each is resampled once (ResampledImages).
    static const RegressionScene r = regressionScene("Default");
    s.grid = r.grid;
    s.tf = r.tf;
    s.what = "the embedded C shell (non-convex, smooth field), rainbow, opacity 0.6, unit distance ";
    if (name == "stiff")
      s.tf.unitDistance = 1e-3f;
    if (name == "transparent")
      s.tf.unitDistance = 1e3f;
    char u[32];
    std::snprintf(u, sizeof u, "%g", double(s.tf.unitDistance));
    s.what += u;
  }
  else if (name == "crater")
  {
    // Made the way a user's mesh would be, by VTK's filters rather than the library's
    // generators: the wavelet with a ball cut out through its +z face, off the centre
    // (vtkClipDataSet keeps where the ball's function is positive), tetrahedralized.
    // Non-convex: rays that graze the rim leave the volume and enter it again.
    vtkNew<vtkRTAnalyticSource> src;
    src->SetWholeExtent(-16, 16, -16, 16, -16, 16);
    vtkNew<vtkSphere> ball;
    ball->SetCenter(4.0, 3.0, 12.0);
    ball->SetRadius(9.0);
    vtkNew<vtkClipDataSet> clip;
    clip->SetInputConnection(src->GetOutputPort());
    clip->SetClipFunction(ball);
    vtkNew<vtkDataSetTriangleFilter> tets;
    tets->SetInputConnection(clip->GetOutputPort());
    tets->TetrahedraOnlyOn();
    tets->Update();
    s.grid = tets->GetOutput();
    s.tf = rainbowOf(s.grid, 0.7f, 6.0f);
    s.what = "the wavelet (33^3 points) with a ball cut out through one face (vtkClipDataSet, "
             "vtkDataSetTriangleFilter; non-convex), rainbow, opacity 0.7, unit distance 6";
  }
  else if (name == "cube")
  {
    s.grid = gridOf(vfray::structuredTets(4, 4, 4, vfray::HexSplit::Six, vfray::unitCube, cubeField));
    s.tf = vfray::rainbowTF(0.0f, 6.0f, 0.9f, 0.7f);
    s.analytic = cubeField;
    s.what = "linear field x + 2y + 3z on the unit cube (6-tet split of 4^3 cells), rainbow, opacity 0.9, "
             "unit distance 0.7; analytic reference";
  }
  else if (name == "slab")
  {
    // Constant scalar, colour and opacity through a slab of thickness 1, seen face on:
    // the image inside its footprint is C (1 - e^-tau), alpha 1 - e^-tau, tau = 0.5.
    s.grid = gridOf(
      vfray::structuredTets(2, 2, 2, vfray::HexSplit::Six, vfray::unitCube, [](const glm::dvec3&) { return 1.0; }));
    s.tf.color = { { 0.0f, 0.9f, 0.5f, 0.2f }, { 2.0f, 0.9f, 0.5f, 0.2f } };
    s.tf.opacity = { { 0.0f, 0.5f }, { 2.0f, 0.5f } };
    s.tf.unitDistance = 1.0f;
    s.parallel = true;
    // Off the centre, so that no pixel centre lies on the grid's faces (x = y there).
    s.camera = { glm::dvec3(kSlabX, kSlabY, 3.0), glm::dvec3(kSlabX, kSlabY, 0.5), glm::dvec3(0.0, 1.0, 0.0) };
    s.parallelScale = 0.75;
    s.what = "slab";
  }
  else
    throw std::invalid_argument("unknown scene '" + name + "'");
  return s;
}

/// The view of the acceptance scenes (as vfray-demo): ResetCamera, azimuth 30,
/// elevation 20; or the scene's parallel view. From the grid's bounds, not the
/// renderer's props: the volume has no mapper yet, and near and far planes that do not
/// hold the grid would clip what the OpenGL mappers draw, but not the reference.
void setCamera(vtkRenderer* ren, const BenchScene& s)
{
  vtkCamera* cam = ren->GetActiveCamera();
  double bounds[6];
  s.grid->GetBounds(bounds);
  if (s.parallel)
  {
    cam->SetPosition(s.camera[0].x, s.camera[0].y, s.camera[0].z);
    cam->SetFocalPoint(s.camera[1].x, s.camera[1].y, s.camera[1].z);
    cam->SetViewUp(s.camera[2].x, s.camera[2].y, s.camera[2].z);
    cam->SetParallelProjection(1);
    cam->SetParallelScale(s.parallelScale);
  }
  else
  {
    cam->SetParallelProjection(0);
    cam->SetViewAngle(30.0);
    ren->ResetCamera(bounds);
    cam->Azimuth(30.0);
    cam->Elevation(20.0);
    cam->OrthogonalizeViewUp();
  }
  ren->ResetCameraClippingRange(bounds);
}

/// VTK's image mappers take the scalar opacity o' as the opacity of a step of one unit
/// distance (alpha = 1 - (1 - o')^(step / unit)), the unstructured-grid mappers as an
/// attenuation (tau = o / unit). The same optical model at the same unit distance is
/// o' = 1 - exp(-o), which is not piecewise linear in the scalar where o is: it is
/// sampled finely (64 pieces between breakpoints, beyond the 1e-4 level of error).
vtkSmartPointer<vtkVolumeProperty> imagePropertyOf(const vfray::TransferFunction& tf)
{
  auto p = propertyOf(tf);
  const vfref::TransferEval eval(tf);
  vtkNew<vtkPiecewiseFunction> opacity;
  const std::vector<double>& b = eval.breakpoints();
  auto add = [&](double s) { opacity->AddPoint(s, -std::expm1(-eval.tauAt(s) * tf.unitDistance)); };
  for (std::size_t i = 0; i + 1 < b.size(); ++i)
    for (int k = 0; k < 64; ++k)
      add(b[i] + (b[i + 1] - b[i]) * k / 64.0);
  add(b.back());
  p->SetScalarOpacity(opacity);
  return p;
}

std::string cpuModel()
{
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0)
      return line.substr(line.find(':') + 2);
  return "unknown";
}

/// The 1, 5 and 15 minute load averages: the cores are shared with other work.
std::string loadAverage()
{
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return in ? buf : "unknown";
}

std::size_t nonFinite(const std::vector<float>& v)
{
  return std::size_t(std::count_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); }));
}

struct Row
{
  std::string scene, mapper, backend = "-", mode = "-", measured = "window";
  double isd = 1.0, et = 1.0;
  int samples = 0; ///< resampled image size per axis
  int frames = 0, width = 0, height = 0;
  bench::Timing t;
  double setupMs = 0.0; ///< resampling, for Resample To Image
  vfref::ImageError e{};
  std::size_t nonfinite = 0;
};

class Csv
{
public:
  explicit Csv(const std::string& path)
    : Out(path)
  {
    if (!Out)
      throw std::runtime_error("cannot write " + path);
    Out << "scene,mapper,backend,mode,isd,et,samples,measured,width,height,frames,ms_median,ms_min,"
           "ms_max,ms_first,ms_setup,rmse_rgba,max_rgba,rmse_rgb,max_rgb,nonfinite\n";
  }
  void write(const Row& r)
  {
    char buf[512];
    std::snprintf(buf, sizeof buf,
      "%s,%s,%s,%s,%g,%g,%d,%s,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.1f,%.4e,%.4e,%.4e,%.4e,%zu\n", r.scene.c_str(),
      r.mapper.c_str(), r.backend.c_str(), r.mode.c_str(), r.isd, r.et, r.samples, r.measured.c_str(), r.width,
      r.height, r.frames, r.t.medianMs, r.t.minMs, r.t.maxMs, r.t.firstMs, r.setupMs, r.e.rmseRGBA, r.e.maxRGBA,
      r.e.rmseRGB, r.e.maxRGB, r.nonfinite);
    Out << buf;
    Out.flush();
  }

private:
  std::ofstream Out;
};

/// One scene in the program's window: its volume, the float read-back and the
/// reference images, each computed once.
class Bench
{
public:
  Bench(vtkRenderWindow* win, vtkRenderer* ren, bench::FloatTarget& target, const BenchScene& s, int size)
    : Win(win)
    , Ren(ren)
    , Target(target)
    , S(s)
    , Size(size)
  {
    Ren->RemoveAllViewProps();
    Ren->AddVolume(Volume);
    Property = propertyOf(s.tf);
    Volume->SetProperty(Property);
    setCamera(Ren, s);
    View->DeepCopy(Ren->GetActiveCamera());
    Ref.mesh = hostMesh(s.grid);
    Ref.tf = s.tf;
  }
  ~Bench() { Ren->RemoveAllViewProps(); }
  Bench(const Bench&) = delete;
  Bench& operator=(const Bench&) = delete;

  vtkVolume* volume() { return Volume; }
  void useImageProperty(vtkVolumeProperty* p) { Volume->SetProperty(p ? p : Property.Get()); }

  /// The reference image through the renderer's camera at the pixel centres of a w x h
  /// viewport: the window's, or vtkVFRayMapper's rays (a display whose pixels are its rays).
  const std::vector<double>& reference(int w, int h)
  {
    const auto key = std::make_pair(w, h);
    auto it = Refs.find(key);
    if (it != Refs.end())
      return it->second;
    Ref.camera = cameraOf(Ren, w, h);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> img = S.analytic ? vfref::analyticCube(Ref, S.analytic) : vfref::render(Ref).rgba;
    RefMs += bench::msSince(t0);
    return Refs.emplace(key, std::move(img)).first->second;
  }
  double referenceMs() const { return RefMs; }

  /// A first frame (each mapper's set-up, timed apart) in a view turned by 0.5 degrees,
  /// then `frames` timed frames, each a new view: the scene's view, whose image is
  /// compared, and turning ones. `afterImage` runs after the image's frame. (VTK 9.2's
  /// projected tetra draws nothing into the float target in its first frame, so the
  /// image is never that of a first frame.)
  Row run(vtkAbstractVolumeMapper* mapper, int frames, const std::function<void()>& afterImage = {})
  {
    Volume->SetMapper(mapper);
    Row r;
    r.scene = S.name;
    r.width = r.height = Size;
    r.frames = frames;
    vtkCamera* cam = Ren->GetActiveCamera();
    cam->DeepCopy(View);
    cam->Azimuth(0.5);
    auto t0 = std::chrono::steady_clock::now();
    Win->Render();
    Win->WaitForCompletion();
    const double first = bench::msSince(t0);
    cam->DeepCopy(View);
    t0 = std::chrono::steady_clock::now();
    Win->Render();
    Win->WaitForCompletion();
    std::vector<double> ms = { bench::msSince(t0) };
    const std::vector<float> img = Target.read(Win);
    if (afterImage)
      afterImage();
    const std::vector<double> more = bench::turningFrames(Win, Ren, frames - 1);
    ms.insert(ms.end(), more.begin(), more.end());
    cam->DeepCopy(View);
    r.t = bench::timing(first, ms);
    r.nonfinite = nonFinite(img);
    r.e = vfref::compare(reference(Size, Size), img);
    return r;
  }

private:
  vtkRenderWindow* Win;
  vtkRenderer* Ren;
  bench::FloatTarget& Target;
  const BenchScene& S;
  int Size;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkCamera> View; ///< the scene's view
  vtkSmartPointer<vtkVolumeProperty> Property;
  vfray::Scene Ref;
  std::map<std::pair<int, int>, std::vector<double>> Refs;
  double RefMs = 0.0;
};

/// Resample To Image's images (and valid-point masks), once per grid and size: at 256^3
/// the resampling takes one to two minutes here, and three scenes share a grid.
class ResampledImages
{
public:
  struct Entry
  {
    vtkSmartPointer<vtkUnstructuredGrid> grid; ///< held, so that no other grid takes its address
    vtkSmartPointer<vtkImageData> image, mask;
    double ms = 0.0; ///< the resampling's time
  };
  const Entry& get(vtkUnstructuredGrid* grid, int n)
  {
    auto it = Cache.find({ grid, n });
    if (it != Cache.end())
      return it->second;
    Entry e;
    e.grid = grid;
    vtkNew<vtkResampleToImage> rs;
    rs->SetInputDataObject(grid);
    rs->UseInputBoundsOn();
    rs->SetSamplingDimensions(n, n, n);
    const auto t0 = std::chrono::steady_clock::now();
    rs->Update();
    e.ms = bench::msSince(t0);
    e.image = vtkSmartPointer<vtkImageData>::New();
    e.image->ShallowCopy(rs->GetOutput());
    e.image->GetPointData()->SetActiveScalars(grid->GetPointData()->GetScalars()->GetName());
    // The mask as unsigned char: VTK 9.2's volume textures have no format for the
    // filter's signed char array (an assertion).
    vtkDataArray* valid = e.image->GetPointData()->GetArray(rs->GetMaskArrayName());
    vtkNew<vtkUnsignedCharArray> maskValues;
    maskValues->SetNumberOfTuples(valid->GetNumberOfTuples());
    for (vtkIdType i = 0; i < valid->GetNumberOfTuples(); ++i)
      maskValues->SetValue(i, valid->GetTuple1(i) != 0.0 ? 255 : 0);
    e.mask = vtkSmartPointer<vtkImageData>::New();
    e.mask->CopyStructure(e.image);
    e.mask->GetPointData()->SetScalars(maskValues);
    return Cache.emplace(std::make_pair(grid, n), std::move(e)).first->second;
  }

private:
  std::map<std::pair<vtkUnstructuredGrid*, int>, Entry> Cache;
};

struct Totals
{
  std::size_t rows = 0, nonfinite = 0;
  std::vector<std::string> failures;
};

void report(Csv& csv, Totals& tot, const Row& r)
{
  csv.write(r);
  ++tot.rows;
  tot.nonfinite += r.nonfinite;
  std::printf("  %-12s %-34s %-7s %-9s isd %g et %-5g %-6s %9.1f ms/frame  RMSE %.2e  max %.2e%s\n", r.scene.c_str(),
    (r.mapper + (r.samples ? " " + std::to_string(r.samples) : "")).c_str(), r.backend.c_str(), r.mode.c_str(), r.isd,
    r.et, r.measured.c_str(), r.t.medianMs, r.e.rmseRGBA, r.e.maxRGBA, r.nonfinite ? "  NON-FINITE VALUES" : "");
  std::fflush(stdout);
  if (r.nonfinite)
    tot.failures.push_back(r.scene + " " + r.mapper + ": " + std::to_string(r.nonfinite) + " NaN/Inf values");
}

/// Every mapper on one scene.
void benchScene(const Args& a, Bench& b, const BenchScene& s, ResampledImages& resampled, Csv& csv, Totals& tot,
  std::map<int, std::string>& deviceStatus)
{
  auto wanted = [&](const char* m) { return std::find(a.mappers.begin(), a.mappers.end(), m) != a.mappers.end(); };
  // vtkVFRayMapper: each backend that renders here, mode, sample distance, threshold.
  vtkNew<vtkVFRayMapper> vf;
  vf->SetInputData(s.grid);
  vf->AutoAdjustSampleDistancesOff();
  vf->SetNumberOfThreads(a.threads);
  EventLog errors(vf);
  for (int backend = 0; backend < vtkVFRayMapper::GetNumberOfBackends(); ++backend)
  {
    if (!wanted("vfray"))
      break;
    if (backend == vtkVFRayMapper::Auto)
      continue; // the others are each measured
    vf->SetBackend(backend);
    if (backend != vtkVFRayMapper::OpenMP)
    {
      // A device backend only where it is usable: one frame tells.
      const char* name = vtkVFRayMapper::GetBackendAsString(backend);
      errors.messages.clear();
      b.volume()->SetMapper(vf);
      b.run(vf, 1);
      if (!errors.messages.empty() || vf->GetActiveBackend() != backend)
      {
        std::string why = errors.messages.empty() ? std::string("fell back") : errors.messages[0];
        why = why.substr(why.find("): ") == std::string::npos ? 0 : why.find("): ") + 3);
        why.erase(std::remove(why.begin(), why.end(), '\n'), why.end());
        deviceStatus[backend] = "not usable here (" + why + ")";
        std::printf("  %-12s vtkVFRayMapper %s skipped: %s\n", s.name.c_str(), name, deviceStatus[backend].c_str());
        errors.messages.clear();
        continue;
      }
      std::string card, unused;
      if (backend == vtkVFRayMapper::CUDA && vfray::cudaUsable(0, &unused, &card))
        deviceStatus[backend] = "used, on " + card;
      else
        deviceStatus[backend] = "used";
    }
    for (const auto& [mode, modeName] : integrationModes())
      for (double isd : { 1.0, 2.0 })
        for (double et : { 1.0, 0.999, 0.99, 0.95 })
        {
          vf->SetIntegrationMode(mode);
          vf->SetImageSampleDistance(float(isd));
          vf->SetEarlyTerminationThreshold(float(et));
          std::vector<float> rays;
          Row r = b.run(vf, a.frames, [&] { rays = lastImage(vf); });
          if (!errors.messages.empty())
            throw std::runtime_error("vtkVFRayMapper: " + errors.all());
          r.mapper = "vtkVFRayMapper";
          r.backend = vtkVFRayMapper::GetBackendAsString(vf->GetActiveBackend());
          r.mode = modeName;
          r.isd = isd;
          r.et = et;
          report(csv, tot, r);
          // Its own image against the reference at its rays: the rays, without the display.
          const int w = vf->GetLastImageSize()[0], h = vf->GetLastImageSize()[1];
          r.measured = "rays";
          r.width = w;
          r.height = h;
          r.nonfinite = nonFinite(rays);
          r.e = vfref::compare(b.reference(w, h), rays);
          report(csv, tot, r);
        }
  }

  auto vtkRow = [&](vtkAbstractVolumeMapper* m, const std::string& name, int frames, double isd = 1.0) {
    std::printf("  %-12s %s: 1 + %d frames ...\n", s.name.c_str(), name.c_str(), frames);
    std::fflush(stdout);
    EventLog log(m);
    Row r = b.run(m, frames);
    if (!log.messages.empty())
    {
      tot.failures.push_back(s.name + " " + name + ": " + log.all());
      std::printf("  %-12s %s FAILED: %s", s.name.c_str(), name.c_str(), log.all().c_str());
    }
    r.mapper = name;
    r.isd = isd;
    report(csv, tot, r);
  };
  vtkNew<vtkProjectedTetrahedraMapper> pt;
  pt->SetInputData(s.grid);
  if (wanted("pt"))
    vtkRow(pt, "vtkProjectedTetrahedraMapper", a.vtkFrames);

  for (bool linear : { false, true })
  {
    if (!wanted("bunyk"))
      break;
    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bunyk;
    bunyk->SetInputData(s.grid);
    bunyk->AutoAdjustSampleDistancesOff();
    bunyk->SetImageSampleDistance(1.0f);
    bunyk->SetNumberOfThreads(a.threads);
    if (linear)
    {
      vtkNew<vtkUnstructuredGridLinearRayIntegrator> li;
      bunyk->SetRayIntegrator(li);
    }
    vtkRow(bunyk, linear ? "Bunyk (linear integrator)" : "Bunyk (default integrator)", a.vtkFrames);
  }

  vtkNew<vtkUnstructuredGridVolumeZSweepMapper> zs;
  zs->SetInputData(s.grid);
  zs->AutoAdjustSampleDistancesOff();
  zs->SetImageSampleDistance(1.0f);
  if (wanted("zsweep"))
    vtkRow(zs, "vtkUnstructuredGridVolumeZSweepMapper", a.slowFrames);

  // Resample To Image: the grid sampled on n^3 points over its bounds, drawn by the GPU
  // ray caster (llvmpipe here) with the converted opacity. Points outside the mesh (the
  // C shell's hole) are masked out by vtkResampleToImage's valid-point mask, so they
  // neither absorb nor emit.
  auto imageProperty = imagePropertyOf(s.tf);
  for (int n : a.resample)
  {
    if (!wanted("resample"))
      break;
    std::printf("  %-12s resampling to %d^3 ...\n", s.name.c_str(), n);
    std::fflush(stdout);
    const ResampledImages::Entry& res = resampled.get(s.grid, n);
    vtkImageData* image = res.image;
    vtkNew<vtkGPUVolumeRayCastMapper> gm;
    gm->SetInputData(image);
    gm->SetMaskInput(res.mask);
    gm->SetMaskTypeToBinary();
    gm->AutoAdjustSampleDistancesOff();
    const double* sp = image->GetSpacing();
    // Half a voxel between samples, as VTK's LockSampleDistanceToInputSpacing would.
    gm->SetSampleDistance(float(0.5 * std::min({ sp[0], sp[1], sp[2] })));
    b.useImageProperty(imageProperty);
    EventLog log(gm);
    Row r = b.run(gm, a.vtkFrames);
    b.useImageProperty(nullptr);
    if (!log.messages.empty())
    {
      tot.failures.push_back(s.name + " Resample To Image: " + log.all());
      std::printf("  %-12s Resample To Image FAILED: %s", s.name.c_str(), log.all().c_str());
    }
    r.mapper = "Resample To Image + vtkGPUVolumeRayCastMapper";
    r.samples = n;
    r.setupMs = res.ms;
    report(csv, tot, r);
  }
}

/// The slab: every mapper's float read-back inside the slab's footprint (away from its
/// edges) against the closed form, and outside it against 0.
void slabCheck(
  vtkRenderWindow* win, vtkRenderer* ren, bench::FloatTarget& target, int threads, const std::string& path, Totals& tot)
{
  const BenchScene s = makeScene("slab");
  const int n = 64;
  win->SetSize(n, n);
  Bench b(win, ren, target, s, n);
  const double tau = 0.5, alpha = -std::expm1(-tau);
  const double expected[4] = { 0.9 * alpha, 0.5 * alpha, 0.2 * alpha, alpha };
  std::ofstream out(path);
  out << "mapper,R,G,B,A,expected_R,expected_G,expected_B,expected_A,max_dev_inside,max_outside\n";
  std::printf("slab check (%dx%d, parallel, thickness 1, tau 0.5): expected RGBA %.6f %.6f %.6f %.6f\n", n, n,
    expected[0], expected[1], expected[2], expected[3]);
  auto check = [&](vtkAbstractVolumeMapper* m, const std::string& name) {
    b.volume()->SetMapper(m);
    win->Render(); // the first frame of projected tetra is empty
    win->Render();
    const std::vector<float> img = target.read(win);
    double mean[4] = { 0, 0, 0, 0 }, dev = 0.0, outside = 0.0;
    int inside = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double x = kSlabX + ((i + 0.5) / n - 0.5) * 1.5, y = kSlabY + ((j + 0.5) / n - 0.5) * 1.5;
        const float* p = &img[4 * (std::size_t(j) * n + i)];
        if (x > 0.05 && x < 0.95 && y > 0.05 && y < 0.95)
        {
          ++inside;
          for (int k = 0; k < 4; ++k)
          {
            mean[k] += p[k];
            dev = std::max(dev, std::fabs(p[k] - expected[k]));
          }
        }
        else if (x < -0.05 || x > 1.05 || y < -0.05 || y > 1.05)
          for (int k = 0; k < 4; ++k)
            outside = std::max(outside, double(std::fabs(p[k])));
      }
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3e\n", name.c_str(),
      mean[0] / inside, mean[1] / inside, mean[2] / inside, mean[3] / inside, expected[0], expected[1], expected[2],
      expected[3], dev, outside);
    out << buf;
    std::printf("  %-46s RGBA %.6f %.6f %.6f %.6f  max |dev| inside %.2e, max outside %.2e\n", name.c_str(),
      mean[0] / inside, mean[1] / inside, mean[2] / inside, mean[3] / inside, dev, outside);
    if (nonFinite(img))
      tot.failures.push_back("slab " + name + ": NaN/Inf values");
  };
  vtkNew<vtkProjectedTetrahedraMapper> pt;
  pt->SetInputData(s.grid);
  check(pt, "vtkProjectedTetrahedraMapper");
  vtkNew<vtkVFRayMapper> vf;
  vf->SetInputData(s.grid);
  vf->AutoAdjustSampleDistancesOff();
  vf->SetNumberOfThreads(threads);
  vf->SetBackendToOpenMP();
  check(vf, "vtkVFRayMapper");
  for (bool linear : { false, true })
  {
    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bunyk;
    bunyk->SetInputData(s.grid);
    bunyk->AutoAdjustSampleDistancesOff();
    if (linear)
    {
      vtkNew<vtkUnstructuredGridLinearRayIntegrator> li;
      bunyk->SetRayIntegrator(li);
    }
    check(bunyk, linear ? "Bunyk (linear integrator)" : "Bunyk (default integrator)");
  }
  vtkNew<vtkUnstructuredGridVolumeZSweepMapper> zs;
  zs->SetInputData(s.grid);
  zs->AutoAdjustSampleDistancesOff();
  check(zs, "vtkUnstructuredGridVolumeZSweepMapper");
  vtkNew<vtkResampleToImage> rs;
  rs->SetInputDataObject(s.grid);
  rs->SetSamplingDimensions(32, 32, 32);
  rs->Update();
  vtkNew<vtkImageData> image;
  image->ShallowCopy(rs->GetOutput());
  image->GetPointData()->SetActiveScalars("s");
  vtkNew<vtkGPUVolumeRayCastMapper> gm;
  gm->SetInputData(image);
  gm->AutoAdjustSampleDistancesOff();
  gm->SetSampleDistance(float(0.5 * image->GetSpacing()[0]));
  auto imageProperty = imagePropertyOf(s.tf);
  b.useImageProperty(imageProperty);
  check(gm, "Resample To Image 32 + vtkGPUVolumeRayCastMapper");
  b.useImageProperty(nullptr);
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    const Args a = parse(argc, argv);
    if (!a.bluntfin.empty())
      setenv("VFRAY_BLUNTFIN_DIR", a.bluntfin.c_str(), 1);
    bench::shareCores(a.threads);

    vtkNew<vtkRenderer> ren;
    bench::FloatTarget target(ren);
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetMultiSamples(0);
    win->AddRenderer(ren);
    Totals tot;

    const auto start = std::chrono::steady_clock::now();
    const std::string loadBefore = loadAverage();
    slabCheck(win, ren, target, a.threads, a.out + "/slab.csv", tot);
    const std::string gl = bench::glRenderer(win);

    Csv csv(a.out + "/mappers.csv");
    std::map<int, std::string> deviceStatus; ///< by backend: used, or why not; none: not tried
    ResampledImages resampled;
    std::vector<std::string> sceneLines;
    win->SetSize(a.size, a.size);
    for (const std::string& name : a.scenes)
    {
      BenchScene s;
      try
      {
        s = makeScene(name);
      }
      catch (const SceneDataMissing& e)
      {
        std::printf("scene %s skipped: %s\n", name.c_str(), e.what());
        sceneLines.push_back(name + ": skipped (" + e.what() + ")");
        continue;
      }
      std::printf("scene %s: %lld points, %lld cells; %s\n", name.c_str(),
        static_cast<long long>(s.grid->GetNumberOfPoints()), static_cast<long long>(s.grid->GetNumberOfCells()),
        s.what.c_str());
      std::fflush(stdout);
      Bench b(win, ren, target, s, a.size);
      benchScene(a, b, s, resampled, csv, tot, deviceStatus);
      char line[512];
      std::snprintf(line, sizeof line, "%s: %s; %lld points, %lld tets; reference %.1f s", name.c_str(), s.what.c_str(),
        static_cast<long long>(s.grid->GetNumberOfPoints()), static_cast<long long>(s.grid->GetNumberOfCells()),
        b.referenceMs() / 1000.0);
      sceneLines.push_back(line);
    }
    const double totalS = bench::msSince(start) / 1000.0;

    std::ofstream cond(a.out + "/conditions.txt");
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    cond << "date: " << date << "\n"
         << "cpu: " << cpuModel() << " (" << std::thread::hardware_concurrency() << " hardware threads)\n"
         << "threads: " << a.threads << " (OpenMP of vtkVFRayMapper, VTK's SMP and multithreader, llvmpipe)\n"
         << "vtk: " << vtkVersion::GetVTKVersion() << "\n"
         << "opengl: " << gl << "\n";
    for (int backend = 0; backend < vtkVFRayMapper::GetNumberOfBackends(); ++backend)
      if (backend != vtkVFRayMapper::Auto && backend != vtkVFRayMapper::OpenMP)
      {
        const auto it = deviceStatus.find(backend);
        cond << vfray::kBackends[std::size_t(backend)].name
             << " backend: " << (it == deviceStatus.end() ? "not tried" : it->second) << "\n";
      }
    cond << "integration modes: ";
    const auto modes = integrationModes();
    for (std::size_t i = 0; i < modes.size(); ++i)
      cond << (i ? ", " : "") << modes[i].second;
    cond << "\n"
         << "window: " << a.size << "x" << a.size << ", float RGBA read-back (vtkFramebufferPass, Float32)\n"
         << "frames: median of " << a.frames << " (vtkVFRayMapper), " << a.vtkFrames
         << " (projected tetra, Bunyk, resampled image), " << a.slowFrames
         << " (Z sweep) timed window renders after one first frame, each a new view (azimuth +-0.5 deg)\n"
         << "run time: " << int(totalS + 0.5) << " s\n"
         << "load average (1, 5, 15 min; the machine's " << std::thread::hardware_concurrency()
         << " hardware threads may be shared with other work): " << loadBefore << " at the start, " << loadAverage()
         << " at the end\n";
    for (const std::string& l : sceneLines)
      cond << "scene " << l << "\n";
    std::printf("wrote %s/mappers.csv (%zu rows), %s/slab.csv, %s/conditions.txt in %.0f s\n", a.out.c_str(), tot.rows,
      a.out.c_str(), a.out.c_str(), totalS);
    if (tot.nonfinite || !tot.failures.empty())
    {
      std::fprintf(stderr, "vfray-mappers: FAILED\n");
      for (const std::string& f : tot.failures)
        std::fprintf(stderr, "  %s\n", f.c_str());
      return 1;
    }
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "vfray-mappers: %s\n", e.what());
    return 1;
  }
}
