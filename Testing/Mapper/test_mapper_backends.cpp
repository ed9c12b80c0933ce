// The CUDA backend against the OpenMP backend through vtkVFRayMapper: each regression
// scene (regression_scenes.h; Blunt Fin also at 512 x 512) rendered by one mapper in
// the shared offscreen window with SetBackendToOpenMP, then with SetBackendToCUDA, the
// same camera and the same layout; the two float images (GetLastImage) must agree as
// the kernel library's CUDA image tests require, RMSE over RGB <= 1e-5. Both must have
// drawn the scene: two empty images agree too. Built with VFRAY_TEST_NEEDS_CUDA, so the
// whole program skips (exit 77) where no CUDA device is usable.
#include "regression_scenes.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using namespace mapper_test;

namespace
{

/// The CUDA image against the OpenMP image, RMSE over RGB (the bound of the kernel
/// library's tests of the CUDA image against the OpenMP image).
constexpr double kTolerance = 1e-5;

/// The fraction of the pixels the volume covers (alpha above 0.01).
double covered(const std::vector<float>& img)
{
  std::size_t n = 0;
  for (std::size_t p = 3; p < img.size(); p += 4)
    n += img[p] > 0.01f;
  return img.empty() ? 0.0 : double(n) / double(img.size() / 4);
}

/// Renders `s` with OpenMP, then CUDA, and compares the two images.
void compareBackends(const RegressionScene& s, const std::string& what)
{
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, s.size, s.size);
  setUp(st, s);
  EventLog errors(st.mapper);

  st.mapper->SetBackendToOpenMP();
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  const std::vector<float> openmp = lastImage(st.mapper);
  const int w = st.mapper->GetLastImageSize()[0], h = st.mapper->GetLastImageSize()[1];

  st.mapper->SetBackendToCUDA();
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  const std::vector<float> cuda = lastImage(st.mapper);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(st.mapper->GetNumberOfLayoutBuilds(), 1) << "the backends should have drawn the same layout";
  ASSERT_EQ(st.mapper->GetLastImageSize()[0], w);
  ASSERT_EQ(st.mapper->GetLastImageSize()[1], h);
  ASSERT_EQ(cuda.size(), 4 * std::size_t(w) * std::size_t(h));
  ASSERT_EQ(openmp.size(), cuda.size());

  const Error e = rgbError(cuda, openmp);
  const double coveredCuda = covered(cuda), coveredOpenMP = covered(openmp);
  std::printf("%s, %d x %d rays: CUDA vs OpenMP RMSE(RGB) %.3g, max %.3g; covered %.3f (CUDA), %.3f (OpenMP)\n",
    what.c_str(), w, h, e.rmse, e.max, coveredCuda, coveredOpenMP);
  EXPECT_LE(e.rmse, kTolerance) << what << ": max " << e.max;
  // The scenes cover more than a tenth of their images (test_baselines checks as much of
  // their baselines), so an empty or nearly empty image is a failure, not a match.
  EXPECT_GT(coveredCuda, 0.1) << what << ": the CUDA image is (nearly) empty";
  EXPECT_GT(coveredOpenMP, 0.1) << what << ": the OpenMP image is (nearly) empty";
}

/// The scenes of VFRAY_REGRESSION_SCENES (Testing/Mapper/CMakeLists.txt), one per
/// baseline.
std::vector<std::string> regressionSceneNames()
{
  std::vector<std::string> names;
  std::istringstream in(VFRAY_REGRESSION_SCENES);
  for (std::string name; std::getline(in, name, ',');)
    if (!name.empty())
      names.push_back(name);
  return names;
}

class BackendsOnScene : public testing::TestWithParam<std::string>
{
};

} // namespace

TEST_P(BackendsOnScene, CUDAEqualsOpenMP)
{
  RegressionScene s;
  try
  {
    s = regressionScene(GetParam());
  }
  catch (const SceneDataMissing& e)
  {
    GTEST_SKIP() << e.what();
  }
  compareBackends(s, GetParam());
}

INSTANTIATE_TEST_SUITE_P(RegressionScenes, BackendsOnScene, testing::ValuesIn(regressionSceneNames()),
  [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(MapperBackends, BluntFin512CUDAEqualsOpenMP)
{
  RegressionScene s;
  try
  {
    s = regressionScene("BluntFin");
  }
  catch (const SceneDataMissing& e)
  {
    GTEST_SKIP() << e.what();
  }
  ASSERT_EQ(s.size, 256) << "the regression scene is 256 x 256; this case is the 512 x 512 one";
  s.size = 512;
  compareBackends(s, "BluntFin at 512 x 512");
}
