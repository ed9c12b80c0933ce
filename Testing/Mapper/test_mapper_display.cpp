// The window shows vtkVFRayMapper's rays exactly: at ImageSampleDistance 1 each pixel of
// the viewport gets its own ray's premultiplied colour composited over what was there
// (blend ONE, ONE_MINUS_SRC_ALPHA), no filtering, silhouettes included; a smaller image
// is magnified bilinearly with its texel centres where its rays were cast. Read back in
// 8 bits, and in float through a vtkFramebufferPass with a float colour texture (a
// framebuffer of the pass's own, as ParaView's compositing passes render into). On the
// backend under test (VFRAY_TEST_BACKEND).
#include "reference_window.h"

#include <vtkFramebufferPass.h>
#include <vtkPixelBufferObject.h>
#include <vtkRenderStepsPass.h>
#include <vtkTextureObject.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace mapper_test;

namespace
{

/// The renderer's frames go through a vtkFramebufferPass into a 32-bit float colour
/// texture of the viewport's size (then to the window), which read() returns as RGBA.
struct FloatTarget
{
  vtkNew<vtkRenderStepsPass> steps;
  vtkNew<vtkFramebufferPass> pass;

  explicit FloatTarget(vtkRenderer* ren)
  {
    pass->SetDelegatePass(steps);
    pass->SetColorFormat(vtkTextureObject::Float32);
    ren->SetPass(pass);
  }
  std::vector<float> read(vtkRenderWindow* win, int& w, int& h)
  {
    win->MakeCurrent();
    vtkTextureObject* t = pass->GetColorTexture();
    w = int(t->GetWidth());
    h = int(t->GetHeight());
    std::vector<float> out(4 * std::size_t(w) * h, -1.0f);
    if (t->GetComponents() != 4)
      return out;
    vtkPixelBufferObject* pbo = t->Download();
    unsigned int dims[2] = { unsigned(w), unsigned(h) };
    vtkIdType increments[2] = { 0, 0 };
    pbo->Download2D(VTK_FLOAT, out.data(), dims, 4, increments);
    pbo->Delete();
    return out;
  }
};

/// The largest change of any channel between neighbouring rays: large where the image
/// has silhouettes, which a display that is off by a fraction of a pixel, or filters
/// between rays, gets wrong by a like fraction of it.
double maxNeighbourStep(const std::vector<float>& img, int w, int h)
{
  double step = 0.0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i + 1 < w; ++i)
      for (int k = 0; k < 4; ++k)
      {
        const std::size_t p = 4 * (std::size_t(j) * w + i) + k;
        step = std::max(step, double(std::fabs(img[p + 4] - img[p])));
        if (j + 1 < h)
          step = std::max(step, double(std::fabs(img[p + 4 * std::size_t(w)] - img[p])));
      }
  return step;
}

/// Premultiplied `src` over `dst`, both flat RGBA.
std::vector<float> over(const std::vector<float>& src, const std::vector<float>& dst)
{
  std::vector<float> out(src.size());
  for (std::size_t p = 0; p < src.size(); p += 4)
    for (int k = 0; k < 4; ++k)
      out[p + k] = src[p + k] + (1.0f - src[p + 3]) * dst[p + k];
  return out;
}

/// Max over RGBA of |a - b|.
double maxDiff(const std::vector<float>& a, const std::vector<float>& b)
{
  if (a.size() != b.size() || a.empty())
    return INFINITY;
  double m = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p)
    m = std::max(m, double(std::fabs(a[p] - b[p])));
  return m;
}

/// The image moved by one pixel to the right (column 0 repeated): what a display one
/// pixel off would show.
std::vector<float> shifted(const std::vector<float>& img, int w, int h)
{
  std::vector<float> out(img);
  for (int j = 0; j < h; ++j)
    for (int i = w - 1; i > 0; --i)
      for (int k = 0; k < 4; ++k)
        out[4 * (std::size_t(j) * w + i) + k] = img[4 * (std::size_t(j) * w + i - 1) + k];
  return out;
}

} // namespace

