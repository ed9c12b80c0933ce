// Each regression baseline (Testing/Data/Baseline/TestVFRayMapper*.png) against the
// independent reference renderer of the same scene at the mapper's rays, shown as
// vtkRayCastImageDisplayHelper shows them, after 8-bit quantisation: a baseline is only
// as good as this check.
#include "regression_scenes.h"

#include "ref_camera.h"

#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace mapper_test;

namespace
{

constexpr double kTolerance = 2e-3; // RMSE over RGB, in [0, 1]

std::vector<float> readPNG(const std::string& path, int& w, int& h)
{
  vtkNew<vtkPNGReader> png;
  png->SetFileName(path.c_str());
  png->Update();
  vtkImageData* im = png->GetOutput();
  w = im->GetDimensions()[0];
  h = im->GetDimensions()[1];
  vtkDataArray* px = im->GetPointData()->GetScalars();
  std::vector<float> out(4 * std::size_t(px->GetNumberOfTuples()), 0.0f);
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 3; ++k)
      out[4 * std::size_t(i) + k] = float(px->GetComponent(i, k) / 255.0);
  return out;
}

/// Per pixel, t along the reference's (unit) ray of the first hit of the sphere, +inf
/// where it misses.
std::vector<double> sphereHits(const vfray::CameraDesc& desc, const Sphere& sp)
{
  const vfref::RayCamera c = vfref::RayCamera::fromDesc(desc);
  std::vector<double> t(std::size_t(c.width) * c.height, INFINITY);
  const vfref::Vec3 centre{ sp.centre.x, sp.centre.y, sp.centre.z };
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i)
    {
      vfref::Vec3 o, d;
      c.ray(i, j, o, d);
      const vfref::Vec3 oc = o - centre;
      const double b = vfref::dot(oc, d), q = vfref::dot(oc, oc) - sp.radius * sp.radius;
      const double disc = b * b - q;
      if (disc >= 0.0 && -b - std::sqrt(disc) > 0.0)
        t[std::size_t(j) * c.width + i] = -b - std::sqrt(disc);
    }
  return t;
}

/// The w x h premultiplied image as vtkRayCastImageDisplayHelper shows it in a W x H
/// viewport: a 16-bit texture whose corner texel centres lie on the viewport's edges,
/// linearly filtered at the window's pixel centres, over a black background.
std::vector<double> magnify(const std::vector<double>& img, int w, int h, int W, int H)
{
  auto texel = [&](int i, int j, int k) {
    const double c = std::min(std::max(img[4 * (std::size_t(j) * w + i) + k], 0.0), 1.0);
    return std::floor(c * 65535.0 + 0.5) / 65535.0;
  };
  std::vector<double> out(4 * std::size_t(W) * H, 0.0);
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I)
    {
      const double x = (I + 0.5) / W * (w - 1), y = (J + 0.5) / H * (h - 1);
      const int i = std::min(int(x), w - 2), j = std::min(int(y), h - 2);
      const double fx = x - i, fy = y - j;
      for (int k = 0; k < 4; ++k)
        out[4 * (std::size_t(J) * W + I) + k] = (1 - fy) * ((1 - fx) * texel(i, j, k) + fx * texel(i + 1, j, k)) +
          fy * ((1 - fx) * texel(i, j + 1, k) + fx * texel(i + 1, j + 1, k));
    }
  return out;
}

/// The mapper's image size for a viewport (vtkVFRayView's imageSize): h rays down,
/// w across as square as whole numbers allow.
void rayGridSize(const int viewport[2], float sampleDistance, int& w, int& h)
{
  h = std::max(2, int(float(viewport[1]) / sampleDistance));
  w = std::max(2, 1 + int(std::lround(double(h - 1) * viewport[0] / viewport[1])));
}

