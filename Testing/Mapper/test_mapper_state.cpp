// vtkVFRayMapper's state across frames: the layout cache and its counters, progress
// events, the backend and integration-mode properties, the sample distance, PrintSelf.
// On the backend under test (VFRAY_TEST_BACKEND), except where a test says otherwise.
#include "vfray/backend.h"
#include "vfray/backend_cuda.h"
#include "vfray/device_choice.h"
#include "vfray/integration_mode.h"
#include "mapper_test_util.h"

#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPlane.h>

#include <gtest/gtest.h>

#include <limits>

#include <sstream>

using namespace mapper_test;

namespace
{

vfray::TransferFunction waveletTF()
{
  return vfray::rainbowTF(37.0f, 277.0f, 0.8f, 3.0f);
}

bool drew(const std::vector<float>& img)
{
  for (std::size_t p = 3; p < img.size(); p += 4)
    if (img[p] > 0.01f)
      return true;
  return false;
}

bool drew(vtkVFRayMapper* m)
{
  return drew(lastImage(m));
}

bool anyDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  return a.size() != b.size() || rgbError(a, b).max > 1e-4;
}

} // namespace

TEST(MapperCache, CameraTransferFunctionAndSampleDistanceReuseTheLayout)
{
  auto grid = wavelet(6);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 64, 64);
  s.orbit(30.0, 20.0);
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 0);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  ASSERT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
  const vtkTypeUInt64 bytes = s.mapper->GetBytesUploaded();
  EXPECT_GT(bytes, 0u);
  EXPECT_EQ(bytes, s.mapper->GetLayoutBytes());
  std::vector<float> last = lastImage(s.mapper);

  auto expectReused = [&](const char* what) {
    s.window->Render();
    EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1) << what;
    EXPECT_EQ(s.mapper->GetBytesUploaded(), bytes) << what;
    const std::vector<float> now = lastImage(s.mapper);
    EXPECT_TRUE(anyDifference(now, last)) << what << " did not change the image";
    last = now;
  };

  s.renderer->GetActiveCamera()->Azimuth(40.0);
  s.renderer->ResetCameraClippingRange();
  expectReused("camera azimuth");
  s.renderer->GetActiveCamera()->ParallelProjectionOn();
  expectReused("parallel projection");
  s.renderer->GetActiveCamera()->ParallelProjectionOff();
  property->GetScalarOpacity()->AddPoint(150.0, 0.05);
  expectReused("opacity function");
  property->GetRGBTransferFunction()->AddRGBPoint(200.0, 1.0, 1.0, 1.0);
  expectReused("colour function");
  property->SetScalarOpacityUnitDistance(1.0);
  expectReused("unit distance");
  s.mapper->SetImageSampleDistance(2.0f);
  expectReused("image sample distance");
  EXPECT_EQ(s.mapper->GetLastImageSize()[1], 32);

  // The data changing rebuilds it; choosing another array replaces only the scalars.
  grid->GetPointData()->GetScalars()->Modified();
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 2);
  EXPECT_EQ(s.mapper->GetBytesUploaded(), 2 * bytes);

  vtkNew<vtkFloatArray> other;
  other->SetName("other");
  other->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    other->SetValue(i, float(37 + i % 240));
  grid->GetPointData()->AddArray(other);
  s.window->Render();
  // Adding an array modifies the grid: a rebuild is the cache working, not a miss.
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 3);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 0);
  const vtkTypeUInt64 before = s.mapper->GetBytesUploaded();
  s.mapper->SetScalarModeToUsePointFieldData();
  s.mapper->SelectScalarArray("other");
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 3);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 1);
  EXPECT_EQ(s.mapper->GetBytesUploaded(), before + 4 * vtkTypeUInt64(grid->GetNumberOfPoints()));
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 3);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 1);
}

