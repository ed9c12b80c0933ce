// Another process on the device, for test_device_faults: it takes all but KEEP MiB of the
// free device memory, says so on stdout ("held N MiB"), and holds it until its stdin
// closes.
//   usage: device_memory_hog KEEP_MIB
#include <cuda_runtime.h>

#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <vector>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: device_memory_hog KEEP_MIB\n");
    return 2;
  }
  const std::size_t keep = std::size_t(std::strtoull(argv[1], nullptr, 10)) << 20;
  std::size_t freeBytes = 0, total = 0;
  if (cudaMemGetInfo(&freeBytes, &total) != cudaSuccess)
  {
    std::fprintf(stderr, "device_memory_hog: no usable device\n");
    return 1;
  }
  // In blocks, so that fragmentation leaves no more than one block's worth free.
  std::vector<void*> blocks;
  std::size_t held = 0;
  for (std::size_t block = std::size_t(1) << 30; block >= (std::size_t(1) << 20); block /= 2)
    while (cudaMemGetInfo(&freeBytes, &total) == cudaSuccess && freeBytes > keep + block)
    {
      void* p = nullptr;
      if (cudaMalloc(&p, block) != cudaSuccess)
      {
        cudaGetLastError();
        break;
      }
      blocks.push_back(p);
      held += block;
    }
  std::printf("held %zu MiB\n", held >> 20);
  std::fflush(stdout);
  char c;
  while (read(0, &c, 1) > 0)
  {
  }
  for (void* p : blocks)
    cudaFree(p);
  return 0;
}
