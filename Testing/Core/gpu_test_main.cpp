// main() of the image tests: on the CUDA backend without a usable device, a test
// reports why and exits with ctest's skip code, so it neither fails nor passes.
#include "render_test_util.h"

#include "vfray/backend_cuda.h"

#include <cstdio>
#include <cstring>

int main(int argc, char** argv)
{
  bool listing = false;
  for (int i = 1; i < argc; ++i)
    listing = listing || std::strcmp(argv[i], "--gtest_list_tests") == 0;
  testing::InitGoogleTest(&argc, argv);
  std::string why;
  if (!listing && vfray_test::testBackend() == vfray::Backend::CUDA && !vfray::cudaUsable(0, &why))
  {
    std::printf("skipped: CUDA backend: %s\n", why.c_str());
    return 77;
  }
  return RUN_ALL_TESTS();
}
