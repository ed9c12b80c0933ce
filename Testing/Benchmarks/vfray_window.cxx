// vfray-window: what a window frame of vtkVFRayMapper costs beyond its ray casting, with
// the float display, the 8-bit one (EightBitDisplay) through the host, and the 8-bit one
// kept on the GPU (CudaOpenGLInterop), side by side in one run.
//   vfray-window [--bluntfin DIR] [--scene bluntfin|default] [--sizes 512,1024]
//     [--frames N] [--warmup N] [--block N] [--rotate DEG] [--backend auto|cuda|openmp]
//     [--threads N]
// For each size: --warmup frames of each display, then the three displays in turns of
// --block frames (the first of each turn untimed) until each has --frames timed ones,
// each frame a new view (the camera turns by --rotate degrees about the view up) and each
// window Render followed by glFinish (WaitForCompletion) so that the OpenGL work is
// counted. It prints, per display, the median over its timed frames of the mapper's ray
// casting (GetLastRayCastTimeMs; CUDA: of it, the kernels' device time), copy back,
// display and whole Render(), the window frame with glFinish, and Render() and the frame
// over the ray casting; and the backend that drew and the OpenGL renderer. Run it under
// an X server (xvfb-run -a). Exit status 1 when the mapper fails.
#include "bench_args.h"
#include "bench_window.h"
#include "regression_scenes.h"

#include "vfray/backend.h"

#include <cstdio>
#include <sstream>
#include <thread>

using namespace mapper_test;

