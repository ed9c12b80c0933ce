// main() of the mapper's GoogleTest programs. A global environment reads the backend
// under test (VFRAY_TEST_BACKEND, mapper_test_util.h) before any test: a value that is
// no backend's name fails the program; CUDA (or, built with VFRAY_TEST_NEEDS_CUDA, any
// value) where no CUDA device is usable skips every test (GTEST_SKIP in its SetUp).
//
// The exit status tells ctest (SKIP_RETURN_CODE 77) what happened, so that a skip never
// hides a failure: RUN_ALL_TESTS's status where anything failed; 77 where the
// environment skipped (then no test ran) or every test that ran skipped (Blunt Fin's
// tests without the data); 1 where the filter selected no test; else 0. A program in
// which some tests skip and the others pass exits 0; one in which any test fails exits 1.
// ctest's SKIP_REGULAR_EXPRESSION would not do: it marks a test skipped when any line
// matches, whatever the exit status, and GoogleTest 1.12 prints no "[  SKIPPED ]" for
// the tests a global skip stops (it counts them as passed; none of them ran).
#include "mapper_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <exception>
#include <string>

namespace
{

#ifdef VFRAY_TEST_NEEDS_CUDA
constexpr bool kNeedsCuda = true; // the program compares the CUDA backend with OpenMP
#else
constexpr bool kNeedsCuda = false;
#endif

// What the environment found, outside it: GoogleTest 1.18 (Debian testing) deletes its
// environments at the end of RUN_ALL_TESTS, before main reads this.
struct BackendOutcome
{
  bool Skipped = false;
  std::string Reason, Error;
};
BackendOutcome outcome;

class BackendEnvironment : public testing::Environment
{
public:
  void SetUp() override
  {
    vfray::Backend backend = vfray::Backend::Auto;
    try
    {
      backend = mapper_test::testBackend();
    }
    catch (const std::exception& e)
    {
      outcome.Error = e.what();
      FAIL() << outcome.Error;
    }
    std::string why;
    if ((kNeedsCuda || backend == vfray::Backend::CUDA) && !mapper_test::cudaHere(&why))
    {
      outcome.Reason =
        std::string(kNeedsCuda ? "this program needs the CUDA backend" : "VFRAY_TEST_BACKEND asks for CUDA") +
        ", which cannot draw here: " + why;
      outcome.Skipped = true;
      GTEST_SKIP() << outcome.Reason;
    }
  }
};

} // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  testing::AddGlobalTestEnvironment(new BackendEnvironment); // owned by GoogleTest
  const int status = RUN_ALL_TESTS();
  if (!outcome.Error.empty())
    std::printf("failed: %s\n", outcome.Error.c_str());
  if (status != 0 || GTEST_FLAG_GET(list_tests))
    return status;
  const testing::UnitTest& unit = *testing::UnitTest::GetInstance();
  if (outcome.Skipped)
  {
    // GoogleTest 1.12 counts the tests a global skip stopped as passed; none ran.
    std::printf("skipped: %d tests not run: %s\n", unit.test_to_run_count(), outcome.Reason.c_str());
    return 77;
  }
  if (unit.test_to_run_count() == 0)
  {
    std::printf("no test selected\n");
    return 1;
  }
  if (unit.skipped_test_count() == unit.test_to_run_count())
  {
    std::printf("skipped: every test that ran (%d) skipped\n", unit.skipped_test_count());
    return 77;
  }
  return 0;
}
