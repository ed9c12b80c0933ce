// Exceptions out of OpenMP parallel regions. One that leaves a region's body ends the
// program (std::terminate), which the library promises never to do (vfray/error.h): the
// work that may throw runs through ParallelErrors::run, which keeps the first exception,
// and the caller rethrows it once the region has ended. Wrap only work inside a loop
// iteration or a critical section: a thread that skipped a worksharing construct or a
// barrier would leave the others waiting.
#pragma once

#include <atomic>
#include <exception>
#include <mutex>

namespace vfray
{

class ParallelErrors
{
public:
  /// Runs f() unless an earlier iteration failed; keeps what it throws.
  template <class F>
  void run(F&& f) noexcept
  {
    if (Failed.load(std::memory_order_relaxed))
      return;
    try
    {
      f();
    }
    catch (...)
    {
      const std::lock_guard<std::mutex> lock(Mutex);
      if (!First)
        First = std::current_exception();
      Failed.store(true, std::memory_order_relaxed);
    }
  }

  /// After the region: the first exception kept, if any.
  void rethrow() const
  {
    if (First)
      std::rethrow_exception(First);
  }

private:
  std::atomic<bool> Failed{ false };
  std::mutex Mutex;
  std::exception_ptr First;
};

} // namespace vfray
