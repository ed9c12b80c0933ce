// vtkVFRayMapper on multi-component arrays: the colour transfer function's vector mode
// (vtkScalarsToColors::MAGNITUDE, COMPONENT with VectorComponent) picks the scalar that
// is rendered, for point and cell data; the image is the independent reference
// renderer's of that scalar computed here; a switch of mode replaces only the scalars;
// the warning says what is rendered. On the backend under test (VFRAY_TEST_BACKEND).
#include "mapper_test_util.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkScalarsToColors.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace mapper_test;

namespace
{

constexpr int kMagnitude = -1;

/// The wavelet grid with the 3-component point array "v": (s, 150 + 8 x, 100 - 6 y z / 4)
/// from the wavelet's scalar s and the point (x, y, z), so that the magnitude and each
/// component draw differently.
vtkSmartPointer<vtkUnstructuredGrid> vectorGrid(int n)
{
  auto grid = wavelet(n);
  vtkDataArray* s = grid->GetPointData()->GetScalars();
  vtkNew<vtkFloatArray> v;
  v->SetName("v");
  v->SetNumberOfComponents(3);
  v->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double x[3];
    grid->GetPoint(i, x);
    v->SetTypedComponent(i, 0, float(s->GetComponent(i, 0)));
    v->SetTypedComponent(i, 1, float(150.0 + 8.0 * x[0]));
    v->SetTypedComponent(i, 2, float(100.0 - 1.5 * x[1] * x[2]));
  }
  grid->GetPointData()->AddArray(v);
  return grid;
}

/// The scalar the test expects of each tuple of `a`: the magnitude (in double), or one
/// component; computed here, not by the mapper.
std::vector<double> derived(vtkDataArray* a, int component)
{
  std::vector<double> out;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    if (component != kMagnitude)
    {
      out.push_back(a->GetComponent(i, component));
      continue;
    }
    double sum = 0.0;
    for (int k = 0; k < a->GetNumberOfComponents(); ++k)
      sum += a->GetComponent(i, k) * a->GetComponent(i, k);
    out.push_back(std::sqrt(sum));
  }
  return out;
}

vfray::TransferFunction tfOver(const std::vector<double>& values)
{
  const auto mm = std::minmax_element(values.begin(), values.end());
  return vfray::rainbowTF(float(*mm.first), float(*mm.second), 0.8f, 3.0f);
}

/// The colour function asks for `component` (kMagnitude: the magnitude).
void setVectorMode(vtkVolumeProperty* p, int component)
{
  vtkColorTransferFunction* c = p->GetRGBTransferFunction(0);
  if (component == kMagnitude)
    c->SetVectorModeToMagnitude();
  else
  {
    c->SetVectorModeToComponent();
    c->SetVectorComponent(component);
  }
}

struct Rendered
{
  std::vector<float> image;
  Error vsReference;
};

/// Renders the point array "v" of `grid` with the vector mode asking for `component`,
/// and the reference renderer's image of the scalar derived here.
Rendered renderPoints(vtkUnstructuredGrid* grid, int component)
{
  vtkDataArray* v = grid->GetPointData()->GetArray("v");
  const std::vector<double> values = derived(v, component);
  const vfray::TransferFunction tf = tfOver(values);
  auto property = propertyOf(tf);
  setVectorMode(property, component);
  Stage st(grid, property, 64, 64);
  st.mapper->SetScalarModeToUsePointFieldData();
  st.mapper->SelectScalarArray("v");
  st.orbit(30, 20);
  EventLog errors(st.mapper);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  Rendered r;
  r.image = lastImage(st.mapper);

  vfray::Scene scene;
  scene.mesh = hostMesh(grid); // its geometry; the scalars are replaced
  for (std::size_t i = 0; i < values.size(); ++i)
    scene.mesh.scalars[i] = float(values[i]);
  scene.tf = tf;
  scene.camera = cameraOf(st.renderer, st.mapper->GetLastImageSize()[0], st.mapper->GetLastImageSize()[1]);
  r.vsReference = rgbError(toFloat(vfref::render(scene).rgba), r.image);
  std::printf("%s: RMSE(RGB) vs reference %.3g, max %.3g\n",
    component == kMagnitude ? "magnitude" : ("component " + std::to_string(component)).c_str(), r.vsReference.rmse,
    r.vsReference.max);
  return r;
}

} // namespace

