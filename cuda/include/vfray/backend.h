// Backend choice: which implementation runs a frame, what the user asked for versus
// what ran, and why a CUDA device cannot be used.
#pragma once

#include "vfray/error.h"

#include <string>

namespace vfray
{

/// Auto: CUDA where a usable device exists, else OpenMP.
enum class Backend
{
  Auto,
  CUDA,
  OpenMP
};

/// How the CUDA backend schedules stage 3.
enum class Schedule
{
  /// One thread per pixel that the mesh covers, pixels grouped in screen tiles.
  Pixel,
  /// The paper's: one block per visible face, its threads over the face's pixels, each
  /// with the computedFaces cache in local memory; a last pass composites each pixel.
  Face
};

const char* backendName(Backend b);
/// "auto", "cuda" or "openmp" (any case); throws Error otherwise.
Backend parseBackend(const std::string& name);
const char* scheduleName(Schedule s);
Schedule parseSchedule(const std::string& name);

/// A failure of the CUDA device (none, driver too old, out of memory, a failed call):
/// callers may fall back to OpenMP.
class DeviceError : public Error
{
public:
  using Error::Error;
};

/// Whether this build has the CUDA backend and a usable device `device` exists; if not,
/// `reason` says why. Never throws.
bool cudaUsable(int device, std::string* reason, std::string* name = nullptr);

} // namespace vfray
