// Regression-image test of vtkVFRayMapper: renders a scene of regression_scenes.h on
// the backend under test (VFRAY_TEST_BACKEND, mapper_test_util.h) and compares the
// window with its baseline (vtkRegressionTestImage).
//   TestVFRayMapperRegression SCENE -V BASELINE.png [-T TEMPDIR]
// Exit status 125 (a skip), before anything is rendered: the scene's data is not on this
// machine, or the CUDA backend is asked for and cannot draw here. 1: a failure, also for
// a VFRAY_TEST_BACKEND that names no backend.
#include "regression_scenes.h"

#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkRegressionTestImage.h>

#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: TestVFRayMapperRegression SCENE -V BASELINE.png [-T TEMPDIR]\n";
    return 1;
  }
  vfray::Backend backend = vfray::Backend::Auto;
  try
  {
    backend = mapper_test::testBackend();
  }
  catch (const std::exception& e)
  {
    std::cerr << e.what() << "\n";
    return 1;
  }
  std::string why;
  if (backend == vfray::Backend::CUDA && !mapper_test::cudaHere(&why))
  {
    std::cout << "skipped: VFRAY_TEST_BACKEND asks for CUDA, which cannot draw here: " << why << "\n";
    return 125; // ctest's SKIP_RETURN_CODE
  }
  mapper_test::RegressionScene scene;
  try
  {
    scene = mapper_test::regressionScene(argv[1]);
  }
  catch (const mapper_test::SceneDataMissing& e)
  {
    std::cout << "skipped: " << e.what() << "\n";
    return 125; // ctest's SKIP_RETURN_CODE
  }
  auto property = mapper_test::propertyOf(scene.tf);
  mapper_test::Stage stage(scene.grid, property, scene.size, scene.size);
  mapper_test::EventLog errors(stage.mapper);
  mapper_test::setUp(stage, scene);
  stage.window->Render();
  const std::string wrongBackend = mapper_test::drawnBy(stage.mapper);
  if (!errors.messages.empty() || !wrongBackend.empty())
  {
    std::cerr << "the mapper failed: " << errors.all() << wrongBackend << "\n";
    return 1;
  }
  const char* baseline = nullptr;
  const char* temp = ".";
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::strcmp(argv[i], "-V") == 0)
      baseline = argv[i + 1];
    if (std::strcmp(argv[i], "-T") == 0)
      temp = argv[i + 1];
  }
  if (!baseline || !std::ifstream(baseline))
  {
    // vtkRegressionTestImage would write the image in the baseline's place and pass.
    const std::string out = std::string(temp) + "/TestVFRayMapper" + argv[1] + ".png";
    vtkNew<vtkWindowToImageFilter> w2i;
    w2i->SetInput(stage.window);
    w2i->SetInputBufferTypeToRGB();
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(out.c_str());
    writer->SetInputConnection(w2i->GetOutputPort());
    writer->Write();
    std::cerr << "no baseline " << (baseline ? baseline : "(no -V)") << "; this image: " << out << "\n";
    return 1;
  }
  const int result = vtkRegressionTestImage(stage.window);
  if (result != vtkRegressionTester::PASSED)
    return 1;

  // VTK 9.2's image comparison ignores per-pixel differences below its threshold (105 of
  // 3 x 255), which passes even the other scene's baseline (RMSE 0.07). So also: the
  // window against the baseline, RMSE over RGB within about a quarter of an 8-bit step.
  vtkNew<vtkPNGReader> png;
  png->SetFileName(baseline);
  png->Update();
  vtkDataArray* px = png->GetOutput()->GetPointData()->GetScalars();
  std::vector<float> base(4 * std::size_t(px->GetNumberOfTuples()), 0.0f);
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 3; ++k)
      base[4 * std::size_t(i) + k] = float(px->GetComponent(i, k) / 255.0);
  const mapper_test::Error e = mapper_test::rgbError(mapper_test::grab(stage.window), base);
  std::cout << "window vs baseline: RMSE(RGB) " << e.rmse << ", max " << e.max << "\n";
  return e.rmse <= 1e-3 ? 0 : 1;
}
