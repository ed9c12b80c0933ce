// Pieces shared by the benchmark programs that render in a VTK window (vfray-demo,
// vfray-mappers): the cores every renderer gets, frame timing, the OpenGL renderer's
// name, and a float read-back of the window.
#pragma once

#include <vtkCamera.h>
#include <vtkFramebufferPass.h>
#include <vtkMultiThreader.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPixelBufferObject.h>
#include <vtkRenderStepsPass.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSMPTools.h>
#include <vtkTextureObject.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench
{

/// Every renderer gets the same cores: VTK's thread pools, Mesa's llvmpipe (read when
/// the GL library loads, so call this before the first window) and VF-Ray's OpenMP
/// backend (its NumberOfThreads, set by the caller).
inline void shareCores(int threads)
{
  const std::string n = std::to_string(threads);
  setenv("LP_NUM_THREADS", n.c_str(), 0);
  vtkMultiThreader::SetGlobalMaximumNumberOfThreads(threads);
  vtkMultiThreader::SetGlobalDefaultNumberOfThreads(threads);
  vtkSMPTools::Initialize(threads);
}

inline double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

inline double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Timing
{
  double firstMs = 0.0, medianMs = 0.0, minMs = 0.0, maxMs = 0.0;
};

/// `frames` window renders, each a new view (azimuth +0.5, -0.5, ... degrees), as while
/// the user turns the view; the camera ends where it started. Their times in ms.
inline std::vector<double> turningFrames(vtkRenderWindow* win, vtkRenderer* ren, int frames)
{
  vtkCamera* cam = ren->GetActiveCamera();
  std::vector<double> ms;
  for (int f = 0; f < frames; ++f)
  {
    cam->Azimuth(f % 2 ? -0.5 : 0.5);
    const auto t0 = std::chrono::steady_clock::now();
    win->Render();
    win->WaitForCompletion();
    ms.push_back(msSince(t0));
  }
  if (frames % 2)
    cam->Azimuth(-0.5);
  return ms;
}

inline Timing timing(double firstMs, const std::vector<double>& ms)
{
  Timing t;
  t.firstMs = firstMs;
  t.medianMs = median(ms);
  t.minMs = *std::min_element(ms.begin(), ms.end());
  t.maxMs = *std::max_element(ms.begin(), ms.end());
  return t;
}

/// One first frame (it builds each mapper's structures, timed apart), then `frames`
/// turning frames; then the scene's own view again, for the image.
inline Timing timeFrames(vtkRenderWindow* win, vtkRenderer* ren, int frames)
{
  const auto t0 = std::chrono::steady_clock::now();
  win->Render();
  win->WaitForCompletion();
  const double first = msSince(t0);
  const Timing t = timing(first, turningFrames(win, ren, frames));
  win->Render();
  return t;
}

/// The OpenGL renderer string of an initialised window ("unknown" where not reported).
inline std::string glRenderer(vtkRenderWindow* win)
{
  const char* gl = win->ReportCapabilities();
  const char* r = gl ? std::strstr(gl, "OpenGL renderer string:") : nullptr;
  if (!r)
    return "unknown";
  r += std::strlen("OpenGL renderer string:");
  r += std::strspn(r, " ");
  return std::string(r, std::strcspn(r, "\n"));
}

/// A renderer drawn into a 32-bit float RGBA texture (vtkFramebufferPass; in VTK 9.2
/// its colour format is a vtkTextureObject enum, Float32, not VTK_FLOAT), read back as
/// premultiplied RGBA floats. An 8-bit window read-back rounds every channel to 1/255
/// (an RMSE floor near 1e-3, larger than most of the errors measured); the float
/// texture keeps what the mappers blend. The background is black with alpha 0, so a
/// pixel holds exactly the volume's premultiplied colour and opacity, provided each
/// mapper blends premultiplied (ONE, ONE_MINUS_SRC_ALPHA) in colour and alpha, which the
/// slab check of vfray-mappers verifies.
class FloatTarget
{
public:
  explicit FloatTarget(vtkRenderer* ren)
  {
    Pass->SetColorFormat(vtkTextureObject::Float32);
    // VTK 9.2's GPU ray caster copies the depth buffer with a blit into a texture of
    // 32-bit fixed-point depth, and a blit needs equal formats: with the pass's default
    // (Float32) or Fixed24 it fails (GL_INVALID_OPERATION) and draws nothing.
    Pass->SetDepthFormat(vtkTextureObject::Fixed32);
    Pass->SetDelegatePass(Steps);
    ren->SetPass(Pass);
    ren->SetBackground(0.0, 0.0, 0.0);
    ren->SetBackgroundAlpha(0.0);
  }
  /// The last frame's w x h RGBA, row 0 at the bottom.
  std::vector<float> read(vtkRenderWindow* win)
  {
    win->MakeCurrent();
    vtkTextureObject* tex = Pass->GetColorTexture();
    vtkPixelBufferObject* pbo = tex ? tex->Download() : nullptr;
    if (!pbo)
      throw std::runtime_error("float read-back: no colour texture to download");
    const std::size_t n = std::size_t(tex->GetWidth()) * tex->GetHeight() * 4;
    std::vector<float> out;
    if (pbo->GetType() == VTK_FLOAT && tex->GetComponents() == 4)
      if (const float* p = static_cast<const float*>(pbo->MapPackedBuffer()))
      {
        out.assign(p, p + n);
        pbo->UnmapPackedBuffer();
      }
    pbo->Delete();
    if (out.size() != n)
      throw std::runtime_error("float read-back: the colour texture is not 4 x float");
    return out;
  }
  FloatTarget(const FloatTarget&) = delete;
  FloatTarget& operator=(const FloatTarget&) = delete;

private:
  vtkNew<vtkFramebufferPass> Pass;
  vtkNew<vtkRenderStepsPass> Steps;
};

} // namespace bench
