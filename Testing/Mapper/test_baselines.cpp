// Each regression baseline (Testing/Data/Baseline/TestVFRayMapper*.png) against the
// independent reference renderer of the same scene at the mapper's rays, shown as
// vtkRayCastImageDisplayHelper shows them, after 8-bit quantisation: a baseline is only
// as good as this check.
#include "reference_window.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace mapper_test;

namespace
{

constexpr double kTolerance = 2e-3; // RMSE over RGB, in [0, 1]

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

  std::vector<char> compared;
  const std::vector<double> expected = referenceWindow(s, compared);
  const WindowError e = compareWindow(expected, compared, base);
  rmse = e.rmse;
  std::printf("%s: RMSE(RGB) %.3g, max %.3g against the 8-bit reference of %s over %zu of %zu "
              "pixels\n",
    file.c_str(), e.rmse, e.max, scene.c_str(), e.compared, compared.size());
  EXPECT_GT(double(e.compared) / double(compared.size()), 0.95) << "too few pixels compared";
  EXPECT_GT(e.covered, 0.1) << "baseline nearly empty";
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
