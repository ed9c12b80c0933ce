// The VTK Python script of vtkVFRayMapper/README.md (between the render.py markers),
// run verbatim on the embedded default scene written as a .vtu: its PNG against the
// reference renderer's image of the same scene (the regression scene "Default" at
// 512 x 512: the script's camera and transfer function are that scene's).
#include "reference_window.h"

#include <vtkXMLUnstructuredGridWriter.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace mapper_test;

namespace
{

/// The ```python block between the render.py markers of VFRAY_README ("" if none).
std::string readmeScript()
{
  std::ifstream in(VFRAY_README);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string md = ss.str();
  const std::size_t begin = md.find("<!-- render.py: begin");
  const std::size_t end = md.find("<!-- render.py: end -->");
  if (begin == std::string::npos || end == std::string::npos || end < begin)
    return "";
  const std::string fence = "```python\n";
  const std::size_t code = md.find(fence, begin);
  const std::size_t close = md.rfind("```", end);
  if (code == std::string::npos || code > end || close <= code)
    return "";
  return md.substr(code + fence.size(), close - code - fence.size());
}

} // namespace

TEST(Readme, ScriptRendersTheDefaultScene)
{
  const std::string script = readmeScript();
  ASSERT_FALSE(script.empty()) << "no render.py block in " << VFRAY_README;
  const std::string dir = VFRAY_TEST_DIR;
  const std::string py = dir + "/render.py", vtu = dir + "/readme-default.vtu", png = dir + "/readme-default.png";
  std::ofstream(py) << script;

  RegressionScene s = regressionScene("Default");
  s.size = 512;
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(vtu.c_str());
  writer->SetInputData(s.grid);
  ASSERT_EQ(writer->Write(), 1);
  std::remove(png.c_str());

  // As the README says to run it: the build tree's package on PYTHONPATH, /usr/bin/python3
  // (ctest runs under xvfb-run, whose display the child inherits).
  const std::string cmd = "env PYTHONPATH='" + std::string(VFRAY_PYTHONPATH) + "' '" + VFRAY_PYTHON + "' '" + py +
    "' '" + vtu + "' '" + png + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_TRUE(std::ifstream(png).good()) << "no " << png;

  int W = 0, H = 0;
  const std::vector<float> image = readPNG(png, W, H);
  ASSERT_EQ(W, 512);
  ASSERT_EQ(H, 512);
  std::vector<char> compared;
  const std::vector<double> expected = referenceWindow(s, compared);
  const WindowError e = compareWindow(expected, compared, image);
  std::printf("README script's PNG: %.0f%% of the pixels not black; RMSE(RGB) %.3g, max %.3g "
              "against the 8-bit reference\n",
    100.0 * e.covered, e.rmse, e.max);
  EXPECT_GT(e.covered, 0.1) << "blank image";
  // As test_baselines: at most one 8-bit step from the 8-bit reference.
  EXPECT_LE(e.rmse, 1e-3);
  EXPECT_LE(e.max, 1.0 / 255 + 1e-6);
}
