// The 8-bit display (vtkVFRayMapper::EightBitDisplay): in an 8-bit window the image comes
// back from the backend rounded to 8 bits and is drawn as an 8-bit texture, and over
// black the window is exactly the float rays rounded to nearest; GetLastImage still gives
// the float image, the library's own; a float framebuffer, a magnified image or the
// property off keep the float texture; over other content a pixel moves by at most one
// 8-bit step; where CUDA draws and OpenGL runs on its device the 8-bit image may stay there
// (CudaOpenGLInterop) and the window is the same.
#include "regression_scenes.h"

#include "vfray/renderer.h"

#include <vtkFramebufferPass.h>
#include <vtkRenderStepsPass.h>
#include <vtkTextureObject.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

using namespace mapper_test;

namespace
{

/// The window's RGBA bytes, row 0 at the bottom.
std::vector<int> windowBytes(vtkRenderWindow* win)
{
  vtkNew<vtkWindowToImageFilter> w2i;
  w2i->SetInput(win);
  w2i->SetInputBufferTypeToRGBA();
  w2i->ReadFrontBufferOff();
  w2i->Update();
  vtkDataArray* px = w2i->GetOutput()->GetPointData()->GetScalars();
  std::vector<int> out(4 * std::size_t(px->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 4; ++k)
      out[4 * std::size_t(i) + k] = int(px->GetComponent(i, k));
  return out;
}

/// The byte nearest to 255 x, x clamped to [0, 1], computed apart from the library.
int nearestByte(float x)
{
  const double c = std::min(std::max(double(x), 0.0), 1.0);
  return int(std::lround(255.0 * c));
}

/// Largest |a - b| over the first `channels` of each RGBA pixel.
int maxStep(const std::vector<int>& a, const std::vector<int>& b, int channels)
{
  if (a.size() != b.size() || a.empty())
    return 1 << 30;
  int m = 0;
  for (std::size_t p = 0; p < a.size(); p += 4)
    for (int k = 0; k < channels; ++k)
      m = std::max(m, std::abs(a[p + k] - b[p + k]));
  return m;
}

/// The C shell of the regression scenes, with silhouettes everywhere, at one ray a pixel;
/// with `overContent`, in front of an opaque grey sphere over a coloured background.
struct ShellStage
{
  RegressionScene scene = regressionScene("Default");
  vtkSmartPointer<vtkVolumeProperty> property = propertyOf(scene.tf);
  Stage stage;
  ShellStage(int w, int h, bool overContent = false)
    : stage(scene.grid, property, w, h)
  {
    if (overContent)
    {
      scene.sphere = Sphere{ { 0.2, 0.0, 0.0 }, 0.7, { 0.8, 0.8, 0.8 } };
      stage.renderer->SetBackground(0.2, 0.3, 0.45);
    }
    setUp(stage, scene);
  }
};

} // namespace

TEST(MapperEightBit, WindowIsTheFloatRaysRoundedOverBlack)
{
  ShellStage s(160, 120);
  Stage& st = s.stage;
  st.window->Render();
  ASSERT_TRUE(st.mapper->GetLastDisplayEightBit()) << "an 8-bit window, one ray a pixel: the 8-bit display";
  ASSERT_EQ(st.mapper->GetLastImageSize()[0], 160);
  ASSERT_EQ(st.mapper->GetLastImageSize()[1], 120);
  const std::vector<float> rays = lastImage(st.mapper);
  const std::vector<int> window = windowBytes(st.window);
  ASSERT_EQ(rays.size(), window.size());
  std::vector<int> rounded(rays.size());
  for (std::size_t c = 0; c < rays.size(); ++c)
    rounded[c] = nearestByte(rays[c]);
  // Colour, and alpha where the window keeps it (the background's alpha is 0, so the
  // framebuffer's alpha is the ray's).
  EXPECT_EQ(maxStep(window, rounded, 3), 0) << "the window is not its float rays rounded to 8 bits";
  const bool windowAlpha = maxStep(window, std::vector<int>(window.size(), 255), 4) > 0;
  if (windowAlpha)
  {
    EXPECT_EQ(maxStep(window, rounded, 4), 0) << "alpha";
  }
  // The test can fail: the rays cover part of the window, with steps far beyond one.
  std::size_t covered = 0;
  for (std::size_t p = 0; p < rays.size(); p += 4)
    covered += rays[p + 3] > 0.01f ? 1 : 0;
  EXPECT_GT(covered, rays.size() / 4 / 10);

  // The float image is the kernel library's own for the same scene and camera.
  const vtkVFRayMapper::BackendType drew = vtkVFRayMapper::BackendType(st.mapper->GetActiveBackend());
  vfray::Scene lib;
  lib.mesh = hostMesh(s.scene.grid);
  lib.tf = s.scene.tf;
  lib.camera = cameraOf(st.renderer, 160, 120);
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(lib.mesh));
  vfray::Renderer r(drew == vtkVFRayMapper::CUDA ? vfray::Backend::CUDA : vfray::Backend::OpenMP);
  vfray::Image img;
  r.render(layout, vfray::TFTable(lib.tf), vfray::Camera::fromDesc(lib.camera), {}, img);
  EXPECT_EQ(flat(img), rays) << "GetLastImage is not the library's float image";

