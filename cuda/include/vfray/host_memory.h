// Host memory a request may take, checked before it is allocated: a request beyond it
// would throw std::bad_alloc part way (or, with the system's overcommit, have the
// process killed later), so the library refuses it up front with an Error that says
// how much it needs and what is there.
#pragma once

#include <cstddef>
#include <string>

namespace vfray
{

/// Bytes this process can still allocate: the smaller of its address-space limit
/// (RLIMIT_AS, as `ulimit -v` sets it) less what it maps now, and the memory the system
/// has available (MemAvailable and free swap). SIZE_MAX where neither is known.
std::size_t availableHostMemory();

/// Throws HostMemoryError("<what> (needs about N MB, M MB available): <advice>") where `bytes`
/// exceed availableHostMemory(); `what` says what is out of memory, for what.
void checkHostMemory(double bytes, const std::string& what, const std::string& advice);

} // namespace vfray