namespace
{
/// The wavelet with a second point array and two cell arrays, all present before the
/// first render (adding an array modifies the grid, which rebuilds).
vtkSmartPointer<vtkUnstructuredGrid> waveletWithArrays()
{
  auto grid = wavelet(5);
  vtkNew<vtkFloatArray> other;
  other->SetName("other");
  other->SetNumberOfTuples(grid->GetNumberOfPoints());
  vtkDataArray* rt = grid->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    other->SetValue(i, float(314.0 - rt->GetTuple1(i)));
  grid->GetPointData()->AddArray(other);
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkFloatArray> c;
    c->SetName(k ? "cellB" : "cellA");
    c->SetNumberOfTuples(grid->GetNumberOfCells());
    for (vtkIdType t = 0; t < grid->GetNumberOfCells(); ++t)
      c->SetValue(t, float(k ? 60 + (t * 37) % 200 : 80 + (t % 9) * 20));
    grid->GetCellData()->AddArray(c);
  }
  return grid;
}

/// The image of a mapper of its own on `array` (point or cell field data).
std::vector<float> freshImage(vtkUnstructuredGrid* grid, vtkVolumeProperty* property, bool cells, const char* array)
{
  Stage fresh(grid, property, 48, 48);
  if (cells)
    fresh.mapper->SetScalarModeToUseCellFieldData();
  else
    fresh.mapper->SetScalarModeToUsePointFieldData();
  fresh.mapper->SelectScalarArray(array);
  fresh.orbit(30.0, 20.0);
  fresh.window->Render();
  EXPECT_DRAWN_BY(fresh.mapper);
  EXPECT_EQ(fresh.mapper->GetNumberOfLayoutBuilds(), 1);
  return lastImage(fresh.mapper);
}
} // namespace

// Camera and transfer-function changes neither rebuild the layout nor touch its
// scalars; on OpenMP nothing is uploaded to a device. Pinned to OpenMP whatever the
// backend under test: the device bytes are 0 there by definition, and on CUDA a
// transfer-function change does upload its table (the device's uploads are checked
// byte for byte by the kernel library's CudaUploads.* tests; the rebuild and scalar
// counters on the backend under test by MapperCache.*).
TEST(MapperScalars, CameraAndTransferFunctionLeaveTheScalars)
{
  auto grid = waveletWithArrays();
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 48, 48);
  s.mapper->SetBackendToOpenMP();
  s.orbit(30.0, 20.0);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  s.renderer->GetActiveCamera()->Azimuth(20.0);
  s.window->Render();
  property->GetScalarOpacity()->AddPoint(150.0, 0.05);
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 0);
  EXPECT_EQ(s.mapper->GetLastFrameUploadedBytes(), 0u);
  EXPECT_EQ(s.mapper->GetDeviceBytesUploaded(), 0u) << "OpenMP reads the host layout in place";
  EXPECT_EQ(s.mapper->GetBytesUploaded(), s.mapper->GetLayoutBytes());
}

// Another point array, then another cell array: the scalars are replaced without a
// rebuild and the image is, bit for bit, that of a mapper of its own on that array.
// Between point and cell scalars the layout is rebuilt.
TEST(MapperScalars, ArraySwitchUpdatesTheScalars)
{
  auto grid = waveletWithArrays();
  auto property = propertyOf(waveletTF());
  const std::vector<float> onOther = freshImage(grid, property, false, "other");
  const std::vector<float> onRT = freshImage(grid, property, false, "RTData");
  const std::vector<float> onA = freshImage(grid, property, true, "cellA");
  const std::vector<float> onB = freshImage(grid, property, true, "cellB");
  ASSERT_TRUE(anyDifference(onOther, onRT));
  ASSERT_TRUE(anyDifference(onA, onB));

  Stage s(grid, property, 48, 48);
  s.mapper->SetScalarModeToUsePointFieldData();
  s.mapper->SelectScalarArray("RTData");
  s.orbit(30.0, 20.0);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_EQ(lastImage(s.mapper), onRT);
  s.mapper->SelectScalarArray("other");
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 1);
  EXPECT_EQ(lastImage(s.mapper), onOther);
  s.mapper->SelectScalarArray("RTData");
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 2);
  EXPECT_EQ(lastImage(s.mapper), onRT);

  // Point to cell: another layout.
  s.mapper->SetScalarModeToUseCellFieldData();
  s.mapper->SelectScalarArray("cellA");
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 2);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 2);
  EXPECT_EQ(lastImage(s.mapper), onA);
  s.mapper->SelectScalarArray("cellB");
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 2);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 3);
  EXPECT_EQ(lastImage(s.mapper), onB);
  // And back to points: rebuilt again.
  s.mapper->SetScalarModeToUsePointFieldData();
  s.mapper->SelectScalarArray("other");
  s.window->Render();
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 3);
  EXPECT_EQ(lastImage(s.mapper), onOther);
}