  // The float display of the same frame shows the same window.
  const double rayCast = st.mapper->GetLastRayCastTimeMs(), copyBack = st.mapper->GetLastCopyBackTimeMs(),
               display = st.mapper->GetLastDisplayTimeMs(), whole = st.mapper->GetLastRenderTimeMs();
  std::printf("8-bit display on %s: ray cast %.2f ms, copy back %.2f ms, display %.2f ms, Render %.2f ms\n",
    vtkVFRayMapper::GetBackendAsString(drew), rayCast, copyBack, display, whole);
  if (drew == vtkVFRayMapper::CUDA)
  {
    EXPECT_GT(st.mapper->GetLastDeviceTimeMs(), 0.0);
    EXPECT_LE(st.mapper->GetLastDeviceTimeMs(), rayCast);
  }
  else
  {
    EXPECT_EQ(st.mapper->GetLastDeviceTimeMs(), 0.0);
  }
  EXPECT_GE(copyBack, 0.0);
  EXPECT_GT(display, 0.0);
  EXPECT_LE(rayCast + copyBack + display, whole);
  st.mapper->EightBitDisplayOff();
  st.window->Render();
  EXPECT_FALSE(st.mapper->GetLastDisplayEightBit());
  EXPECT_EQ(lastImage(st.mapper), rays);
  // The float texture is rounded by OpenGL, which may give either of the two nearest
  // bytes (the OpenGL specification's float to normalized fixed-point conversion; it
  // only recommends the nearest): at most one step from the 8-bit display. Mesa's
  // llvmpipe rounded to nearest here; NVIDIA's moved 552 of 76,800 channels on an H100.
  const std::vector<int> floatWindow = windowBytes(st.window);
  std::size_t moved = 0;
  for (std::size_t c = 0; c < window.size(); ++c)
    moved += floatWindow[c] != window[c] ? 1 : 0;
  EXPECT_LE(maxStep(floatWindow, window, 4), 1) << "the float display shows another window";
  std::printf("float against 8-bit display: %zu of %zu channels one step apart\n", moved, window.size());
}