TEST(MapperVectors, PointMagnitudeAgainstTheReference)
{
  auto grid = vectorGrid(6);
  const Rendered r = renderPoints(grid, kMagnitude);
  EXPECT_GT(maxAlpha(r.image), 0.2f);
  EXPECT_LE(r.vsReference.rmse, 2e-3);
}

TEST(MapperVectors, PointComponentAgainstTheReference)
{
  auto grid = vectorGrid(6);
  const Rendered one = renderPoints(grid, 1);
  const Rendered two = renderPoints(grid, 2);
  EXPECT_GT(maxAlpha(one.image), 0.2f);
  EXPECT_LE(one.vsReference.rmse, 2e-3);
  EXPECT_LE(two.vsReference.rmse, 2e-3);
  EXPECT_GT(rgbError(one.image, two.image).max, 1e-2) << "components 1 and 2 should draw differently";
}

TEST(MapperVectors, CellMagnitudeIsThatOfTheDerivedCellArray)
{
  // Hexahedra split into tets with a 3-component cell array: the image of its magnitude
  // (component 1) is, bit for bit, that of a one-component cell array holding the
  // magnitude (component 1) computed here.
  const int n = 4;
  vtkNew<vtkRTAnalyticSource> src;
  src->SetWholeExtent(0, n, 0, n, 0, n);
  src->Update();
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(vtkNew<vtkPoints>());
  for (vtkIdType i = 0; i < src->GetOutput()->GetNumberOfPoints(); ++i)
    grid->GetPoints()->InsertNextPoint(src->GetOutput()->GetPoint(i));
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < src->GetOutput()->GetNumberOfCells(); ++c)
  {
    src->GetOutput()->GetCellPoints(c, ids);
    grid->InsertNextCell(VTK_VOXEL, ids);
  }
  vtkNew<vtkDoubleArray> v;
  v->SetName("v");
  v->SetNumberOfComponents(3);
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const double t = double(c);
    v->InsertNextTuple3(std::sin(0.7 * t), 0.5 + std::cos(0.3 * t), 0.2 * double(c % 5));
  }
  grid->GetCellData()->AddArray(v);
  for (int component : { kMagnitude, 1 })
  {
    const std::vector<double> values = derived(v, component);
    vtkNew<vtkDoubleArray> d;
    d->SetName("d");
    for (double x : values)
      d->InsertNextValue(x);
    grid->GetCellData()->AddArray(d);
    auto property = propertyOf(tfOver(values));
    setVectorMode(property, component);
    auto render = [&](const char* array) {
      Stage st(grid, property, 48, 48);
      st.mapper->SetScalarModeToUseCellFieldData();
      st.mapper->SelectScalarArray(array);
      st.orbit(30, 20);
      EventLog errors(st.mapper);
      st.window->Render();
      EXPECT_DRAWN_BY(st.mapper);
      EXPECT_TRUE(errors.messages.empty()) << errors.all();
      return lastImage(st.mapper);
    };
    const std::vector<float> vector = render("v"), scalar = render("d");
    EXPECT_GT(maxAlpha(scalar), 0.2f);
    EXPECT_EQ(vector, scalar) << "component " << component;
  }
}

