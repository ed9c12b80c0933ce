// Compilation switches shared by every per-ray function of the kernel library.
// This is the only header that tests __CUDACC__: per-ray code is written once and
// compiled by nvcc for the CUDA backend and by the host compiler for OpenMP.
#pragma once

#if defined(__CUDACC__)
#define VFRAY_HD __host__ __device__
#else
#define VFRAY_HD
#endif

// The innermost per-step functions: inlined into the traversal loop, whatever the
// compiler's size heuristics say.
#if defined(__CUDACC__)
#define VFRAY_HD_INLINE __host__ __device__ __forceinline__
#elif defined(__GNUC__)
#define VFRAY_HD_INLINE inline __attribute__((always_inline))
#else
#define VFRAY_HD_INLINE inline
#endif

// Rare paths kept out of the traversal loop's code, so that what they hold (in local
// memory on the device) does not weigh on the loop's registers.
#if defined(__CUDACC__)
#define VFRAY_HD_NOINLINE __host__ __device__ __noinline__
#elif defined(__GNUC__)
#define VFRAY_HD_NOINLINE __attribute__((noinline))
#else
#define VFRAY_HD_NOINLINE
#endif

// Loops over a face's three slots are unrolled so the slots stay in registers on the
// device (a run-time index into a local array puts it in local memory). Only the device
// pass sees the pragma; host compilers would warn about it.
#if defined(__CUDA_ARCH__)
#define VFRAY_UNROLL _Pragma("unroll")
#else
#define VFRAY_UNROLL
#endif

// GLM 0.9.9 learns the CUDA version from CUDA_VERSION, which nvcc leaves undefined
// unless cuda.h is included; include GLM only after this header.
#if defined(__CUDACC__)
#include <cuda.h>
#ifndef GLM_FORCE_CUDA
#define GLM_FORCE_CUDA
#endif
#endif