// A bad array (a NaN) is reported and not drawn with the scalars the layout had; a good
// one afterwards draws again, still without a rebuild.
TEST(MapperScalars, BadArrayIsReportedAndRecovered)
{
  auto grid = waveletWithArrays();
  vtkNew<vtkFloatArray> bad;
  bad->SetName("bad");
  bad->SetNumberOfTuples(grid->GetNumberOfPoints());
  bad->Fill(100.0f);
  bad->SetValue(3, std::nanf(""));
  grid->GetPointData()->AddArray(bad);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 48, 48);
  s.mapper->SetScalarModeToUsePointFieldData();
  s.mapper->SelectScalarArray("other");
  s.orbit(30.0, 20.0);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(drew(s.mapper));
  EventLog errors(s.mapper);
  s.mapper->SelectScalarArray("bad");
  s.window->Render();
  EXPECT_FALSE(drew(s.mapper));
  EXPECT_TRUE(errors.contains("the scalar 'bad' of point 3 is NaN or infinite")) << errors.all();
  s.mapper->SelectScalarArray("RTData");
  s.window->Render();
  EXPECT_TRUE(drew(s.mapper));
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(s.mapper->GetNumberOfScalarUpdates(), 1);
}

TEST(MapperCache, LayoutBuildReportsProgress)
{
  auto grid = wavelet(6);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 32, 32);
  std::vector<double> progress;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&progress);
  cb->SetCallback([](vtkObject* o, unsigned long, void* client, void*) {
    static_cast<std::vector<double>*>(client)->push_back(static_cast<vtkAlgorithm*>(o)->GetProgress());
  });
  s.mapper->AddObserver(vtkCommand::ProgressEvent, cb);
  s.orbit(0.0, 0.0);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  std::ostringstream seq;
  for (double p : progress)
    seq << p << " ";
  // The pipeline's own passes over the mapper report 0 and 1; the layout build reports
  // the values between, rising, in one run from 0 to 1.
  auto between = [&] {
    std::size_t n = 0;
    for (double p : progress)
      n += p > 0.0 && p < 1.0;
    return n;
  };
  ASSERT_GE(between(), 3u) << seq.str();
  std::size_t first = 0;
  while (!(progress[first] > 0.0 && progress[first] < 1.0))
    ++first;
  ASSERT_GE(first, 1u);
  EXPECT_EQ(progress[first - 1], 0.0) << seq.str();
  std::size_t k = first;
  for (; k < progress.size() && progress[k] < 1.0; ++k)
    EXPECT_GT(progress[k], progress[k - 1]) << seq.str();
  ASSERT_LT(k, progress.size()) << seq.str();
  EXPECT_EQ(progress[k], 1.0) << seq.str();
  // A frame that reuses the layout reports no build progress.
  progress.clear();
  s.window->Render();
  EXPECT_EQ(between(), 0u);
}

