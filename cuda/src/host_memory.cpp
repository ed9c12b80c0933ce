// Linux's view of the memory a process may still take: getrlimit and /proc.
#include "vfray/host_memory.h"
#include "vfray/error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#if defined(__linux__)
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace vfray
{

std::size_t availableHostMemory()
{
  std::size_t avail = std::numeric_limits<std::size_t>::max();
#if defined(__linux__)
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
  {
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0;
    if (statm >> pages)
    {
      const std::size_t mapped = pages * std::size_t(sysconf(_SC_PAGESIZE));
      avail = std::size_t(limit.rlim_cur) > mapped ? std::size_t(limit.rlim_cur) - mapped : 0;
    }
  }
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kb = 0, memAvailable = 0, swapFree = 0;
  bool found = false;
  while (meminfo >> key >> kb)
  {
    if (key == "MemAvailable:")
    {
      memAvailable = kb;
      found = true;
    }
    else if (key == "SwapFree:")
      swapFree = kb;
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  if (found)
    avail = std::min(avail, (memAvailable + swapFree) * std::size_t(1024));
#endif
  return avail;
}

void checkHostMemory(double bytes, const std::string& what, const std::string& advice)
{
  const std::size_t avail = availableHostMemory();
  if (!(bytes > double(avail)))
    return;
  std::ostringstream msg;
  msg << what << " (needs about " << std::llround(bytes / 1e6) << " MB, " << std::llround(double(avail) / 1e6)
      << " MB available): " << advice;
  throw HostMemoryError(msg.str());
}

} // namespace vfray