TEST(MapperEightBit, FloatWhereTheFramebufferOrTheImageNeedIt)
{
  ShellStage s(120, 90);
  Stage& st = s.stage;
  st.window->Render();
  EXPECT_TRUE(st.mapper->GetLastDisplayEightBit());
  const std::vector<float> rays = lastImage(st.mapper);

  // A magnified image is filtered between texels: float texels.
  st.mapper->SetImageSampleDistance(2.0f);
  st.window->Render();
  EXPECT_EQ(st.mapper->GetLastImageSize()[1], 45);
  EXPECT_FALSE(st.mapper->GetLastDisplayEightBit()) << "an 8-bit display of a magnified image";
  st.mapper->SetImageSampleDistance(1.0f);

  // A render pass into a float framebuffer (as ParaView's and the float read-back's).
  vtkNew<vtkRenderStepsPass> steps;
  vtkNew<vtkFramebufferPass> pass;
  pass->SetDelegatePass(steps);
  pass->SetColorFormat(vtkTextureObject::Float32);
  st.renderer->SetPass(pass);
  st.window->Render();
  EXPECT_FALSE(st.mapper->GetLastDisplayEightBit()) << "an 8-bit display into a float framebuffer";
  EXPECT_EQ(lastImage(st.mapper), rays);
  // Such a pass with an 8-bit colour texture (a pass makes its texture once).
  vtkNew<vtkRenderStepsPass> steps8;
  vtkNew<vtkFramebufferPass> pass8;
  pass8->SetDelegatePass(steps8);
  pass8->SetColorFormat(vtkTextureObject::Fixed8);
  st.renderer->SetPass(pass8);
  st.window->Render();
  EXPECT_TRUE(st.mapper->GetLastDisplayEightBit()) << "a float display into an 8-bit framebuffer";
  EXPECT_EQ(lastImage(st.mapper), rays);
  st.renderer->SetPass(nullptr);
  pass->ReleaseGraphicsResources(st.window);
  pass8->ReleaseGraphicsResources(st.window);
}

TEST(MapperEightBit, OverOtherContentAtMostOneStep)
{
  // The C shell in front of an opaque grey sphere, over a coloured background: colour
  // and alpha each rounded before the blend, against the float texture rounded once
  // after it.
  ShellStage s(140, 110, true);
  Stage& st = s.stage;
  st.window->Render();
  ASSERT_TRUE(st.mapper->GetLastDisplayEightBit());
  const std::vector<int> eight = windowBytes(st.window);
  st.mapper->EightBitDisplayOff();
  st.window->Render();
  const std::vector<int> floats = windowBytes(st.window);
  const int steps = maxStep(eight, floats, 3);
  std::size_t moved = 0;
  for (std::size_t p = 0; p < eight.size(); p += 4)
    moved += eight[p] != floats[p] || eight[p + 1] != floats[p + 1] || eight[p + 2] != floats[p + 2] ? 1 : 0;
  std::printf("8-bit against float texture over the sphere and background: max %d steps, %zu of %zu pixels moved\n",
    steps, moved, eight.size() / 4);
  EXPECT_LE(steps, 1);
}

