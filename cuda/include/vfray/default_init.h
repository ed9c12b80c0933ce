// Vectors whose resize leaves trivially constructible elements unset, for the large
// arrays that a build fills in parallel: std::vector's resize zeroes every element
// first, in one thread, which costs as much as the parallel fill that overwrites it.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace vfray
{

/// std::allocator, but an element made without arguments is default-initialised (left
/// unset where trivial) instead of value-initialised (zeroed).
template <class T>
struct DefaultInitAllocator : std::allocator<T>
{
  template <class U>
  struct rebind
  {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept
  {
  }
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>)
  {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// A std::vector whose resize(n) leaves new trivially constructible elements unset.
template <class T>
using DefaultInitVector = std::vector<T, DefaultInitAllocator<T>>;

} // namespace vfray
