// Errors of the kernel library. Nothing in the library aborts: failures throw
// vfray::Error with a message that names the problem, and callers (the VTK layer,
// vfray-bench) report it.
#pragma once

#include <stdexcept>
#include <string>

namespace vfray
{

class Error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A request beyond the host memory there is (refused up front by checkHostMemory, or
/// std::bad_alloc on the way): not the input's fault, and worth trying again once
/// memory is free.
class HostMemoryError : public Error
{
public:
  using Error::Error;
};

} // namespace vfray