// Where no CUDA device is usable, asking for CUDA is an error that says why, and
// nothing is drawn; Auto falls back to OpenMP. It sets each backend itself.
TEST(MapperBackend, CUDAWithoutADeviceIsAnErrorAndDrawsNothing)
{
  std::string why;
  if (cudaHere(&why))
    GTEST_SKIP() << "a CUDA device is usable here (MapperBackend.CUDAWithADeviceDrawsAndAutoTakesIt tests it)";
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 32, 32);
  s.orbit(0.0, 0.0);
  EXPECT_EQ(s.mapper->GetActiveBackend(), -1);
  EventLog errors(s.mapper);
  s.mapper->SetBackendToCUDA();
  s.window->Render();
  EXPECT_TRUE(errors.contains("CUDA backend: " + why)) << errors.all();
  EXPECT_EQ(s.mapper->GetActiveBackend(), -1);
  EXPECT_EQ(rgbError(grab(s.window), std::vector<float>(4 * 32 * 32, 0.0f)).max, 0.0);

  errors.messages.clear();
  s.mapper->SetBackendToOpenMP();
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(s.mapper->GetActiveBackend(), vtkVFRayMapper::OpenMP);
  EXPECT_GT(rgbError(grab(s.window), std::vector<float>(4 * 32 * 32, 0.0f)).max, 0.1);
  s.mapper->SetBackendToAuto();
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_EQ(s.mapper->GetActiveBackend(), vtkVFRayMapper::OpenMP);
  EXPECT_STREQ(vtkVFRayMapper::GetBackendAsString(s.mapper->GetActiveBackend()), "OpenMP");
}

// Its counterpart: where a CUDA device is usable, asking for CUDA draws on it without
// an error, and Auto takes it. It sets each backend itself.
TEST(MapperBackend, CUDAWithADeviceDrawsAndAutoTakesIt)
{
  std::string why;
  if (!cudaHere(&why))
    GTEST_SKIP() << "no CUDA device is usable here (" << why
                 << "; MapperBackend.CUDAWithoutADeviceIsAnErrorAndDrawsNothing tests that)";
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 32, 32);
  s.orbit(0.0, 0.0);
  EventLog errors(s.mapper);
  const std::vector<float> black(4 * 32 * 32, 0.0f);
  s.mapper->SetBackendToCUDA();
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(s.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  EXPECT_TRUE(drew(s.mapper));
  EXPECT_GT(rgbError(grab(s.window), black).max, 0.1);
  EXPECT_GT(s.mapper->GetDeviceBytesUploaded(), 0u) << "the CUDA backend moved no bytes to the device";

  s.mapper->SetBackendToAuto();
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(s.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
  EXPECT_STREQ(vtkVFRayMapper::GetBackendAsString(s.mapper->GetActiveBackend()), "CUDA");
  EXPECT_GT(rgbError(grab(s.window), black).max, 0.1);
}

// DeviceIndex: Auto (-1) by default, clamped below; a device that exists draws there
// and is reported, one that does not is an error naming the devices found under CUDA
// and OpenMP's image with a warning under Auto. It sets each backend itself.
TEST(MapperBackend, DeviceIndexPicksTheDeviceOrSaysWhyNot)
{
  vtkNew<vtkVFRayMapper> m;
  EXPECT_EQ(m->GetDeviceIndex(), -1);
  m->SetDeviceIndex(-5);
  EXPECT_EQ(m->GetDeviceIndex(), -1);
  EXPECT_EQ(m->GetActiveDevice(), -1);

  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 32, 32);
  s.orbit(0.0, 0.0);
  EventLog errors(s.mapper);
  EventLog warnings(s.mapper, vtkCommand::WarningEvent);
  const std::vector<float> black(4 * 32 * 32, 0.0f);
  s.mapper->SetBackendToOpenMP();
  s.window->Render();
  const std::vector<float> openmp = lastImage(s.mapper);
  EXPECT_EQ(s.mapper->GetActiveDevice(), -1) << "OpenMP draws on no device";

  const int count = vfray::cudaDeviceCount();
  std::printf("CUDA devices here: %d\n", count);
  if (cudaHere())
  {
    s.mapper->SetBackendToCUDA();
    s.mapper->SetDeviceIndex(0);
    s.window->Render();
    EXPECT_EQ(s.mapper->GetActiveBackend(), vtkVFRayMapper::CUDA);
    EXPECT_EQ(s.mapper->GetActiveDevice(), 0);
    EXPECT_TRUE(errors.messages.empty()) << errors.all();
    s.mapper->SetDeviceIndex(-1);
    s.window->Render();
    EXPECT_EQ(s.mapper->GetActiveDevice(), vfray::chooseDevice(-1, count, vfray::launcherLocalRank()));
  }
  // A device past the last (or any, without one).
  s.mapper->SetBackendToCUDA();
  s.mapper->SetDeviceIndex(count);
  s.window->Render();
  EXPECT_EQ(s.mapper->GetActiveBackend(), -1);
  EXPECT_EQ(s.mapper->GetActiveDevice(), -1);
  EXPECT_EQ(rgbError(grab(s.window), black).max, 0.0) << "nothing is drawn";
  const std::string expected = cudaHere()
    ? "CUDA device " + std::to_string(count) + " does not exist (" + std::to_string(count) + " found)"
    : "CUDA backend: ";
  EXPECT_TRUE(errors.contains(expected)) << errors.all();
  std::printf("CUDA, DeviceIndex %d: %s", count, errors.all().c_str());

  s.mapper->SetBackendToAuto();
  s.window->Render();
  EXPECT_EQ(s.mapper->GetActiveBackend(), vtkVFRayMapper::OpenMP);
  EXPECT_EQ(s.mapper->GetActiveDevice(), -1);
  EXPECT_EQ(lastImage(s.mapper), openmp);
  EXPECT_TRUE(warnings.contains("DeviceIndex " + std::to_string(count) + " cannot be used")) << warnings.all();
  const std::size_t warned = warnings.messages.size();
  s.window->Render();
  EXPECT_EQ(warnings.messages.size(), warned) << "the warning is given once";
}

