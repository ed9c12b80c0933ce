// vfray-demo (make demo): the embedded default scene (vfray::defaultSceneMesh(16), a
// non-convex C-shaped shell carrying an analytic field) rendered in a VTK window through
// vtkVFRayMapper, then the same scene, camera and transfer function through VTK's
// vtkProjectedTetrahedraMapper and vtkUnstructuredGridVolumeRayCastMapper (Bunyk), each
// window against the independent reference renderer.
//   vfray-demo [--size N] [--frames N] [--vtk-frames N] [--threads N] [--out PREFIX]
// Writes PREFIX.vtu (the scene, for the render.py script of vtkVFRayMapper/README.md) and PREFIX.png (VF-Ray's window).
// Run it under an X server (xvfb-run -a).
#include "bench_args.h"
#include "bench_window.h"
#include "regression_scenes.h"

#include "vfray/backend_cuda.h"

#include <vtkPNGWriter.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkVersion.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

using namespace mapper_test;
using bench::msSince;
using bench::timeFrames;
using bench::Timing;

namespace
{

struct Args
{
  int size = 512;
  int frames = 10;   ///< timed frames of VF-Ray
  int vtkFrames = 5; ///< timed frames of each VTK mapper (a quarter to half a second each)
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::string out = "vfray-demo";
};

Args parse(int argc, char** argv)
{
  Args a;
  bench::parseOptions(argc, argv,
    { { "--size", bench::intOption(a.size) }, { "--frames", bench::intOption(a.frames) },
      { "--vtk-frames", bench::intOption(a.vtkFrames) }, { "--threads", bench::intOption(a.threads) },
      { "--out", bench::stringOption(a.out) } });
  if (a.size < 2 || a.frames < 1 || a.vtkFrames < 1 || a.threads < 1)
    throw std::invalid_argument("--size, --frames, --vtk-frames and --threads must be positive");
  return a;
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    const Args a = parse(argc, argv);
    bench::shareCores(a.threads);

    const RegressionScene s = regressionScene("Default"); // the C shell, rainbow 0.6 / 0.2
    vtkUnstructuredGrid* grid = s.grid;
    vtkNew<vtkXMLUnstructuredGridWriter> vtu;
    vtu->SetFileName((a.out + ".vtu").c_str());
    vtu->SetInputData(grid);
    if (vtu->Write() != 1)
      throw std::runtime_error("cannot write " + a.out + ".vtu");
    auto property = propertyOf(s.tf);

    vtkNew<vtkVFRayMapper> vfray;
    vfray->SetInputData(grid);
    vfray->AutoAdjustSampleDistancesOff();
    vfray->SetNumberOfThreads(a.threads);
    vtkNew<vtkProjectedTetrahedraMapper> pt;
    pt->SetInputData(grid);
    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bunyk;
    bunyk->SetInputData(grid);
    bunyk->AutoAdjustSampleDistancesOff();
    bunyk->SetImageSampleDistance(1.0f);
    bunyk->SetNumberOfThreads(a.threads);

    vtkNew<vtkVolume> volume;
    volume->SetMapper(vfray);
    volume->SetProperty(property);
    vtkNew<vtkRenderer> ren;
    ren->AddVolume(volume);
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetMultiSamples(0);
    win->SetSize(a.size, a.size);
    win->AddRenderer(ren);
    ren->ResetCamera();
    ren->GetActiveCamera()->Azimuth(30.0);
    ren->GetActiveCamera()->Elevation(20.0);
    ren->GetActiveCamera()->OrthogonalizeViewUp();
    ren->ResetCameraClippingRange();
    EventLog errors(vfray);

    // VF-Ray first: its window, its own image (the rays it casts) and its figures.
    const Timing tv = timeFrames(win, ren, a.frames);
    if (!errors.messages.empty())
      throw std::runtime_error("vtkVFRayMapper: " + errors.all());
    const std::vector<float> windowVF = grab(win);
    const std::vector<float> rays = lastImage(vfray);
    const int w = vfray->GetLastImageSize()[0], h = vfray->GetLastImageSize()[1];
    {
      vtkNew<vtkWindowToImageFilter> w2i;
      w2i->SetInput(win);
      w2i->SetInputBufferTypeToRGB();
      vtkNew<vtkPNGWriter> png;
      png->SetFileName((a.out + ".png").c_str());
      png->SetInputConnection(w2i->GetOutputPort());
      png->Write();
    }

    volume->SetMapper(pt);
    const Timing tp = timeFrames(win, ren, a.vtkFrames);
    const std::vector<float> windowPT = grab(win);
    volume->SetMapper(bunyk);
    const Timing tb = timeFrames(win, ren, a.vtkFrames);
    const std::vector<float> windowBunyk = grab(win);

    // The reference at the window's pixel centres: what each window should show, and
    // what VF-Ray's image should hold, its rays going through those centres.
    vfray::Scene ref;
    ref.mesh = hostMesh(grid);
    ref.tf = s.tf;
    ref.camera = cameraOf(ren, a.size, a.size);
    auto t0 = std::chrono::steady_clock::now();
    const vfref::Image refWindow = vfref::render(ref);
    const double refMs = msSince(t0);
    if (w != a.size || h != a.size)
      throw std::runtime_error("vtkVFRayMapper's image is not one ray per pixel");

    const std::string renderer = bench::glRenderer(win);
    std::printf("scene: the embedded default scene, a non-convex C-shaped shell (%lld points, "
                "%lld tets, %lld boundary faces), %dx%d, %d threads, VTK %s, OpenGL %s\n",
      static_cast<long long>(grid->GetNumberOfPoints()), static_cast<long long>(vfray->GetNumberOfTets()),
      static_cast<long long>(vfray->GetNumberOfBoundaryFaces()), a.size, a.size, a.threads, vtkVersion::GetVTKVersion(),
      renderer.c_str());
    std::string card, unused;
    if (vfray->GetActiveBackend() == vtkVFRayMapper::CUDA && vfray::cudaUsable(0, &unused, &card))
      card = " on " + card;
    std::printf("vtkVFRayMapper: backend %s%s, bytes/tet: %.2f (layout %llu bytes, built in %.0f ms)\n",
      vtkVFRayMapper::GetBackendAsString(vfray->GetActiveBackend()), card.c_str(), vfray->GetBytesPerTet(),
      static_cast<unsigned long long>(vfray->GetLayoutBytes()), vfray->GetLastLayoutBuildTimeMs());
    const Error own = rgbError(toFloat(refWindow.rgba), rays);
    std::printf("vtkVFRayMapper's image (%dx%d rays) vs reference at its rays: RMSE(RGB) %.2e, "
                "max %.2e\n",
      w, h, own.rmse, own.max);
    // Its window shows each ray as it is: the rays rounded to 8 bits.
    std::vector<float> rounded(rays.size());
    for (std::size_t p = 0; p < rays.size(); ++p)
      rounded[p] = float(std::round(std::min(std::max(double(rays[p]), 0.0), 1.0) * 255.0) / 255.0);
    const Error shown = rgbError(rounded, windowVF);
    std::printf(
      "vtkVFRayMapper's window vs its rays rounded to 8 bits: RMSE(RGB) %.2e, max %.2e\n\n", shown.rmse, shown.max);

    std::printf("%-48s %9s %9s %10s %9s\n", "window vs reference (8-bit, pixel centres)", "ms/frame", "1st (ms)",
      "RMSE(RGB)", "max(RGB)");
    auto row = [&](const char* name, const Timing& t, const std::vector<float>& img) {
      const Error e = rgbError(toFloat(refWindow.rgba), img);
      std::printf("%-48s %9.0f %9.0f %10.2e %9.3f\n", name, t.medianMs, t.firstMs, e.rmse, e.max);
    };
    row("vtkVFRayMapper (VF-Ray)", tv, windowVF);
    row("vtkProjectedTetrahedraMapper", tp, windowPT);
    row("vtkUnstructuredGridVolumeRayCastMapper (Bunyk)", tb, windowBunyk);
    std::printf("\nms/frame: median of %d (VF-Ray) or %d (VTK) window renders, each a new view "
                "(azimuth +-0.5 deg); 1st: the first frame, with each mapper's setup.\n",
      a.frames, a.vtkFrames);
    std::printf("reference renderer (float64, no connectivity): %.1f s for the %dx%d window; "
                "wrote %s.png, %s.vtu\n",
      refMs / 1000.0, a.size, a.size, a.out.c_str(), a.out.c_str());
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "vfray-demo: %s\n", e.what());
    return 1;
  }
}
