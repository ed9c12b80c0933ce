// Backend choice: which implementation runs a frame, what the user asked for versus
// what ran, and why a CUDA device cannot be used.
#pragma once

#include "vfray/enum_table.h"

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

/// Every backend choice, in the order of its value.
inline constexpr EnumTable<Backend, 3> kBackends{ {
  { Backend::Auto, "auto", "Auto", "Auto" },
  { Backend::CUDA, "cuda", "CUDA", "CUDA" },
  { Backend::OpenMP, "openmp", "OpenMP", "OpenMP" },
} };
static_assert(indexedByValue(kBackends), "kBackends lists the backends in the order of their values");

/// How the CUDA backend schedules stage 3.
enum class Schedule
{
  /// One thread per pixel that the mesh covers, pixels grouped in screen tiles.
  Pixel,
  /// The paper's: one block per visible face, its threads over the face's pixels, each
  /// with the computedFaces cache in local memory; a last pass composites each pixel.
  Face
};

/// Every schedule, in the order of its value.
inline constexpr EnumTable<Schedule, 2> kSchedules{ {
  { Schedule::Pixel, "pixel", "Pixel", "Pixel" },
  { Schedule::Face, "face", "Face", "Face" },
} };
static_assert(indexedByValue(kSchedules), "kSchedules lists the schedules in the order of their values");

/// The lower-case names ("auto", "cuda", "openmp"; "pixel", "face").
inline const char* backendName(Backend b)
{
  return enumEntry(kBackends, b).name;
}
inline const char* scheduleName(Schedule s)
{
  return enumEntry(kSchedules, s).name;
}
/// Any of a value's names (any case, spaces ignored); throws Error otherwise.
inline Backend parseBackend(const std::string& name)
{
  return parseEnum(kBackends, name, "backend");
}
inline Schedule parseSchedule(const std::string& name)
{
  return parseEnum(kSchedules, name, "schedule");
}

/// A failure of the CUDA device (none, driver too old, out of memory, a failed call):
/// callers may fall back to OpenMP.
class DeviceError : public Error
{
public:
  using Error::Error;
};

/// A device without the memory a frame needs, free on the device or left under
/// RenderOptions::deviceMemoryLimit. Found before the allocation is tried, so it is
/// cheap to find again: Renderer's Auto asks the device again every frame, and is back
/// on it once memory is free.
class DeviceMemoryError : public DeviceError
{
public:
  using DeviceError::DeviceError;
};

} // namespace vfray
