// CUDA error checks and move-only owners of device memory, pinned host memory and
// streams, for the CUDA backend's sources only.
#pragma once

#include "vfray/backend.h"
#include "vfray/residency.h"

#include <cuda_runtime.h>

#include <cstddef>
#include <string>
#include <utility>

/// Checks a CUDA call; throws vfray::DeviceError with the expression, file and line.
#define VFRAY_CUDA_CHECK(expr) ::vfray::cudaCheck((expr), #expr, __FILE__, __LINE__)
/// Checks the launch just made (configuration errors; faults show at the next check).
#define VFRAY_CUDA_CHECK_LAUNCH() ::vfray::cudaCheck(cudaGetLastError(), "kernel launch", __FILE__, __LINE__)

namespace vfray
{

inline void cudaCheck(cudaError_t e, const char* expr, const char* file, int line)
{
  if (e == cudaSuccess)
    return;
  cudaGetLastError(); // clears the error unless it is sticky
  throw DeviceError(
    std::string("CUDA error: ") + expr + ": " + cudaGetErrorString(e) + " (" + file + ":" + std::to_string(line) + ")");
}

inline std::string mebibytes(std::size_t bytes)
{
  return std::to_string((bytes + (1u << 19)) >> 20) + " MiB";
}

/// The device memory a renderer may hold: what the device has, or a user's cap.
struct MemoryBudget
{
  std::size_t limit = 0; ///< 0: no cap beyond the device's own
  std::size_t held = 0;
  std::size_t allocations = 0; ///< cudaMalloc calls so far
};

template <class T>
class DeviceBuffer
{
public:
  DeviceBuffer() = default;
  ~DeviceBuffer() { release(); }
  DeviceBuffer(DeviceBuffer&& o) noexcept
    : Ptr(std::exchange(o.Ptr, nullptr))
    , Capacity(std::exchange(o.Capacity, 0))
    , Budget(std::exchange(o.Budget, nullptr))
  {
  }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept
  {
    if (this != &o)
    {
      release();
      Ptr = std::exchange(o.Ptr, nullptr);
      Capacity = std::exchange(o.Capacity, 0);
      Budget = std::exchange(o.Budget, nullptr);
    }
    return *this;
  }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;

  /// Room for at least n elements; the contents are not kept when it grows. With
  /// `slack`, grows by a quarter more than asked, so a slowly changing frame does not
  /// reallocate each time.
  void reserve(std::size_t n, MemoryBudget& budget, const char* what, bool slack = true)
  {
    if (n <= Capacity)
      return;
    allocate(slack ? n + n / 4 : n, budget, what);
  }

  /// Room for exactly n elements unless the buffer already fits them (fitBuffer: large
  /// enough and less than twice as large); n == 0 releases it. The contents are not kept
  /// when it is reallocated.
  void fit(std::size_t n, MemoryBudget& budget, const char* what)
  {
    switch (fitBuffer(Capacity, n))
    {
      case BufferFit::Keep:
        return;
      case BufferFit::Release:
        release();
        return;
      case BufferFit::Allocate:
        allocate(n, budget, what);
        return;
    }
  }

  /// Copies n host elements in (asynchronously on `stream`; the host data must outlive
  /// the copy), into a buffer fitted to n (see fit).
  void upload(const T* host, std::size_t n, MemoryBudget& budget, const char* what, cudaStream_t stream)
  {
    fit(n, budget, what);
    if (n)
      VFRAY_CUDA_CHECK(cudaMemcpyAsync(Ptr, host, n * sizeof(T), cudaMemcpyHostToDevice, stream));
  }

  void release() noexcept
  {
    if (Ptr)
    {
      cudaFree(Ptr);
      Budget->held -= Capacity * sizeof(T);
    }
    Ptr = nullptr;
    Capacity = 0;
    Budget = nullptr;
  }

