// vtkVFRayMapper out of host memory: a volume whose layout does not fit under the
// process's address-space limit (setrlimit, as `ulimit -v` sets it) gives an error
// event saying so and draws nothing; the other volume of the same renderer is drawn as
// before, the program goes on, and once memory is there again the volume draws. On the
// backend under test (VFRAY_TEST_BACKEND); the host's memory is the one exhausted.
#include "mapper_test_util.h"
#include "regression_scenes.h"

#include "vfray/generate.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

using namespace mapper_test;

namespace
{

/// The process's address space now, in bytes (/proc/self/statm's first field).
std::size_t addressSpace()
{
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * std::size_t(sysconf(_SC_PAGESIZE));
}

/// Lowers the soft address-space limit to `bytes` for its lifetime.
class AddressSpaceLimit
{
public:
  explicit AddressSpaceLimit(std::size_t bytes)
  {
    getrlimit(RLIMIT_AS, &Saved);
    rlimit lower = Saved;
    lower.rlim_cur = rlim_t(bytes);
    Ok = setrlimit(RLIMIT_AS, &lower) == 0;
  }
  ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &Saved); }
  AddressSpaceLimit(const AddressSpaceLimit&) = delete;
  AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;
  bool ok() const { return Ok; }

private:
  rlimit Saved{};
  bool Ok = false;
};

} // namespace

TEST(MapperMemory, AVolumeBeyondMemoryIsLeftOutAndTheRestDrawn)
{
  auto small = wavelet(4);
  double range[2];
  small->GetPointData()->GetScalars()->GetRange(range);
  const vfray::TransferFunction tf = vfray::rainbowTF(float(range[0]), float(range[1]), 0.8f, 3.0f);
  Stage st(small, propertyOf(tf), 64, 64);
  st.orbit(30.0, 20.0);
  st.window->Render();
  EXPECT_DRAWN_BY(st.mapper);
  const std::vector<float> alone = lastImage(st.mapper);
  ASSERT_GT(maxAlpha(alone), 0.2f);

  // 1.3 million transparent tets in view, around the wavelet: their conversion alone
  // takes more than the limit leaves, their layout twice as much again.
  auto bigGrid = gridOf(vfray::structuredTets(
    60, 60, 60, vfray::HexSplit::Six, [](const glm::dvec3& p) { return 20.0 * p - glm::dvec3(10.0); },
    [](const glm::dvec3& p) { return p.x; }));
  vtkNew<vtkVFRayMapper> bigMapper;
  bigMapper->SetInputData(bigGrid);
  bigMapper->AutoAdjustSampleDistancesOff();
  useTestBackend(bigMapper);
  vtkNew<vtkVolume> big;
  big->SetMapper(bigMapper);
  big->SetProperty(propertyOf(vfray::rainbowTF(0.0f, 1.0f, 0.0f, 1.0f)));
  st.renderer->AddVolume(big);
  EventLog bigErrors(bigMapper);
  EventLog smallErrors(st.mapper);
  {
    AddressSpaceLimit limit(addressSpace() + (std::size_t(48) << 20));
    ASSERT_TRUE(limit.ok()) << "setrlimit(RLIMIT_AS) failed";
    st.window->Render();
  }
  std::printf("under the limit: %s\n", bigErrors.all().c_str());
  EXPECT_TRUE(bigErrors.contains("out of host memory")) << bigErrors.all();
  EXPECT_EQ(bigMapper->GetLastImageSize()[0], 0) << "the volume out of memory drew an image";
  EXPECT_TRUE(smallErrors.messages.empty()) << smallErrors.all();
  EXPECT_DRAWN_BY(st.mapper);
  const Error same = rgbError(alone, lastImage(st.mapper));
  EXPECT_EQ(same.max, 0.0) << "the other volume's image changed";

  // Memory back: the volume draws.
  bigErrors.messages.clear();
  st.window->Render();
  EXPECT_DRAWN_BY(bigMapper);
  EXPECT_TRUE(bigErrors.messages.empty()) << bigErrors.all();
  EXPECT_EQ(bigMapper->GetNumberOfTets(), vtkIdType(60 * 60 * 60 * 6));
}
