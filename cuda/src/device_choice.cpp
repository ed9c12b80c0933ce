#include "vfray/device_choice.h"

#include <cerrno>
#include <climits>
#include <cstdlib>

namespace vfray
{

namespace
{
/// The launchers' local-rank variables, in the order they are read.
const char* const kLocalRankVariables[] = { "OMPI_COMM_WORLD_LOCAL_RANK", "MV2_COMM_WORLD_LOCAL_RANK",
  "MPI_LOCALRANKID", "SLURM_LOCALID" };

/// A non-negative int, or -1.
int parseRank(const char* s)
{
  if (!s || *s < '0' || *s > '9')
    return -1;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || *end != '\0' || v > INT_MAX)
    return -1;
  return int(v);
}
} // namespace

int launcherLocalRank()
{
  return launcherLocalRank([](const char* name) -> const char* { return std::getenv(name); });
}

int launcherLocalRank(const std::function<const char*(const char*)>& lookup)
{
  for (const char* name : kLocalRankVariables)
  {
    const int rank = parseRank(lookup(name));
    if (rank >= 0)
      return rank;
  }
  return -1;
}

int chooseDevice(int requested, int count, int localRank)
{
  if (requested >= 0)
    return requested;
  if (localRank < 0 || count <= 0)
    return 0;
  return localRank % count;
}

} // namespace vfray
