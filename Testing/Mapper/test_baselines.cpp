// Each regression baseline (Testing/Data/Baseline/TestVFRayMapper*.png) against the
// independent reference renderer of the same scene at the window's pixel centres, after
// 8-bit quantisation: a baseline is only as good as this check.
#include "regression_scenes.h"

#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace mapper_test;

namespace
{

void checkBaseline(const std::string& scene, const std::string& file)
{
  const std::string path = std::string(VFRAY_BASELINE_DIR) + "/" + file;
  ASSERT_TRUE(std::ifstream(path).good()) << path;
  vtkNew<vtkPNGReader> png;
  png->SetFileName(path.c_str());
  png->Update();
  vtkImageData* im = png->GetOutput();
  const RegressionScene s = regressionScene(scene);
  ASSERT_EQ(im->GetDimensions()[0], s.size);
  ASSERT_EQ(im->GetDimensions()[1], s.size);
  vtkDataArray* px = im->GetPointData()->GetScalars();
  std::vector<float> base(4 * std::size_t(px->GetNumberOfTuples()), 0.0f);
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 3; ++k)
      base[4 * std::size_t(i) + k] = float(px->GetComponent(i, k) / 255.0);

  // The scene's camera, as the regression test sets it (nothing is rendered here).
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, s.size, s.size);
  setUp(st, s);
  vfray::Scene ref;
  ref.mesh = hostMesh(s.grid);
  ref.tf = s.tf;
  ref.camera = cameraOf(st.renderer, s.size, s.size, false);
  const std::vector<double> far = planeDistance(st.renderer, ref.camera, s.plane);
  const vfref::Image img = vfref::render(ref, {}, &far);
  std::vector<float> quantised(img.rgba.size());
  for (std::size_t k = 0; k < img.rgba.size(); ++k)
    quantised[k] = float(std::round(std::min(std::max(img.rgba[k], 0.0), 1.0) * 255.0) / 255.0);
  const Error e = rgbError(quantised, base);
  std::printf("%s: RMSE(RGB) %.3g, max %.3g against the 8-bit reference\n", file.c_str(), e.rmse, e.max);
  EXPECT_LE(e.rmse, 2e-3);
  double covered = 0.0;
  for (std::size_t p = 0; p < base.size(); p += 4)
    covered += base[p] + base[p + 1] + base[p + 2] > 0.0f;
  EXPECT_GT(covered / double(base.size() / 4), 0.1) << "baseline nearly empty";
}

} // namespace

TEST(Baselines, Wavelet)
{
  checkBaseline("Wavelet", "TestVFRayMapperWavelet.png");
}

TEST(Baselines, WaveletPlaneParallel)
{
  checkBaseline("WaveletPlaneParallel", "TestVFRayMapperWaveletPlaneParallel.png");
}