// CudaOpenGLInterop: where the CUDA backend draws and the window's OpenGL runs on its
// device, the 8-bit image goes to the texture through OpenGL's pixel buffer without
// leaving the device, and the window is byte for byte the one the image brought to the
// host gives: over other content, after the window changes size (a new buffer) and
// after the camera moves (a buffer left stale would show the last frame). Skipped
// elsewhere (the OpenMP backend, Mesa's OpenGL), with the mapper's reason.
TEST(MapperEightBit, ImageKeptOnTheDeviceShowsTheSameWindow)
{
  ShellStage s(160, 120, true);
  Stage& st = s.stage;
  st.window->Render();
  ASSERT_TRUE(st.mapper->GetLastDisplayEightBit());
  if (!st.mapper->GetLastCudaOpenGLInterop())
    GTEST_SKIP() << "the image was not shared with OpenGL: " << st.mapper->GetCudaOpenGLInteropReason();
  EXPECT_STREQ(st.mapper->GetCudaOpenGLInteropReason(), "");
  EXPECT_EQ(st.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  std::vector<std::vector<int>> shared;
  for (int view = 0; view < 3; ++view)
  {
    if (view == 1)
      st.window->SetSize(100, 90);
    if (view == 2)
      st.renderer->GetActiveCamera()->Azimuth(25.0);
    st.mapper->CudaOpenGLInteropOn();
    st.window->Render();
    EXPECT_TRUE(st.mapper->GetLastCudaOpenGLInterop()) << view;
    shared.push_back(windowBytes(st.window));
    const std::vector<float> rays = lastImage(st.mapper);
    st.mapper->CudaOpenGLInteropOff();
    st.window->Render();
    EXPECT_FALSE(st.mapper->GetLastCudaOpenGLInterop());
    EXPECT_TRUE(st.mapper->GetLastDisplayEightBit());
    EXPECT_EQ(windowBytes(st.window), shared.back()) << "view " << view << ": the shared image shows otherwise";
    EXPECT_EQ(lastImage(st.mapper), rays) << "GetLastImage";
  }
  EXPECT_NE(shared[0].size(), shared[1].size());
  EXPECT_GT(maxStep(shared[1], shared[2], 3), 8) << "the camera moved: the window must change";
}

// Where the image is not shared, the mapper says why, and draws it the host's way.
TEST(MapperEightBit, SaysWhyTheImageIsNotShared)
{
  ShellStage s(80, 60);
  Stage& st = s.stage;
  const int backend = st.mapper->GetBackend();
  st.mapper->SetBackend(vtkVFRayMapper::OpenMP);
  st.window->Render();
  EXPECT_TRUE(st.mapper->GetLastDisplayEightBit());
  EXPECT_FALSE(st.mapper->GetLastCudaOpenGLInterop());
  EXPECT_STREQ(st.mapper->GetCudaOpenGLInteropReason(), "the backend is OpenMP");
  st.mapper->SetBackend(backend);
  st.mapper->CudaOpenGLInteropOff();
  st.window->Render();
  EXPECT_FALSE(st.mapper->GetLastCudaOpenGLInterop());
  EXPECT_STREQ(st.mapper->GetCudaOpenGLInteropReason(), "CudaOpenGLInterop is off");
  st.mapper->CudaOpenGLInteropOn();
  st.mapper->EightBitDisplayOff();
  st.window->Render();
  EXPECT_FALSE(st.mapper->GetLastCudaOpenGLInterop());
  EXPECT_NE(std::string(st.mapper->GetCudaOpenGLInteropReason()).find("not 8-bit"), std::string::npos)
    << st.mapper->GetCudaOpenGLInteropReason();
  st.mapper->EightBitDisplayOn();
  st.window->Render();
  // Shared, or not with a reason (no device, or OpenGL elsewhere than on it).
  EXPECT_EQ(std::string(st.mapper->GetCudaOpenGLInteropReason()).empty(), bool(st.mapper->GetLastCudaOpenGLInterop()))
    << st.mapper->GetCudaOpenGLInteropReason();
  std::printf("8-bit image shared with OpenGL: %s%s\n",
    st.mapper->GetLastCudaOpenGLInterop() ? "yes" : "no: ", st.mapper->GetCudaOpenGLInteropReason());
}

TEST(MapperEightBit, PrintSelf)
{
  vtkNew<vtkVFRayMapper> m;
  std::ostringstream os;
  m->Print(os);
  for (const char* name : { "EightBitDisplay: On", "LastDisplayEightBit: Off", "CudaOpenGLInterop: On",
         "LastCudaOpenGLInterop: Off", "LastDeviceTimeMs: 0", "LastCopyBackTimeMs: 0", "LastDisplayTimeMs: 0" })
    EXPECT_NE(os.str().find(name), std::string::npos) << name;
  m->EightBitDisplayOff();
  EXPECT_EQ(m->GetEightBitDisplay(), 0);
  m->SetEightBitDisplay(5);
  EXPECT_EQ(m->GetEightBitDisplay(), 1);
  m->CudaOpenGLInteropOff();
  EXPECT_EQ(m->GetCudaOpenGLInterop(), 0);
}
