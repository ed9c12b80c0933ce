// The VTK Python scripts of vtkVFRayMapper/README.md, run verbatim as the README says:
// render.py (between the render.py markers) on files written here, each PNG against the
// reference renderer's image of what the script says it renders (its camera and transfer
// function are those of the regression scene "Default" at 512 x 512, over the rendered
// array's range):
// - the embedded default scene as a .vtu (its active point scalars);
// - the same mesh as a legacy .vtk file with cell scalars only (the reference renders the
//   cells on vertices of their own, vfray::splitCells);
// - the same mesh whose only array is a 3-component point vector, not active (its
//   magnitude, computed here);
// - a file without any array: a clear error, no PNG;
// - Blunt Fin through plot3d.py (between the plot3d.py markers) and render.py (skipped
//   where the data is missing).
#include "reference_window.h"

#include "vfray/generate.h"

#include <vtkCellData.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace mapper_test;

namespace
{

/// The ```python block between the `name` markers of VFRAY_README ("" if none).
std::string readmeScript(const std::string& name)
{
  std::ifstream in(VFRAY_README);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string md = ss.str();
  const std::size_t begin = md.find("<!-- " + name + ": begin");
  const std::size_t end = md.find("<!-- " + name + ": end -->");
  if (begin == std::string::npos || end == std::string::npos || end < begin)
    return "";
  const std::string fence = "```python\n";
  const std::size_t code = md.find(fence, begin);
  const std::size_t close = md.rfind("```", end);
  if (code == std::string::npos || code > end || close <= code)
    return "";
  return md.substr(code + fence.size(), close - code - fence.size());
}

struct ScriptRun
{
  int status = -1;
  std::string output; ///< stdout and stderr
};

/// The README's script `name` saved in the test folder and run as the README says: the
/// build tree's package on PYTHONPATH, /usr/bin/python3 (ctest runs under xvfb-run, whose
/// display the child inherits).
ScriptRun runScript(const std::string& name, const std::vector<std::string>& args)
{
  ScriptRun r;
  const std::string script = readmeScript(name);
  if (script.empty())
  {
    r.output = "no " + name + " block in " + VFRAY_README;
    return r;
  }
  // A copy per test, so that no two tests write one file.
  const std::string py =
    std::string(VFRAY_TEST_DIR) + "/" + testing::UnitTest::GetInstance()->current_test_info()->name() + "-" + name;
  std::ofstream(py) << script;
  std::string cmd = "env PYTHONPATH='" + std::string(VFRAY_PYTHONPATH) + "' '" + VFRAY_PYTHON + "' '" + py + "'";
  for (const std::string& a : args)
    cmd += " '" + a + "'";
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p)
  {
    r.output = "cannot run " + cmd;
    return r;
  }
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;)
    r.output.append(buf, n);
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::printf("%s: exit %d\n%s", cmd.c_str(), r.status, r.output.c_str());
  return r;
}

std::string path(const std::string& file)
{
  return std::string(VFRAY_TEST_DIR) + "/" + file;
}

/// render.py on `input`: it must say `says`, and its PNG must be the reference's image of
/// scene `s` (at 512 x 512) to within one 8-bit step, RMSE(RGB) 1e-3. Returns what it
/// printed.
std::string expectScriptRenders(const std::string& input, const RegressionScene& s, const std::string& says)
{
  const std::string png = input + ".png";
  std::remove(png.c_str());
  const ScriptRun r = runScript("render.py", { input, png });
  EXPECT_EQ(r.status, 0) << r.output;
  if (r.status != 0)
    return r.output;
  EXPECT_NE(r.output.find(says), std::string::npos) << "render.py should say '" << says << "'";
  EXPECT_TRUE(std::ifstream(png).good()) << "no " << png;
  int W = 0, H = 0;
  const std::vector<float> image = readPNG(png, W, H);
  EXPECT_EQ(W, 512);
  EXPECT_EQ(H, 512);
  if (W != 512 || H != 512)
    return r.output;
  std::vector<char> compared;
  const std::vector<double> expected = referenceWindow(s, compared);
  const WindowError e = compareWindow(expected, compared, image);
  std::printf("render.py's PNG of %s: %.0f%% of the pixels not black; RMSE(RGB) %.3g, max %.3g "
              "against the 8-bit reference\n",
    input.c_str(), 100.0 * e.covered, e.rmse, e.max);
  EXPECT_GT(e.covered, 0.1) << "blank image";
  // As test_baselines: at most one 8-bit step from the 8-bit reference.
  EXPECT_LE(e.rmse, 1e-3);
  EXPECT_LE(e.max, 1.0 / 255 + 1e-6);
  return r.output;
}

/// The default scene's mesh as a grid without arrays, and the scene of its camera.
RegressionScene defaultScene(vfray::HostMesh& mesh)
{
  mesh = vfray::defaultSceneMesh(16);
  RegressionScene s = regressionScene("Default");
  s.size = 512;
  s.grid = gridOf(mesh);
  s.grid->GetPointData()->Initialize();
  return s;
}

/// render.py's unit distance for `grid`: its bounds' diagonal over the cube root of its
/// cell count (ParaView's default, an approximate cell length).
float scriptUnitDistance(vtkDataSet* grid)
{
  return float(grid->GetLength() / std::cbrt(double(grid->GetNumberOfCells())));
}