// The integration mode changes the image, not the layout; back to Exact gives the
// first image again.
TEST(MapperIntegration, ModeChangesTheImageNotTheLayout)
{
  auto grid = wavelet(6);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 48, 48);
  s.orbit(30.0, 20.0);
  EXPECT_EQ(s.mapper->GetIntegrationMode(), vtkVFRayMapper::IntegrationExact);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  const std::vector<float> exact = lastImage(s.mapper);
  ASSERT_TRUE(drew(exact));
  s.mapper->SetIntegrationModeToAveraged();
  s.window->Render();
  const std::vector<float> averaged = lastImage(s.mapper);
  EXPECT_GT(rgbError(averaged, exact).max, 1e-4) << "Averaged should differ visibly";
  s.mapper->SetIntegrationModeToPsiTable();
  s.window->Render();
  const std::vector<float> table = lastImage(s.mapper);
  EXPECT_NE(table, exact);
  EXPECT_LT(rgbError(table, exact).max, 1e-3) << "PsiTable is close to Exact on a smooth scene";
  s.mapper->SetIntegrationModeToExact();
  s.window->Render();
  EXPECT_EQ(lastImage(s.mapper), exact);
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
  EXPECT_EQ(s.mapper->GetBytesUploaded(), s.mapper->GetLayoutBytes());

  EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(vtkVFRayMapper::IntegrationExact), "Exact");
  EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(vtkVFRayMapper::IntegrationAveraged), "Averaged");
  EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(vtkVFRayMapper::IntegrationPsiTable), "PsiTable");
  EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(9), "none");
  s.mapper->SetIntegrationMode(9);
  EXPECT_EQ(s.mapper->GetIntegrationMode(), vtkVFRayMapper::IntegrationPsiTable);
  s.mapper->SetIntegrationMode(-3);
  EXPECT_EQ(s.mapper->GetIntegrationMode(), vtkVFRayMapper::IntegrationExact);
}