namespace
{

struct Args
{
  std::string scene = "bluntfin";
  std::string bluntfin;
  std::vector<int> sizes = { 512, 1024 };
  int frames = 20;
  int warmup = 2;
  int block = 5;
  double rotate = 0.5;
  std::string backend = "auto";
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
};

Args parse(int argc, char** argv)
{
  Args a;
  auto sizes = [&a](const std::string& v) {
    a.sizes.clear();
    std::stringstream in(v);
    for (std::string item; std::getline(in, item, ',');)
      a.sizes.push_back(std::stoi(item));
  };
  bench::parseOptions(argc, argv,
    { { "--scene", bench::stringOption(a.scene) }, { "--bluntfin", bench::stringOption(a.bluntfin) },
      { "--sizes", sizes }, { "--frames", bench::intOption(a.frames) }, { "--warmup", bench::intOption(a.warmup) },
      { "--block", bench::intOption(a.block) }, { "--rotate", [&a](const std::string& v) { a.rotate = std::stod(v); } },
      { "--backend", bench::stringOption(a.backend) }, { "--threads", bench::intOption(a.threads) } });
  if (a.scene != "bluntfin" && a.scene != "default")
    throw std::invalid_argument("--scene is bluntfin or default");
  if (a.sizes.empty() || a.frames < 1 || a.block < 1 || a.warmup < 0 || a.threads < 1)
    throw std::invalid_argument("--sizes, --frames, --block and --threads positive, --warmup not negative");
  for (int s : a.sizes)
    if (s < 8)
      throw std::invalid_argument("--sizes must be at least 8");
  return a;
}

/// One display's frames: per frame, in ms.
struct Samples
{
  std::vector<double> rayCast, device, copyBack, display, rest, render, frame;
  bool eightBit = true;  ///< every timed frame drew in 8 bits
  bool shared = true;    ///< every timed frame's image stayed on the GPU
  std::string notShared; ///< why one did not
  int backend = -1;
};

/// One frame: the camera turns, the window renders and OpenGL finishes; kept in `out`
/// unless null.
void frame(vtkRenderWindow* win, vtkRenderer* ren, vtkVFRayMapper* mapper, double rotate, Samples* out)
{
  ren->GetActiveCamera()->Azimuth(rotate);
  const auto t0 = std::chrono::steady_clock::now();
  win->Render();
  win->WaitForCompletion(); // glFinish
  const double ms = bench::msSince(t0);
  if (mapper->GetActiveBackend() < 0)
    throw std::runtime_error("the mapper drew nothing");
  if (!out)
    return;
  out->rayCast.push_back(mapper->GetLastRayCastTimeMs());
  out->device.push_back(mapper->GetLastDeviceTimeMs());
  out->copyBack.push_back(mapper->GetLastCopyBackTimeMs());
  out->display.push_back(mapper->GetLastDisplayTimeMs());
  out->rest.push_back(mapper->GetLastRenderTimeMs() - mapper->GetLastRayCastTimeMs() - mapper->GetLastCopyBackTimeMs() -
    mapper->GetLastDisplayTimeMs());
  out->render.push_back(mapper->GetLastRenderTimeMs());
  out->frame.push_back(ms);
  out->eightBit = out->eightBit && mapper->GetLastDisplayEightBit();
  out->shared = out->shared && mapper->GetLastCudaOpenGLInterop();
  if (!mapper->GetLastCudaOpenGLInterop())
    out->notShared = mapper->GetCudaOpenGLInteropReason();
  out->backend = mapper->GetActiveBackend();
}

/// The displays: float, 8-bit through the host, 8-bit kept on the GPU.
constexpr int kDisplays = 3;
const char* const kDisplayNames[kDisplays] = { "float", "8-bit host", "8-bit GPU" };

void setDisplay(vtkVFRayMapper* mapper, int display)
{
  mapper->SetEightBitDisplay(display > 0);
  mapper->SetCudaOpenGLInterop(display == 2);
}

/// The displays in turn, in blocks of --block frames, the first frame of each block
/// untimed (a switch makes or frees the 8-bit buffers), until each has --frames timed
/// frames; --warmup untimed frames of each first.
void timeDisplays(vtkRenderWindow* win, vtkRenderer* ren, vtkVFRayMapper* mapper, const Args& a, Samples out[kDisplays])
{
  for (int d = 0; d < kDisplays; ++d)
  {
    setDisplay(mapper, d);
    for (int f = 0; f < a.warmup; ++f)
      frame(win, ren, mapper, a.rotate, nullptr);
  }
  while (int(out[kDisplays - 1].frame.size()) < a.frames)
    for (int d = 0; d < kDisplays; ++d)
    {
      setDisplay(mapper, d);
      frame(win, ren, mapper, a.rotate, nullptr);
      for (int f = 0; f < a.block && int(out[d].frame.size()) < a.frames; ++f)
        frame(win, ren, mapper, a.rotate, &out[d]);
    }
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
    const RegressionScene scene = regressionScene(a.scene == "bluntfin" ? "BluntFin" : "Default");
    auto property = propertyOf(scene.tf);

    vtkNew<vtkVFRayMapper> mapper;
    mapper->SetInputData(scene.grid);
    mapper->AutoAdjustSampleDistancesOff(); // one ray a pixel
    mapper->SetBackend(int(vfray::parseBackend(a.backend)));
    mapper->SetNumberOfThreads(a.threads);
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    vtkNew<vtkRenderer> ren;
    ren->AddVolume(volume);
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetMultiSamples(0);
    win->AddRenderer(ren);

    std::printf("vfray-window: vtkVFRayMapper on %s, %lld tets; backend asked %s, threads %d\n",
      a.scene == "bluntfin" ? "Blunt Fin (PLOT3D density), rainbow, opacity 0.6, unit distance 0.5"
                            : "the embedded C shell, rainbow, opacity 0.6, unit distance 0.2",
      static_cast<long long>(scene.grid->GetNumberOfCells()), a.backend.c_str(), a.threads);
    bool glShown = false;
    for (int size : a.sizes)
    {
      win->SetSize(size, size);
      ren->ResetCamera();
      ren->GetActiveCamera()->Azimuth(30.0);
      ren->GetActiveCamera()->Elevation(20.0);
      ren->GetActiveCamera()->OrthogonalizeViewUp();
      ren->ResetCameraClippingRange();
      // The layout is built here, once, outside the timed frames.
      win->Render();
      if (mapper->GetActiveBackend() < 0)
        throw std::runtime_error("the mapper drew nothing");
      if (!glShown)
      {
        std::printf("OpenGL renderer: %s\n", bench::glRenderer(win).c_str());
        glShown = true;
      }
      Samples rows[kDisplays];
      timeDisplays(win, ren, mapper, a, rows);
      std::printf("\n%d x %d, backend %s: median of %d frames of each display after %d warm-up, in turns of %d, "
                  "the camera turning %g degrees a frame\n",
        size, size, vtkVFRayMapper::GetBackendAsString(rows[0].backend), a.frames, a.warmup, a.block, a.rotate);
      std::printf("%-10s %10s %10s %10s %10s %10s %10s %10s %11s %10s\n", "display", "ray cast", "device", "copy back",
        "display", "rest", "Render()", "frame", "Render()/rc", "frame/rc");
      for (int d = 0; d < kDisplays; ++d)
      {
        const Samples& r = rows[d];
        const double rc = bench::median(r.rayCast), render = bench::median(r.render), fr = bench::median(r.frame);
        std::string note;
        if (d > 0 && !r.eightBit)
          note = "  (not 8-bit: the framebuffer holds more than 8 bits a channel)";
        else if (d == 2 && !r.shared)
          note = "  (not kept on the GPU: " + r.notShared + ")";
        std::printf("%-10s %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %11.3f %10.3f%s\n", kDisplayNames[d], rc,
          bench::median(r.device), bench::median(r.copyBack), bench::median(r.display), bench::median(r.rest), render,
          fr, render / rc, fr / rc, note.c_str());
      }
      std::printf("Z-buffer read: %s\n",
        mapper->GetLastZBufferRead() ? "yes" : "no (nothing beside the volume draws opaque geometry)");
      std::fflush(stdout);
    }
    std::printf("\nms: ray cast = GetLastRayCastTimeMs (device: of it, CUDA's kernels; 0 on OpenMP); copy back, "
                "display, Render() = GetLastCopyBackTimeMs, GetLastDisplayTimeMs, GetLastRenderTimeMs; rest = Render() "
                "less the three (the Z-buffer's read and conversion where it is read, the set-up); frame = window "
                "Render and glFinish; "
                "rc = ray cast\n");
    return 0;
  }
  catch (const SceneDataMissing& e)
  {
    std::fprintf(stderr, "vfray-window: %s (--bluntfin DIR, or --scene default)\n", e.what());
    return 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "vfray-window: %s\n", e.what());
    return 1;
  }
}
