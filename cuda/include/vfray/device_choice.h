// Which CUDA device a process renders on (RenderOptions::cudaDevice). A request names a
// device, or kAutoDevice: then the process's local rank on its node, as the MPI launcher
// tells it, modulo the node's devices, so that the ranks of `mpiexec -n N pvbatch` (or
// pvserver) on a node of several GPUs each take their own.
#pragma once

#include <functional>

namespace vfray
{

/// A request for the device of this process's local rank (chooseDevice).
constexpr int kAutoDevice = -1;

/// This process's index among the ranks of its job on its node, from the first of the
/// launchers' variables that is set: OMPI_COMM_WORLD_LOCAL_RANK (Open MPI),
/// MV2_COMM_WORLD_LOCAL_RANK (MVAPICH2), MPI_LOCALRANKID (MPICH's and Intel MPI's Hydra),
/// SLURM_LOCALID (srun). -1 where none is set; a value that is not a non-negative
/// integer is skipped.
int launcherLocalRank();
/// The same, reading the variables through `lookup` (null where unset).
int launcherLocalRank(const std::function<const char*(const char*)>& lookup);

/// The device to render on: `requested` where it names one (>= 0; whether it exists is
/// the CUDA backend's to say); for kAutoDevice, localRank modulo `count`, or 0 where the
/// rank is unknown (-1) or no device is counted. Other negative requests are kAutoDevice.
int chooseDevice(int requested, int count, int localRank);

} // namespace vfray