// The int properties are the rows of the kernel library's tables: every row can be set,
// names itself with its VTK name, and the clamp bounds are the first and last rows.
TEST(MapperEnums, PropertiesAreTheRowsOfTheTables)
{
  vtkNew<vtkVFRayMapper> m;
  ASSERT_EQ(vtkVFRayMapper::GetNumberOfBackends(), int(vfray::kBackends.size()));
  EXPECT_EQ(m->GetBackendMinValue(), 0);
  EXPECT_EQ(m->GetBackendMaxValue(), int(vfray::kBackends.size()) - 1);
  for (const auto& row : vfray::kBackends)
  {
    const int i = int(row.value);
    EXPECT_STREQ(vtkVFRayMapper::GetBackendAsString(i), row.vtkName);
    m->SetBackend(i);
    EXPECT_EQ(m->GetBackend(), i);
  }
  EXPECT_STREQ(vtkVFRayMapper::GetBackendAsString(-1), "none");
  EXPECT_STREQ(vtkVFRayMapper::GetBackendAsString(int(vfray::kBackends.size())), "none");

  ASSERT_EQ(vtkVFRayMapper::GetNumberOfIntegrationModes(), int(vfray::kIntegrationModes.size()));
  EXPECT_EQ(m->GetIntegrationModeMinValue(), 0);
  EXPECT_EQ(m->GetIntegrationModeMaxValue(), int(vfray::kIntegrationModes.size()) - 1);
  for (const auto& row : vfray::kIntegrationModes)
  {
    const int i = int(row.value);
    EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(i), row.vtkName);
    m->SetIntegrationMode(i);
    EXPECT_EQ(m->GetIntegrationMode(), i);
  }
  EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(-1), "none");
  EXPECT_STREQ(vtkVFRayMapper::GetIntegrationModeAsString(int(vfray::kIntegrationModes.size())), "none");
}

TEST(MapperSampleDistance, AutoAdjustFollowsTheAllocatedTime)
{
  auto grid = wavelet(6);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 128, 128);
  s.orbit(0.0, 0.0);
  s.mapper->AutoAdjustSampleDistancesOn();
  s.mapper->SetMaximumImageSampleDistance(4.0f);
  // 10000 frames per second: far less time than a frame takes, so the distance grows
  // to the maximum.
  s.window->SetDesiredUpdateRate(10000.0);
  for (int k = 0; k < 6; ++k)
    s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_FLOAT_EQ(s.mapper->GetImageSampleDistance(), 4.0f);
  EXPECT_EQ(s.mapper->GetLastImageSize()[1], 32);
  // Plenty of time: back to the minimum.
  s.window->SetDesiredUpdateRate(0.0001);
  for (int k = 0; k < 3; ++k)
    s.window->Render();
  EXPECT_FLOAT_EQ(s.mapper->GetImageSampleDistance(), 1.0f);
  EXPECT_EQ(s.mapper->GetLastImageSize()[1], 128);
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
}

TEST(MapperPrint, PrintSelfPrintsEveryMember)
{
  vtkNew<vtkVFRayMapper> m;
  std::ostringstream os;
  m->Print(os);
  for (const char* name : { "Backend: Auto", "ActiveBackend: none", "IntegrationMode: Exact", "ImageSampleDistance: 1",
         "MinimumImageSampleDistance: 1", "MaximumImageSampleDistance: 10", "AutoAdjustSampleDistances: On",
         "IntermixIntersectingGeometry: On", "EarlyTerminationThreshold: 0.999", "NumberOfThreads: 0",
         "NumberOfLayoutBuilds: 0", "NumberOfScalarUpdates: 0", "BytesUploaded: 0", "DeviceBytesUploaded: 0",
         "LastFrameUploadedBytes: 0", "LayoutBytes: 0", "BytesPerTet: 0", "NumberOfTets: 0", "NumberOfBoundaryFaces: 0",
         "NumberOfZeroVolumeTets: 0", "NumberOfReorientedTets: 0", "NumberOfFoldedFaces: 0", "LastRenderTimeMs: 0",
         "LastRayCastTimeMs: 0", "LastLayoutBuildTimeMs: 0", "LastImageSize: 0 x 0", "LastZBufferRead: Off",
         "DeviceIndex: -1 (Auto)", "ActiveDevice: -1" })
    EXPECT_NE(os.str().find(name), std::string::npos) << name;
  m->SetEarlyTerminationThreshold(2.0f);
  EXPECT_EQ(m->GetEarlyTerminationThreshold(), 1.0f);
  m->SetBackend(7);
  EXPECT_EQ(m->GetBackend(), vtkVFRayMapper::OpenMP);
}