TEST(MapperVectors, ModeSwitchReplacesOnlyTheScalars)
{
  // Magnitude, then component 1, then magnitude again on one mapper: one layout build,
  // two scalar updates, and each image that of a fresh mapper.
  auto grid = vectorGrid(5);
  vtkDataArray* v = grid->GetPointData()->GetArray("v");
  auto property = propertyOf(tfOver(derived(v, kMagnitude)));
  auto fresh = [&](int component) {
    setVectorMode(property, component);
    Stage f(grid, property, 48, 48);
    f.mapper->SetScalarModeToUsePointFieldData();
    f.mapper->SelectScalarArray("v");
    f.orbit(30, 20);
    f.window->Render();
    EXPECT_DRAWN_BY(f.mapper);
    return lastImage(f.mapper);
  };
  const std::vector<float> freshMagnitude = fresh(kMagnitude), freshComponent = fresh(1);
  EXPECT_GT(rgbError(freshMagnitude, freshComponent).max, 1e-2) << "the modes should draw differently";

  setVectorMode(property, kMagnitude);
  Stage st(grid, property, 48, 48);
  st.mapper->SetScalarModeToUsePointFieldData();
  st.mapper->SelectScalarArray("v");
  st.orbit(30, 20);
  EventLog errors(st.mapper);
  EventLog warnings(st.mapper, vtkCommand::WarningEvent);
  st.window->Render();
  EXPECT_EQ(lastImage(st.mapper), freshMagnitude);
  setVectorMode(property, 1);
  st.window->Render();
  EXPECT_EQ(lastImage(st.mapper), freshComponent);
  EXPECT_EQ(st.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(st.mapper->GetNumberOfScalarUpdates(), 1);
  // A render without a change neither converts nor warns again.
  st.window->Render();
  EXPECT_EQ(st.mapper->GetNumberOfScalarUpdates(), 1);
  setVectorMode(property, kMagnitude);
  st.window->Render();
  EXPECT_EQ(lastImage(st.mapper), freshMagnitude);
  EXPECT_EQ(st.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(st.mapper->GetNumberOfScalarUpdates(), 2);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();

  // What is rendered, once per change.
  ASSERT_EQ(warnings.messages.size(), 3u) << warnings.all();
  EXPECT_NE(warnings.messages[0].find("rendering the magnitude of the 3-component point array 'v'"), std::string::npos)
    << warnings.all();
  EXPECT_NE(warnings.messages[1].find("rendering component 1 of the 3-component point array 'v'"), std::string::npos)
    << warnings.all();
  EXPECT_NE(warnings.messages[2].find("rendering the magnitude of the 3-component point array 'v'"), std::string::npos)
    << warnings.all();
  EXPECT_FALSE(warnings.contains("only component 0")) << warnings.all();
}

TEST(MapperVectors, DependentComponentsKeepComponentZero)
{
  // IndependentComponents off: component 0 with today's warning, whatever the mode.
  auto grid = vectorGrid(5);
  vtkDataArray* v = grid->GetPointData()->GetArray("v");
  const std::vector<double> values = derived(v, 0);
  auto property = propertyOf(tfOver(values));
  std::vector<float> expected;
  {
    vtkNew<vtkFloatArray> c0;
    c0->SetName("c0");
    for (double x : values)
      c0->InsertNextValue(float(x));
    grid->GetPointData()->AddArray(c0);
    Stage f(grid, property, 48, 48);
    f.mapper->SetScalarModeToUsePointFieldData();
    f.mapper->SelectScalarArray("c0");
    f.orbit(30, 20);
    f.window->Render();
    expected = lastImage(f.mapper);
  }
  setVectorMode(property, kMagnitude);
  property->IndependentComponentsOff();
  Stage st(grid, property, 48, 48);
  st.mapper->SetScalarModeToUsePointFieldData();
  st.mapper->SelectScalarArray("v");
  st.orbit(30, 20);
  EventLog warnings(st.mapper, vtkCommand::WarningEvent);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  EXPECT_TRUE(warnings.contains("dependent components (IndependentComponents off)")) << warnings.all();
  EXPECT_EQ(lastImage(st.mapper), expected);
}