  T* data() const { return Ptr; }
  std::size_t capacity() const { return Capacity; }
  std::size_t bytes() const { return Capacity * sizeof(T); }

private:
  void allocate(std::size_t want, MemoryBudget& budget, const char* what)
  {
    release();
    const std::size_t bytes = want * sizeof(T);
    if (budget.limit && budget.held + bytes > budget.limit)
      throw DeviceMemoryError(std::string("device memory limit: ") + what + " needs " + mebibytes(bytes) + ", " +
        mebibytes(budget.limit - budget.held) + " left of the " + mebibytes(budget.limit) + " allowed");
    void* p = nullptr;
    const cudaError_t e = cudaMalloc(&p, bytes);
    if (e == cudaErrorMemoryAllocation)
    {
      cudaGetLastError();
      std::size_t freeBytes = 0, total = 0;
      cudaMemGetInfo(&freeBytes, &total);
      throw DeviceMemoryError(std::string("out of device memory: ") + what + " needs " + mebibytes(bytes) + ", " +
        mebibytes(freeBytes) + " free of " + mebibytes(total));
    }
    cudaCheck(e, "cudaMalloc", __FILE__, __LINE__);
    ++budget.allocations;
    Ptr = static_cast<T*>(p);
    Capacity = want;
    Budget = &budget;
    budget.held += bytes;
  }

  T* Ptr = nullptr;
  std::size_t Capacity = 0;
  MemoryBudget* Budget = nullptr;
};

/// Page-locked host memory (cudaHostAlloc), which the device copies into at full speed;
/// move-only, given back with cudaFreeHost. Host memory: not in a MemoryBudget.
template <class T>
class PinnedBuffer
{
public:
  PinnedBuffer() = default;
  ~PinnedBuffer() { release(); }
  PinnedBuffer(PinnedBuffer&& o) noexcept
    : Ptr(std::exchange(o.Ptr, nullptr))
    , Capacity(std::exchange(o.Capacity, 0))
  {
  }
  PinnedBuffer& operator=(PinnedBuffer&& o) noexcept
  {
    if (this != &o)
    {
      release();
      Ptr = std::exchange(o.Ptr, nullptr);
      Capacity = std::exchange(o.Capacity, 0);
    }
    return *this;
  }
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;

  /// Room for at least n elements; the contents are not kept when it grows.
  void reserve(std::size_t n)
  {
    if (n <= Capacity)
      return;
    release();
    void* p = nullptr;
    VFRAY_CUDA_CHECK(cudaHostAlloc(&p, n * sizeof(T), cudaHostAllocDefault));
    Ptr = static_cast<T*>(p);
    Capacity = n;
  }

  void release() noexcept
  {
    if (Ptr)
      cudaFreeHost(Ptr);
    Ptr = nullptr;
    Capacity = 0;
  }

  T* data() const { return Ptr; }
  std::size_t capacity() const { return Capacity; }

private:
  T* Ptr = nullptr;
  std::size_t Capacity = 0;
};

class CudaStream
{
public:
  CudaStream() { VFRAY_CUDA_CHECK(cudaStreamCreateWithFlags(&S, cudaStreamNonBlocking)); }
  ~CudaStream()
  {
    if (S)
      cudaStreamDestroy(S);
  }
  CudaStream(const CudaStream&) = delete;
  CudaStream& operator=(const CudaStream&) = delete;
  cudaStream_t get() const { return S; }

private:
  cudaStream_t S = nullptr;
};

class CudaEvent
{
public:
  CudaEvent() { VFRAY_CUDA_CHECK(cudaEventCreate(&E)); }
  ~CudaEvent()
  {
    if (E)
      cudaEventDestroy(E);
  }
  CudaEvent(const CudaEvent&) = delete;
  CudaEvent& operator=(const CudaEvent&) = delete;
  cudaEvent_t get() const { return E; }

private:
  cudaEvent_t E = nullptr;
};

} // namespace vfray