TEST(MapperDisplay, EachPixelShowsItsRay8Bit)
{
  // The C shell, which has silhouettes everywhere, in a viewport that is not the window
  // (a black renderer under it clears the rest).
  const RegressionScene s = regressionScene("Default");
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, 240, 180);
  vtkNew<vtkRenderer> under;
  st.window->RemoveRenderer(st.renderer);
  st.window->AddRenderer(under);
  st.window->AddRenderer(st.renderer);
  st.renderer->SetViewport(0.1, 0.15, 0.85, 0.9);
  setUp(st, s);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  st.window->RemoveRenderer(under);

  int W = 0, H = 0, x0 = 0, y0 = 0;
  st.renderer->GetTiledSizeAndOrigin(&W, &H, &x0, &y0);
  ASSERT_EQ(st.mapper->GetLastImageSize()[0], W);
  ASSERT_EQ(st.mapper->GetLastImageSize()[1], H);
  const std::vector<float> rays = lastImage(st.mapper);
  const std::vector<float> window = grab(st.window); // 240 x 180, alpha 0
  // The viewport's pixels, and the rays' RGB rounded to 8 bits, alpha 0.
  std::vector<float> shown(4 * std::size_t(W) * H, 0.0f), expected(shown.size(), 0.0f);
  double outside = 0.0;
  for (int j = 0; j < 180; ++j)
    for (int i = 0; i < 240; ++i)
    {
      const std::size_t q = 4 * (std::size_t(j) * 240 + i);
      if (i < x0 || i >= x0 + W || j < y0 || j >= y0 + H)
      {
        outside = std::max({ outside, double(window[q]), double(window[q + 1]), double(window[q + 2]) });
        continue;
      }
      const std::size_t p = 4 * (std::size_t(j - y0) * W + (i - x0));
      for (int k = 0; k < 3; ++k)
      {
        shown[p + k] = window[q + k];
        expected[p + k] = float(std::round(std::min(std::max(double(rays[p + k]), 0.0), 1.0) * 255.0) / 255.0);
      }
    }
  const double err = maxDiff(shown, expected);
  const double step = maxNeighbourStep(rays, W, H);
  std::printf("%d x %d viewport at (%d, %d): window vs its rays rounded to 8 bits max %.3g; largest "
              "step between neighbouring rays %.3g\n",
    W, H, x0, y0, err, step);
  // Round to nearest: a pixel may only differ where a ray lies within float rounding of
  // half a step, which then goes either way.
  EXPECT_LE(err, 1.0 / 255 + 1e-6);
  EXPECT_LE(rgbError(shown, expected).rmse, 1e-4) << "more than a few pixels one step off";
  EXPECT_EQ(outside, 0.0) << "drawn outside the viewport";
  // The test can fail: the scene has silhouettes, and a display one pixel off misses
  // them by far.
  EXPECT_GT(step, 0.2);
  EXPECT_GT(maxDiff(shown, shifted(expected, W, H)), 0.1);
}

