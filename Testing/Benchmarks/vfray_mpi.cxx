// vfray-mpi: one volume drawn by several MPI ranks, each drawing its piece with
// vtkVFRayMapper on a device of its own, composited by VTK's own classes: a vtkPKdTree
// of one region a rank (a power of two ranks), vtkRedistributeDataSetFilter moving the
// cells to their regions and cutting those that straddle a region's planes, so that each
// piece lies inside its region, and vtkCompositeRGBAPass blending the ranks' images on
// rank 0 back to front by the same tree. With one rank nothing is split or composited:
// the reference image.
//   mpiexec -n N vfray-mpi [--scene bluntfin|default] [--bluntfin DIR] [--refine K]
//     [--size N] [--frames N] [--warmup N] [--backend auto|cuda|openmp] [--threads N]
//     [--image FILE.png] [--compare FILE.png] [--max-steps N] [--max-rmse X]
// Each rank refines its piece K times after the split (every tet into 8, refine8: Blunt
// Fin x8^K). The device is the mapper's DeviceIndex Auto: the rank's local index on its
// node, as the launcher sets it, modulo the node's devices. Rank 0 prints each rank's
// backend, device, local rank, tets and ray-casting time, and the median over --frames
// frames after --warmup of the composited frame: every rank starts its window Render
// after a barrier, the camera turning 0.5 degrees a frame, and rank 0's frame ends when it
// holds the composited image. --image writes that image at the starting view;
// --compare reads another run's and prints the difference in 8-bit steps, the
// silhouette's pixels (a neighbour empty in the other image) aside for --max-steps. Run it under
// an X server (own_xvfb.sh, xvfb-run -a). Exit status 1 when a rank's mapper drew
// nothing, on an error, or when the difference passes --max-steps or --max-rmse; 77 without the
// scene's data.
#include "bench_args.h"
#include "bench_window.h"
#include "mapper_input.h"
#include "regression_scenes.h"

#include "vfray/backend.h"
#include "vfray/device_choice.h"
#include "vfray/generate.h"

#include <vtkCameraPass.h>
#include <vtkCompositeRGBAPass.h>
#include <vtkIntArray.h>
#include <vtkLightsPass.h>
#include <vtkMPIController.h>
#include <vtkOpaquePass.h>
#include <vtkOverlayPass.h>
#include <vtkPKdTree.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkRedistributeDataSetFilter.h>
#include <vtkRenderPassCollection.h>
#include <vtkSequencePass.h>
#include <vtkTranslucentPass.h>
#include <vtkVolumetricPass.h>

#include <mpi.h>

#include <cstdio>
#include <thread>
#include <unistd.h>

using namespace mapper_test;

namespace
{

struct Args
{
  std::string scene = "bluntfin";
  std::string bluntfin;
  int refine = 0;
  int size = 512;
  int frames = 10;
  int warmup = 2;
  std::string backend = "auto";
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::string image, compare;
  int maxSteps = -1;
  double maxRmse = -1.0;
};

Args parse(int argc, char** argv)
{
  Args a;
  bench::parseOptions(argc, argv,
    { { "--scene", bench::stringOption(a.scene) }, { "--bluntfin", bench::stringOption(a.bluntfin) },
      { "--refine", bench::intOption(a.refine) }, { "--size", bench::intOption(a.size) },
      { "--frames", bench::intOption(a.frames) }, { "--warmup", bench::intOption(a.warmup) },
      { "--backend", bench::stringOption(a.backend) }, { "--threads", bench::intOption(a.threads) },
      { "--image", bench::stringOption(a.image) }, { "--compare", bench::stringOption(a.compare) },
      { "--max-steps", bench::intOption(a.maxSteps) },
      { "--max-rmse", [&a](const std::string& v) { a.maxRmse = std::stod(v); } } });
  if (a.scene != "bluntfin" && a.scene != "default")
    throw std::invalid_argument("--scene is bluntfin or default");
  if (a.refine < 0 || a.refine > 4)
    throw std::invalid_argument("--refine is 0 to 4 (x8 to x4096)");
  if (a.size < 8 || a.frames < 1 || a.warmup < 0 || a.threads < 1)
    throw std::invalid_argument("--size at least 8, --frames and --threads positive, --warmup not negative");
  return a;
}

/// The piece through the mapper's own conversion (convertInput: cut cells split into
/// tets, tets that repeat a point left out, as the cut leaves some; refining those would
/// make faces shared by four tets), with its point scalars `name`, refined `times` times.
vtkSmartPointer<vtkUnstructuredGrid> refined(vtkUnstructuredGrid* piece, const char* name, int times)
{
  vtkDataArray* s = piece->GetPointData()->GetArray(name);
  if (!s)
    throw std::runtime_error(std::string("the piece lost its point scalars '") + name + "'");
  vfray::HostMesh m = vtkvfray::convertInput(piece, s, false, 0, [](double) {});
  for (int k = 0; k < times; ++k)
    m = vfray::refine8(m);
  return gridOf(m, name);
}

/// Reads an RGB(A) PNG into 8-bit RGB triples.
std::vector<int> readRgb(const std::string& file, int& w, int& h)
{
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(file.c_str()))
    throw std::runtime_error("cannot read the PNG '" + file + "'");
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* im = reader->GetOutput();
  w = im->GetDimensions()[0];
  h = im->GetDimensions()[1];
  vtkDataArray* px = im->GetPointData()->GetScalars();
  if (px->GetNumberOfComponents() < 3)
    throw std::runtime_error("the PNG '" + file + "' is not RGB");
  std::vector<int> rgb;
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 3; ++k)
      rgb.push_back(int(px->GetComponent(i, k)));
  return rgb;
}

} // namespace