/// RMSE over RGB of the baseline of `baselineOf` against the reference of `scene`.
void measure(const std::string& scene, const std::string& baselineOf, double& rmse)
{
  rmse = INFINITY;
  const std::string file = "TestVFRayMapper" + baselineOf + ".png";
  RegressionScene s;
  try
  {
    s = regressionScene(scene);
  }
  catch (const SceneDataMissing& e)
  {
    GTEST_SKIP() << e.what();
  }
  const std::string path = std::string(VFRAY_BASELINE_DIR) + "/" + file;
  ASSERT_TRUE(std::ifstream(path).good()) << path;
  int W = 0, H = 0;
  const std::vector<float> base = readPNG(path, W, H);
  ASSERT_EQ(W, s.size);
  ASSERT_EQ(H, s.size);

  // The scene's camera, as the regression test sets it (nothing is rendered here).
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, s.size, s.size);
  setUp(st, s);
  vfray::Scene ref;
  ref.mesh = s.referenceMesh ? *s.referenceMesh : hostMesh(s.grid);
  ref.tf = s.tf;
  // The reference at the mapper's rays, shown as the display helper shows them. The
  // helper puts the corner texel centres on the viewport's edges, so even at sample
  // distance 1 the rays are not at the window's pixel centres (up to half a pixel off)
  // and each window pixel mixes two rays per axis: against a reference at the pixel
  // centres, that shift is an error at every silhouette (RMSE 2.7e-3 on the C shell) that
  // says nothing about the rays. At sample distance 2 a full-resolution reference would
  // measure the magnification, not the rays.
  int w = 0, h = 0;
  const int viewport[2] = { W, H };
  rayGridSize(viewport, s.sampleDistance, w, h);
  ref.camera = cameraOf(st.renderer, w, h, true);
  std::vector<double> far = planeDistance(st.renderer, ref.camera, s.plane);
  if (s.sphere)
  {
    const std::vector<double> hit = sphereHits(ref.camera, *s.sphere);
    for (std::size_t p = 0; p < far.size(); ++p)
      far[p] = std::min(far[p], hit[p]);
  }
  std::vector<double> expected = magnify(vfref::render(ref, {}, &far).rgba, w, h, W, H);
  std::vector<char> compared(std::size_t(W) * H, 1);
  if (s.sphere)
  {
    // The volume in front of the sphere over the sphere's colour at each window pixel.
    // At the silhouette a window pixel mixes rays on both sides, whose Z-buffer depth the
    // mapper reads at the pixel under each ray (up to half a pixel away): the image there
    // depends on where the sphere's edge crosses the pixels, not on the volume, so pixels
    // next to a pixel on the other side of the silhouette are not compared.
    const std::vector<double> hit = sphereHits(cameraOf(st.renderer, W, H, false), *s.sphere);
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
      {
        const std::size_t p = std::size_t(j) * W + i;
        if (std::isfinite(hit[p]))
          for (int k = 0; k < 3; ++k)
            expected[4 * p + k] += (1.0 - expected[4 * p + 3]) * s.sphere->color[k];
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
          {
            const int ii = std::min(std::max(i + di, 0), W - 1), jj = std::min(std::max(j + dj, 0), H - 1);
            if (std::isfinite(hit[std::size_t(jj) * W + ii]) != std::isfinite(hit[p]))
              compared[p] = 0;
          }
      }
  }
  double sum = 0.0, max = 0.0, covered = 0.0;
  std::size_t n = 0;
  for (std::size_t p = 0; p < compared.size(); ++p)
  {
    covered += base[4 * p] + base[4 * p + 1] + base[4 * p + 2] > 0.0f;
    if (!compared[p])
      continue;
    ++n;
    for (int k = 0; k < 3; ++k)
    {
      const double q = std::round(std::min(std::max(expected[4 * p + k], 0.0), 1.0) * 255.0) / 255.0;
      const double d = q - double(base[4 * p + k]);
      sum += d * d;
      max = std::max(max, std::fabs(d));
    }
  }
  rmse = std::sqrt(sum / (3.0 * double(n)));
  std::printf("%s: RMSE(RGB) %.3g, max %.3g against the 8-bit reference of %s over %zu of %zu "
              "pixels\n",
    file.c_str(), rmse, max, scene.c_str(), n, compared.size());
  EXPECT_GT(double(n) / double(compared.size()), 0.95) << "too few pixels compared";
  EXPECT_GT(covered / double(compared.size()), 0.1) << "baseline nearly empty";
}

void checkBaseline(const std::string& scene)
{
  double rmse = INFINITY;
  measure(scene, scene, rmse);
  if (!testing::Test::IsSkipped())
  {
    EXPECT_LE(rmse, kTolerance);
  }
}

} // namespace

TEST(Baselines, ANeighbouringSceneFails)
{
  // The check fails the baselines of close scenes: the same view in parallel projection,
  // and at sample distance 2 (3.3e-3 when measured).
  double rmse = 0.0;
  measure("Default", "DefaultParallel", rmse);
  EXPECT_GT(rmse, kTolerance);
  measure("Default", "DefaultSampleDistance2", rmse);
  EXPECT_GT(rmse, kTolerance);
}

TEST(Baselines, Wavelet)
{
  checkBaseline("Wavelet");
}

TEST(Baselines, WaveletPlaneParallel)
{
  checkBaseline("WaveletPlaneParallel");
}

TEST(Baselines, WaveletSphere)
{
  checkBaseline("WaveletSphere");
}

TEST(Baselines, DefaultInside)
{
  checkBaseline("DefaultInside");
}

TEST(Baselines, DefaultSampleDistance2)
{
  checkBaseline("DefaultSampleDistance2");
}

TEST(Baselines, Default)
{
  checkBaseline("Default");
}

TEST(Baselines, DefaultParallel)
{
  checkBaseline("DefaultParallel");
}

TEST(Baselines, Hexahedra)
{
  checkBaseline("Hexahedra");
}

TEST(Baselines, BluntFin)
{
  checkBaseline("BluntFin");
}