TEST(MapperDisplay, EachPixelShowsItsRayOverWhatIsThereFloat)
{
  // The C shell cut by an opaque sphere through its wall (IntermixIntersectingGeometry)
  // over a grey-blue background, in a float framebuffer: every pixel is its ray over
  // what the scene drew without the volume, to float rounding.
  RegressionScene s = regressionScene("Default");
  s.sphere = Sphere{ { 0.2, 0.0, 0.0 }, 0.7, { 0.8, 0.8, 0.8 } };
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, 220, 170);
  FloatTarget target(st.renderer);
  st.renderer->SetBackground(0.2, 0.3, 0.4);
  st.renderer->SetBackgroundAlpha(0.5);
  setUp(st, s);
  st.volume->VisibilityOff();
  st.window->Render();
  int w = 0, h = 0;
  const std::vector<float> before = target.read(st.window, w, h);
  st.volume->VisibilityOn();
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  const std::vector<float> after = target.read(st.window, w, h);
  ASSERT_EQ(w, 220);
  ASSERT_EQ(h, 170);
  ASSERT_EQ(st.mapper->GetLastImageSize()[0], w);
  ASSERT_EQ(st.mapper->GetLastImageSize()[1], h);
  const std::vector<float> rays = lastImage(st.mapper);
  const std::vector<float> expected = over(rays, before);
  const double err = maxDiff(after, expected);
  std::printf("float window vs its rays over the scene without the volume: max %.3g over RGBA; largest "
              "step between neighbouring rays %.3g\n",
    err, maxNeighbourStep(rays, w, h));
  EXPECT_LE(err, 1e-6);
  EXPECT_GT(maxNeighbourStep(rays, w, h), 0.2);
  EXPECT_GT(maxDiff(after, shifted(expected, w, h)), 0.1);
  // The rays stop at the sphere, whose depth the mapper read from the pass's framebuffer.
  st.mapper->IntermixIntersectingGeometryOff();
  st.window->Render();
  EXPECT_GT(maxDiff(rays, lastImage(st.mapper)), 0.1);
}

TEST(MapperDisplay, MagnifiedTexelCentresAreWhereTheRaysWent)
{
  // Sample distance 3 in a 200 x 160 viewport: 67 x 53 square texels of 160 / 53
  // pixels, which overhang the viewport's width by a quarter texel on each side. The
  // window at its pixel centres is the image filtered bilinearly with texel (i, j)'s
  // centre at its ray.
  const RegressionScene s = regressionScene("Default");
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, 200, 160);
  FloatTarget target(st.renderer);
  setUp(st, s);
  st.mapper->SetImageSampleDistance(3.0f);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  int W = 0, H = 0;
  const std::vector<float> window = target.read(st.window, W, H);
  const int w = st.mapper->GetLastImageSize()[0], h = st.mapper->GetLastImageSize()[1];
  ASSERT_EQ(w, 67);
  ASSERT_EQ(h, 53);
  const std::vector<float> rays = lastImage(st.mapper);
  const std::vector<float> expected = toFloat(magnify(std::vector<double>(rays.begin(), rays.end()), w, h, W, H));
  const Error e = rgbError(window, expected);
  // The same image with the texel centres half a texel off (the corner texels' centres
  // on the viewport's edges, as vtkRayCastImageDisplayHelper draws them).
  std::vector<double> cornered(expected.size());
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I)
    {
      const double x = (I + 0.5) / W * (w - 1), y = (J + 0.5) / H * (h - 1);
      const int i = std::min(int(x), w - 2), j = std::min(int(y), h - 2);
      const double fx = x - i, fy = y - j;
      auto at = [&](int ii, int jj, int k) { return double(rays[4 * (std::size_t(jj) * w + ii) + k]); };
      for (int k = 0; k < 4; ++k)
        cornered[4 * (std::size_t(J) * W + I) + k] = (1 - fy) * ((1 - fx) * at(i, j, k) + fx * at(i + 1, j, k)) +
          fy * ((1 - fx) * at(i, j + 1, k) + fx * at(i + 1, j + 1, k));
    }
  const Error off = rgbError(window, toFloat(cornered));
  std::printf("%d x %d image in %d x %d: window vs bilinear at the rays RMSE(RGB) %.3g, max %.3g; "
              "with the corner texels on the edges RMSE %.3g, max %.3g\n",
    w, h, W, H, e.rmse, e.max, off.rmse, off.max);
  // GPUs compute the filter's weights in fixed point (commonly 8 fractional bits): up to
  // 1/512 of the step between two texels, which reaches 0.6 here. Mesa's llvmpipe
  // filters float textures in float (3e-6).
  EXPECT_LE(e.max, 2e-3);
  EXPECT_LE(e.rmse, 2e-4);
  EXPECT_GT(off.rmse, 10 * e.rmse);
}