int main(int argc, char** argv)
{
  vtkNew<vtkMPIController> mpi;
  mpi->Initialize(&argc, &argv);
  const int rank = mpi->GetLocalProcessId(), ranks = mpi->GetNumberOfProcesses();
  int status = 0;
  try
  {
    const Args a = parse(argc, argv);
    if (!a.bluntfin.empty())
      setenv("VFRAY_BLUNTFIN_DIR", a.bluntfin.c_str(), 1);
    bench::shareCores(a.threads);
    // The whole scene on every rank: with a global controller of several processes VTK's
    // PLOT3D reader would read a piece on each.
    vtkMultiProcessController::SetGlobalController(nullptr);
    const RegressionScene scene = regressionScene(a.scene == "bluntfin" ? "BluntFin" : "Default");
    vtkMultiProcessController::SetGlobalController(mpi);
    const char* scalars = scene.grid->GetPointData()->GetScalars()->GetName();
    double bounds[6];
    scene.grid->GetBounds(bounds);

    vtkSmartPointer<vtkUnstructuredGrid> piece = scene.grid;
    vtkNew<vtkPKdTree> tree;
    if (ranks > 1)
    {
      // Every rank hands a share of the cells (by id) to a k-d tree of one region a rank,
      // then the cells go to their regions, those that straddle a region's planes cut there.
      vfray::HostMesh mine = hostMesh(scene.grid);
      const std::size_t n = mine.numTets();
      mine.tets =
        std::vector<int64_t>(mine.tets.begin() + std::ptrdiff_t(4 * (n * std::size_t(rank) / std::size_t(ranks))),
          mine.tets.begin() + std::ptrdiff_t(4 * (n * std::size_t(rank + 1) / std::size_t(ranks))));
      vtkSmartPointer<vtkUnstructuredGrid> share = gridOf(mine, scalars);
      tree->SetController(mpi);
      tree->SetNumberOfRegionsOrLess(ranks);
      tree->SetNumberOfRegionsOrMore(ranks);
      tree->SetDataSet(share);
      tree->BuildLocator();
      tree->AssignRegionsContiguous();
      if (tree->GetNumberOfRegions() != ranks)
        throw std::runtime_error("the k-d tree has " + std::to_string(tree->GetNumberOfRegions()) + " regions for " +
          std::to_string(ranks) + " ranks (it takes a power of two)");
      std::vector<vtkBoundingBox> regions(static_cast<std::size_t>(ranks));
      for (int r = 0; r < ranks; ++r)
      {
        vtkNew<vtkIntArray> assigned;
        tree->GetRegionAssignmentList(r, assigned);
        if (assigned->GetNumberOfTuples() != 1)
          throw std::runtime_error("rank " + std::to_string(r) + " holds " +
            std::to_string(assigned->GetNumberOfTuples()) + " regions, not one");
        double b[6];
        tree->GetRegionBounds(assigned->GetValue(0), b);
        regions[std::size_t(r)] = vtkBoundingBox(b);
      }
      vtkNew<vtkRedistributeDataSetFilter> split;
      split->SetController(mpi);
      split->SetInputData(share);
      split->UseExplicitCutsOn();
      split->SetExplicitCuts(regions); // region r to rank r
      split->SetBoundaryModeToSplitBoundaryCells();
      split->Update();
      piece = vtkUnstructuredGrid::SafeDownCast(split->GetOutputDataObject(0));
      if (!piece)
        throw std::runtime_error("the redistribution gave no unstructured grid");
    }
    const auto t0 = std::chrono::steady_clock::now();
    vtkSmartPointer<vtkUnstructuredGrid> grid = refined(piece, scalars, a.refine);
    const double refineMs = bench::msSince(t0);

    vtkNew<vtkVFRayMapper> mapper;
    mapper->SetInputData(grid);
    mapper->AutoAdjustSampleDistancesOff(); // one ray a pixel
    mapper->SetBackend(int(vfray::parseBackend(a.backend)));
    mapper->SetNumberOfThreads(a.threads);
    auto property = propertyOf(scene.tf);
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    vtkNew<vtkRenderer> ren;
    ren->AddVolume(volume);
    ren->SetBackground(0.0, 0.0, 0.0);
    ren->SetBackgroundAlpha(0.0); // the ranks' images are blended by their alpha

    // VTK's passes in their usual order, then the composite on rank 0 (premultiplied
    // RGBA, back to front by the split's k-d tree).
    vtkNew<vtkCompositeRGBAPass> composite;
    composite->SetController(mpi);
    if (ranks > 1)
      composite->SetKdtree(tree);
    vtkNew<vtkLightsPass> lights;
    vtkNew<vtkOpaquePass> opaque;
    vtkNew<vtkTranslucentPass> translucent;
    vtkNew<vtkVolumetricPass> volumetric;
    vtkNew<vtkOverlayPass> overlay;
    vtkNew<vtkRenderPassCollection> passes;
    passes->AddItem(lights);
    passes->AddItem(opaque);
    passes->AddItem(translucent);
    passes->AddItem(volumetric);
    passes->AddItem(overlay);
    passes->AddItem(composite);
    vtkNew<vtkSequencePass> sequence;
    sequence->SetPasses(passes);
    vtkNew<vtkCameraPass> cameraPass;
    cameraPass->SetDelegatePass(sequence);
    ren->SetPass(cameraPass);

    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetMultiSamples(0);
    win->SetAlphaBitPlanes(1);
    win->AddRenderer(ren);
    win->SetSize(a.size, a.size);

    // The same camera on every rank, from the whole mesh's bounds.
    vtkCamera* cam = ren->GetActiveCamera();
    ren->ResetCamera(bounds);
    cam->Azimuth(30.0);
    cam->Elevation(20.0);
    cam->OrthogonalizeViewUp();
    ren->ResetCameraClippingRange(bounds);

    // The first frame builds the layout; then --warmup and --frames frames.
    auto frame = [&](double turn) {
      cam->Azimuth(turn);
      ren->ResetCameraClippingRange(bounds);
      mpi->Barrier();
      const auto f0 = std::chrono::steady_clock::now();
      win->Render();
      win->WaitForCompletion();
      return bench::msSince(f0);
    };
    const double firstMs = frame(0.0);
    for (int f = 0; f < a.warmup; ++f)
      frame(f % 2 ? -0.5 : 0.5);
    std::vector<double> ms, rayCast, device;
    for (int f = 0; f < a.frames; ++f)
    {
      ms.push_back(frame(f % 2 ? -0.5 : 0.5));
      rayCast.push_back(mapper->GetLastRayCastTimeMs());
      device.push_back(mapper->GetLastDeviceTimeMs());
    }
    // Back to the starting view for the image: each run of turns alternates +0.5, -0.5.
    frame(-0.5 * (a.warmup % 2 + a.frames % 2));

    // Per rank: drawn by, device, local rank, tets, ray casting, conversion and refinement,
    // the kernels' device time.
    char host[64] = {};
    gethostname(host, sizeof host - 1);
    const double mine[7] = { double(mapper->GetActiveBackend()), double(mapper->GetActiveDevice()),
      double(vfray::launcherLocalRank()), double(grid->GetNumberOfCells()), bench::median(rayCast), refineMs,
      bench::median(device) };
    std::vector<double> all(7 * std::size_t(ranks));
    mpi->Gather(mine, all.data(), 7, 0);

    if (rank == 0)
    {
      std::printf(
        "vfray-mpi: %s, tets x%d (refined %d times), on %d rank(s) on %s, %dx%d; backend asked %s, threads %d a rank\n",
        a.scene == "bluntfin" ? "Blunt Fin (PLOT3D density), rainbow, opacity 0.6, unit distance 0.5"
                              : "the embedded C shell, rainbow, opacity 0.6, unit distance 0.2",
        1 << (3 * a.refine), a.refine, ranks, host, a.size, a.size, a.backend.c_str(), a.threads);
      double tets = 0.0;
      bool allDrew = true;
      for (int r = 0; r < ranks; ++r)
      {
        const double* v = &all[7 * std::size_t(r)];
        tets += v[3];
        allDrew = allDrew && v[0] >= 0;
        std::printf("rank %d: drawn by %s, device %d, local rank %d, %.0f tets, ray casting %.3f ms (device %.3f), "
                    "conversion and refinement %.0f ms\n",
          r, v[0] >= 0 ? vtkVFRayMapper::GetBackendAsString(int(v[0])) : "nothing", int(v[1]), int(v[2]), v[3], v[4],
          v[6], v[5]);
      }
      std::printf("tets in all: %.0f; first frame %.1f ms; frame %.3f ms (median of %d after %d warm-up; min %.3f, max "
                  "%.3f)\n",
        tets, firstMs, bench::median(ms), a.frames, a.warmup, *std::min_element(ms.begin(), ms.end()),
        *std::max_element(ms.begin(), ms.end()));
      if (!allDrew)
        throw std::runtime_error("a rank's mapper drew nothing");

      vtkNew<vtkWindowToImageFilter> grab;
      grab->SetInput(win);
      grab->ShouldRerenderOff(); // a render on rank 0 alone would wait for the others
      grab->SetInputBufferTypeToRGB();
      grab->Update();
      if (!a.image.empty())
      {
        vtkNew<vtkPNGWriter> png;
        png->SetFileName(a.image.c_str());
        png->SetInputConnection(grab->GetOutputPort());
        png->Write();
        std::printf("image: %s\n", a.image.c_str());
      }
      if (!a.compare.empty())
      {
        int w = 0, h = 0;
        const std::vector<int> ref = readRgb(a.compare, w, h);
        vtkDataArray* px = grab->GetOutput()->GetPointData()->GetScalars();
        if (w != a.size || h != a.size)
          throw std::runtime_error("'" + a.compare + "' is not " + std::to_string(a.size) + " pixels square");
        // A silhouette pixel (one of its 3 x 3 empty in the reference) is told apart: its
        // ray grazes the boundary, and the points the split makes on the regions' planes,
        // rounded to float, may move the boundary by a rounding, so that it hits or misses.
        auto empty = [&](int x, int y) {
          if (x < 0 || y < 0 || x >= w || y >= h)
            return true;
          const std::size_t q = 3 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
          return ref[q] == 0 && ref[q + 1] == 0 && ref[q + 2] == 0;
        };
        int worst = 0, worstEdge = 0;
        long edges = 0;
        double sum = 0.0;
        std::vector<long> off(4, 0); // pixels off by 1, 2, 3, more steps
        for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
        {
          int d = 0;
          for (int k = 0; k < 3; ++k)
          {
            const int e = std::abs(int(px->GetComponent(i, k)) - ref[3 * std::size_t(i) + k]);
            d = std::max(d, e);
            sum += double(e) * e;
          }
          const int x = int(i % w), y = int(i / w);
          bool edge = false;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              edge = edge || empty(x + dx, y + dy);
          edge = edge && !empty(x, y);
          edges += edge ? 1 : 0;
          int& bucket = edge ? worstEdge : worst;
          bucket = std::max(bucket, d);
          if (d > 0)
            ++off[std::size_t(std::min(d, 4) - 1)];
        }
        const double rmse = std::sqrt(sum / (3.0 * double(px->GetNumberOfTuples()))) / 255.0;
        std::printf("against %s: max %d/255 (%ld silhouette pixels aside; on them max %d/255), RMSE %.3g; pixels "
                    "off by 1, 2, 3, more steps: %ld, %ld, %ld, %ld\n",
          a.compare.c_str(), worst, edges, worstEdge, rmse, off[0], off[1], off[2], off[3]);
        if (a.maxSteps >= 0 && worst > a.maxSteps)
        {
          std::printf("more than %d steps off the silhouette\n", a.maxSteps);
          status = 1;
        }
        if (a.maxRmse >= 0.0 && !(rmse <= a.maxRmse))
        {
          std::printf("RMSE over %g\n", a.maxRmse);
          status = 1;
        }
      }
    }
  }
  catch (const SceneDataMissing& e)
  {
    // Every rank reads the scene, so every rank ends here alike.
    std::fprintf(stderr, "vfray-mpi (rank %d): skipped: %s\n", rank, e.what());
    mpi->Finalize();
    return 77;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "vfray-mpi (rank %d): %s\n", rank, e.what());
    // The other ranks may wait in a collective call for this one: end them all.
    if (ranks > 1)
      MPI_Abort(MPI_COMM_WORLD, 1);
    mpi->Finalize();
    return 1;
  }
  mpi->Finalize();
  return status;
}
