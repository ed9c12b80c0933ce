// The device a process renders on (device_choice.h): a named device as it is; Auto from
// the MPI launcher's local rank modulo the devices, each launcher's variable read, in
// order, and values that are not ranks skipped.
#include "vfray/device_choice.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace
{
/// A lookup over `vars` (null where a name is not there).
auto lookupIn(const std::map<std::string, std::string>& vars)
{
  return [&vars](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}
} // namespace

TEST(DeviceChoice, NamedDeviceAsItIs)
{
  EXPECT_EQ(vfray::chooseDevice(0, 4, 3), 0);
  EXPECT_EQ(vfray::chooseDevice(2, 4, 3), 2);
  EXPECT_EQ(vfray::chooseDevice(7, 4, 3), 7) << "whether it exists is the backend's to say";
  EXPECT_EQ(vfray::chooseDevice(1, 0, -1), 1);
}

TEST(DeviceChoice, AutoIsTheLocalRankModuloTheDevices)
{
  for (int rank = 0; rank < 9; ++rank)
    EXPECT_EQ(vfray::chooseDevice(vfray::kAutoDevice, 4, rank), rank % 4) << rank;
  EXPECT_EQ(vfray::chooseDevice(vfray::kAutoDevice, 1, 5), 0);
  EXPECT_EQ(vfray::chooseDevice(vfray::kAutoDevice, 4, -1), 0) << "no launcher: device 0";
  EXPECT_EQ(vfray::chooseDevice(vfray::kAutoDevice, 0, 3), 0) << "no device counted";
  EXPECT_EQ(vfray::chooseDevice(-9, 4, 6), 2) << "any negative request is Auto";
}

TEST(DeviceChoice, EachLaunchersLocalRank)
{
  for (const char* name :
    { "OMPI_COMM_WORLD_LOCAL_RANK", "MV2_COMM_WORLD_LOCAL_RANK", "MPI_LOCALRANKID", "SLURM_LOCALID" })
  {
    const std::map<std::string, std::string> vars{ { name, "3" } };
    EXPECT_EQ(vfray::launcherLocalRank(lookupIn(vars)), 3) << name;
  }
  EXPECT_EQ(vfray::launcherLocalRank(lookupIn({})), -1);
  // Open MPI's own variable before Slurm's (mpirun inside an allocation sets both).
  const std::map<std::string, std::string> both{ { "OMPI_COMM_WORLD_LOCAL_RANK", "1" }, { "SLURM_LOCALID", "0" } };
  EXPECT_EQ(vfray::launcherLocalRank(lookupIn(both)), 1);
}

TEST(DeviceChoice, ValuesThatAreNotRanksAreSkipped)
{
  for (const char* bad : { "", "-1", "abc", "2x", " 2", "+2", "99999999999999999999", "2147483648" })
  {
    const std::map<std::string, std::string> vars{ { "OMPI_COMM_WORLD_LOCAL_RANK", bad }, { "SLURM_LOCALID", "5" } };
    EXPECT_EQ(vfray::launcherLocalRank(lookupIn(vars)), 5) << "'" << bad << "'";
  }
  const std::map<std::string, std::string> big{ { "MPI_LOCALRANKID", "2147483647" } };
  EXPECT_EQ(vfray::launcherLocalRank(lookupIn(big)), 2147483647);
  const std::map<std::string, std::string> zero{ { "MPI_LOCALRANKID", "0" } };
  EXPECT_EQ(vfray::launcherLocalRank(lookupIn(zero)), 0);
}