/// render.py's transfer function over `values` for `grid`.
vfray::TransferFunction scriptTF(const std::vector<float>& values, vtkDataSet* grid)
{
  const auto mm = std::minmax_element(values.begin(), values.end());
  return vfray::rainbowTF(*mm.first, *mm.second, 0.6f, scriptUnitDistance(grid));
}

} // namespace

TEST(Readme, ScriptRendersTheDefaultScene)
{
  RegressionScene s = regressionScene("Default");
  s.size = 512;
  const std::string vtu = path("readme-default.vtu");
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(vtu.c_str());
  writer->SetInputData(s.grid);
  ASSERT_EQ(writer->Write(), 1);
  s.tf.unitDistance = scriptUnitDistance(s.grid); // the scene's colours, render.py's unit
  expectScriptRenders(vtu, s, "rendering the point array 's'");
}

TEST(Readme, LegacyFileWithCellScalarsOnly)
{
  // One value per tet: the mean of its vertices', plus a checkerboard of tet parity so
  // that neighbours differ. A legacy file (binary, so the floats stay exact) whose only
  // array is the cell array "c".
  vfray::HostMesh mesh;
  RegressionScene s = defaultScene(mesh);
  std::vector<float> cells(mesh.numTets());
  vtkNew<vtkFloatArray> c;
  c->SetName("c");
  for (std::size_t t = 0; t < mesh.numTets(); ++t)
  {
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k)
      sum += mesh.scalars[std::size_t(mesh.tets[4 * t + k])];
    cells[t] = 0.25f * sum + ((t & 1) ? 0.1f : -0.1f);
    c->InsertNextValue(cells[t]);
  }
  s.grid->GetCellData()->SetScalars(c);
  const std::string vtk = path("readme-cells.vtk");
  vtkNew<vtkUnstructuredGridWriter> writer;
  writer->SetFileName(vtk.c_str());
  writer->SetFileTypeToBinary();
  writer->SetInputData(s.grid);
  ASSERT_EQ(writer->Write(), 1);

  // The reference draws point scalars: the cells on vertices of their own.
  s.referenceMesh = vfray::splitCells(mesh, cells);
  s.tf = scriptTF(cells, s.grid);
  expectScriptRenders(vtk, s, "rendering the cell array 'c'");
}

TEST(Readme, PointVectorByItsMagnitude)
{
  // The only array: a 3-component point array, not the active scalars, whose magnitude
  // differs from every component's pattern.
  vfray::HostMesh mesh;
  RegressionScene s = defaultScene(mesh);
  vtkNew<vtkFloatArray> v;
  v->SetName("velocity");
  v->SetNumberOfComponents(3);
  std::vector<float> magnitude(mesh.numPoints());
  for (std::size_t i = 0; i < mesh.numPoints(); ++i)
  {
    const float* x = &mesh.points[3 * i];
    const float tuple[3] = { mesh.scalars[i], 0.8f * x[0] + 0.3f, 0.5f * std::sin(3.0f * x[1]) };
    v->InsertNextTuple(tuple);
    double sum = 0.0;
    for (float comp : tuple)
      sum += double(comp) * double(comp);
    magnitude[i] = float(std::sqrt(sum));
  }
  s.grid->GetPointData()->AddArray(v);
  const std::string vtu = path("readme-vector.vtu");
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(vtu.c_str());
  writer->SetInputData(s.grid);
  ASSERT_EQ(writer->Write(), 1);

  vfray::HostMesh reference = mesh;
  reference.scalars = magnitude;
  s.referenceMesh = reference;
  s.tf = scriptTF(magnitude, s.grid);
  expectScriptRenders(vtu, s, "rendering the magnitude of the 3-component point array 'velocity'");
}

TEST(Readme, FileWithoutArraysIsAnError)
{
  vfray::HostMesh mesh;
  const RegressionScene s = defaultScene(mesh);
  const std::string vtu = path("readme-no-arrays.vtu"), png = vtu + ".png";
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(vtu.c_str());
  writer->SetInputData(s.grid);
  ASSERT_EQ(writer->Write(), 1);
  std::remove(png.c_str());
  const ScriptRun r = runScript("render.py", { vtu, png });
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(vtu + ": no point or cell array to render"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(png).good()) << "a PNG was written";
}

TEST(Readme, Plot3DSnippetOnBluntFin)
{
  RegressionScene s;
  try
  {
    s = regressionScene("BluntFin"); // its grid: block 0 tetrahedralized, as render.py does
  }
  catch (const SceneDataMissing& e)
  {
    GTEST_SKIP() << e.what();
  }
  const std::string dir = std::getenv("VFRAY_BLUNTFIN_DIR");
  const std::string vtm = path("readme-bluntfin.vtm");
  const ScriptRun r = runScript("plot3d.py", { dir + "/bluntfinxyz.bin", dir + "/bluntfinq.bin", vtm });
  ASSERT_EQ(r.status, 0) << r.output;
  s.size = 512;
  double range[2];
  s.grid->GetPointData()->GetScalars()->GetRange(range);
  s.tf = vfray::rainbowTF(float(range[0]), float(range[1]), 0.6f, scriptUnitDistance(s.grid)); // render.py's
  const std::string printed = expectScriptRenders(vtm, s, "rendering the point array 'Density'");
  // The tets of vfray-convert's Blunt Fin and of the mapper's regression scene.
  EXPECT_NE(printed.find(": 187395 tets"), std::string::npos) << printed;
}
