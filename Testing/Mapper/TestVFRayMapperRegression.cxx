// Regression-image test of vtkVFRayMapper: renders a scene of regression_scenes.h and
// compares the window with its baseline (vtkRegressionTestImage).
//   TestVFRayMapperRegression SCENE -V BASELINE.png [-T TEMPDIR]
#include "regression_scenes.h"

#include <vtkRegressionTestImage.h>

#include <iostream>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: TestVFRayMapperRegression SCENE -V BASELINE.png [-T TEMPDIR]\n";
    return 1;
  }
  const mapper_test::RegressionScene scene = mapper_test::regressionScene(argv[1]);
  auto property = mapper_test::propertyOf(scene.tf);
  mapper_test::Stage stage(scene.grid, property, scene.size, scene.size);
  mapper_test::EventLog errors(stage.mapper);
  mapper_test::setUp(stage, scene);
  stage.window->Render();
  if (!errors.messages.empty() || stage.mapper->GetActiveBackend() != vtkVFRayMapper::OpenMP)
  {
    std::cerr << "the mapper failed: " << errors.all();
    return 1;
  }
  const int result = vtkRegressionTestImage(stage.window);
  return result == vtkRegressionTester::PASSED ? 0 : 1;
}
