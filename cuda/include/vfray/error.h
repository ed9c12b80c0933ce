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

} // namespace vfray