TEST(MapperProperty, UnsupportedFeaturesWarnOnce)
{
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  property->ShadeOn();
  vtkNew<vtkPiecewiseFunction> gradient;
  gradient->AddPoint(0.0, 0.0);
  gradient->AddPoint(10.0, 1.0);
  property->SetGradientOpacity(gradient);
  Stage s(grid, property, 32, 32);
  s.orbit(0, 0);
  EventLog warnings(s.mapper, vtkCommand::WarningEvent);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  EXPECT_TRUE(warnings.contains("shading")) << warnings.all();
  EXPECT_TRUE(warnings.contains("gradient opacity")) << warnings.all();
  EXPECT_EQ(warnings.messages.size(), 2u) << warnings.all();
  EXPECT_TRUE(drew(s.mapper));
  warnings.messages.clear();
  s.window->Render();
  EXPECT_TRUE(warnings.messages.empty()) << warnings.all();
}

TEST(MapperProperty, NaNSettingsAreRefused)
{
  // NaN passes a clamp (every comparison is false): once it gave a 2 x 1 image and no
  // message. Each float setting refuses it with an error and keeps its value.
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 32, 32);
  s.orbit(0, 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EventLog errors(s.mapper);
  s.mapper->SetImageSampleDistance(nan);
  s.mapper->SetMinimumImageSampleDistance(nan);
  s.mapper->SetMaximumImageSampleDistance(nan);
  s.mapper->SetEarlyTerminationThreshold(nan);
  EXPECT_EQ(errors.messages.size(), 4u) << errors.all();
  for (const char* name :
    { "ImageSampleDistance", "MinimumImageSampleDistance", "MaximumImageSampleDistance", "EarlyTerminationThreshold" })
    EXPECT_TRUE(errors.contains(std::string(name) + " set to NaN")) << errors.all();
  EXPECT_EQ(s.mapper->GetImageSampleDistance(), 1.0f);
  EXPECT_EQ(s.mapper->GetEarlyTerminationThreshold(), 0.999f);
  s.mapper->SetImageSampleDistance(1000.0f); // clamped, as before
  EXPECT_EQ(s.mapper->GetImageSampleDistance(), 100.0f);
  s.mapper->SetImageSampleDistance(1.0f);
  errors.messages.clear();
  s.window->Render();
  EXPECT_TRUE(errors.messages.empty()) << errors.all();
  EXPECT_EQ(s.mapper->GetLastImageSize()[0], 32);
  EXPECT_TRUE(drew(s.mapper));
}

TEST(MapperProperty, GrayAndSampledFunctionsMatchTheirLinearEquivalents)
{
  // A gray ramp equals the RGB ramp of the same values; a function with a midpoint
  // other than 0.5 is sampled (with a warning) and matches its own dense linear copy.
  auto grid = wavelet(4);
  auto render = [&](vtkVolumeProperty* p) {
    Stage s(grid, p, 32, 32);
    s.orbit(30, 20);
    EventLog warnings(s.mapper, vtkCommand::WarningEvent);
    s.window->Render();
    EXPECT_DRAWN_BY(s.mapper);
    return std::make_pair(lastImage(s.mapper), warnings.all());
  };
  auto rgb = propertyOf(waveletTF());
  rgb->GetRGBTransferFunction()->RemoveAllPoints();
  rgb->GetRGBTransferFunction()->AddRGBPoint(37.0, 0.1, 0.1, 0.1);
  rgb->GetRGBTransferFunction()->AddRGBPoint(277.0, 0.9, 0.9, 0.9);
  auto gray = propertyOf(waveletTF());
  vtkNew<vtkPiecewiseFunction> g;
  g->AddPoint(37.0, 0.1);
  g->AddPoint(277.0, 0.9);
  gray->SetColor(g);
  const auto a = render(rgb), b = render(gray);
  EXPECT_LT(rgbError(a.first, b.first).max, 1e-6);
  EXPECT_TRUE(drew(a.first));

  auto curved = propertyOf(waveletTF());
  curved->GetScalarOpacity()->RemoveAllPoints();
  curved->GetScalarOpacity()->AddPoint(37.0, 0.0, 0.2, 0.0);
  curved->GetScalarOpacity()->AddPoint(277.0, 0.8);
  auto dense = propertyOf(waveletTF());
  dense->GetScalarOpacity()->RemoveAllPoints();
  for (int k = 0; k <= 1024; ++k)
  {
    const double x = 37.0 + 240.0 * k / 1024;
    dense->GetScalarOpacity()->AddPoint(x, curved->GetScalarOpacity()->GetValue(x));
  }
  const auto c = render(curved), d = render(dense), linear = render(propertyOf(waveletTF()));
  EXPECT_NE(c.second.find("sampled"), std::string::npos) << c.second;
  EXPECT_LT(rgbError(c.first, d.first).max, 1e-5);
  EXPECT_GT(rgbError(c.first, linear.first).max, 1e-2); // the midpoint matters
}

