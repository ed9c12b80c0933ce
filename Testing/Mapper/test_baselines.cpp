// Each regression baseline (Testing/Data/Baseline/TestVFRayMapper*.png) against the
// independent reference renderer of the same scene at the window's pixel centres (at
// sample distance 2, at the mapper's rays, magnified as the mapper draws them), after
// 8-bit quantisation: a baseline is only as good as this check.
#include "reference_window.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace mapper_test;

namespace
{

// The window shows each ray as it is, so a baseline pixel differs from the 8-bit
// reference only where the rays' error (below 3e-5) or the framebuffer's 8-bit blending
// over opaque geometry crosses a rounding boundary: by one 8-bit step at most, on a few
// percent of the pixels (RMSE 1e-3 is one step on 6.5% of them).
constexpr double kTolerance = 1e-3;                // RMSE over RGB, in [0, 1]
constexpr double kMaxTolerance = 1.0 / 255 + 1e-6; // any channel of any compared pixel

/// RMSE and max over RGB of the baseline of `baselineOf` against the reference of
/// `scene`.
void measure(const std::string& scene, const std::string& baselineOf, double& rmse, double& max)
{
  rmse = max = INFINITY;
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

  std::vector<char> compared;
  const std::vector<double> expected = referenceWindow(s, compared);
  const WindowError e = compareWindow(expected, compared, base);
  rmse = e.rmse;
  max = e.max;
  std::printf("%s: RMSE(RGB) %.3g, max %.3g against the 8-bit reference of %s over %zu of %zu "
              "pixels\n",
    file.c_str(), e.rmse, e.max, scene.c_str(), e.compared, compared.size());
  EXPECT_GT(double(e.compared) / double(compared.size()), 0.95) << "too few pixels compared";
  EXPECT_GT(e.covered, 0.1) << "baseline nearly empty";
}

void checkBaseline(const std::string& scene)
{
  double rmse = INFINITY, max = INFINITY;
  measure(scene, scene, rmse, max);
  if (!testing::Test::IsSkipped())
  {
    EXPECT_LE(rmse, kTolerance);
    EXPECT_LE(max, kMaxTolerance);
  }
}

} // namespace

TEST(Baselines, ANeighbouringSceneFails)
{
  // The check fails the baselines of close scenes: the same view in parallel projection
  // (RMSE 0.031 when measured), and at sample distance 2 (RMSE 4.5e-3, max 0.27).
  double rmse = 0.0, max = 0.0;
  measure("Default", "DefaultParallel", rmse, max);
  EXPECT_GT(rmse, kTolerance);
  EXPECT_GT(max, kMaxTolerance);
  measure("Default", "DefaultSampleDistance2", rmse, max);
  EXPECT_GT(rmse, kTolerance);
  EXPECT_GT(max, kMaxTolerance);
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