TEST(MapperProperty, ClippingPlanesWarnOnce)
{
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  Stage s(grid, property, 32, 32);
  vtkNew<vtkPlane> plane;
  s.mapper->AddClippingPlane(plane);
  s.orbit(0, 0);
  EventLog warnings(s.mapper, vtkCommand::WarningEvent);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  s.window->Render();
  EXPECT_EQ(warnings.messages.size(), 1u) << warnings.all();
  EXPECT_TRUE(warnings.contains("clipping planes")) << warnings.all();
}

TEST(MapperProperty, ComponentZeroOfManyWithAWarning)
{
  // Three components, the first the wavelet's scalar, and VTK's default vector mode
  // (COMPONENT, component 0): the image of the one-component grid, and one warning that
  // says so.
  auto grid = wavelet(4);
  auto property = propertyOf(waveletTF());
  Stage one(grid, property, 32, 32);
  one.orbit(30, 20);
  one.window->Render();
  EXPECT_DRAWN_BY(one.mapper);
  const std::vector<float> expected = lastImage(one.mapper);

  auto three = vtkSmartPointer<vtkUnstructuredGrid>::New();
  three->ShallowCopy(grid);
  vtkDataArray* s = grid->GetPointData()->GetScalars();
  vtkNew<vtkFloatArray> v;
  v->SetName("v");
  v->SetNumberOfComponents(3);
  v->SetNumberOfTuples(s->GetNumberOfTuples());
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    v->SetTypedComponent(i, 0, float(s->GetComponent(i, 0)));
    v->SetTypedComponent(i, 1, 0.0f);
    v->SetTypedComponent(i, 2, 1000.0f);
  }
  three->GetPointData()->SetScalars(v);
  Stage st(three, property, 32, 32);
  st.renderer->SetActiveCamera(one.renderer->GetActiveCamera());
  EventLog warnings(st.mapper, vtkCommand::WarningEvent);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  EXPECT_EQ(warnings.messages.size(), 1u) << warnings.all();
  EXPECT_TRUE(warnings.contains("rendering component 0 of the 3-component point array 'v'")) << warnings.all();
  EXPECT_LT(rgbError(expected, lastImage(st.mapper)).max, 1e-6);
}

TEST(MapperOptions, EarlyTerminationThresholdStopsRays)
{
  // Opaque enough that rays pass 0.5: with the threshold at 0.5 they stop in the cell
  // where they pass it, well short of the full opacity.
  auto grid = wavelet(6);
  auto property = propertyOf(vfray::rainbowTF(37.0f, 277.0f, 1.0f, 0.5f));
  Stage s(grid, property, 48, 48);
  s.orbit(30, 20);
  auto maxAlpha = [&] { return mapper_test::maxAlpha(lastImage(s.mapper)); };
  s.mapper->SetEarlyTerminationThreshold(1.0f);
  s.window->Render();
  EXPECT_DRAWN_BY(s.mapper);
  const float full = maxAlpha();
  s.mapper->SetEarlyTerminationThreshold(0.5f);
  s.window->Render();
  const float stopped = maxAlpha();
  EXPECT_GT(full, 0.9f);
  EXPECT_GE(stopped, 0.5f);
  EXPECT_LT(stopped, full - 0.05f);
  EXPECT_EQ(s.mapper->GetNumberOfLayoutBuilds(), 1);
}
