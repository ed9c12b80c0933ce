// Scalar math with one spelling for host and device, in float and double. Per-ray code
// calls these rather than std:: functions, which device code cannot call.
#pragma once

#include "vfray/config.h"

#include <math.h>

namespace vfray
{
namespace math
{
// A table of one-line wrappers, kept as one:
// clang-format off
VFRAY_HD inline float exp(float x) { return ::expf(x); }
VFRAY_HD inline double exp(double x) { return ::exp(x); }
VFRAY_HD inline float expm1(float x) { return ::expm1f(x); }
VFRAY_HD inline double expm1(double x) { return ::expm1(x); }
VFRAY_HD inline float erfc(float x) { return ::erfcf(x); }
VFRAY_HD inline double erfc(double x) { return ::erfc(x); }
VFRAY_HD inline float sqrt(float x) { return ::sqrtf(x); }
VFRAY_HD inline double sqrt(double x) { return ::sqrt(x); }
VFRAY_HD inline float fma(float a, float b, float c) { return ::fmaf(a, b, c); }
VFRAY_HD inline double fma(double a, double b, double c) { return ::fma(a, b, c); }
VFRAY_HD inline float abs(float x) { return ::fabsf(x); }
VFRAY_HD inline double abs(double x) { return ::fabs(x); }
VFRAY_HD inline bool signbit(float x) { return ::signbit(x); }
VFRAY_HD inline float copysign(float x, float y) { return ::copysignf(x, y); }
// clang-format on

/// A product and a sum rounded on their own, never fused into a multiply-add. The
/// watertight predicates (plucker.h) and the pixel rays (camera.h) are evaluated at many
/// inlined sites and in several kernels; nvcc contracts each site its own way, so two
/// evaluations of one edge or one pixel's ray would differ in their last bit and a ray
/// through a vertex or an edge be lost or counted twice. Host code is compiled with
/// -ffp-contract=off (cuda/CMakeLists.txt), where the plain operators are enough.
VFRAY_HD_INLINE float mulRn(float a, float b)
{
#if defined(__CUDA_ARCH__)
  return __fmul_rn(a, b);
#else
  return a * b;
#endif
}
VFRAY_HD_INLINE float addRn(float a, float b)
{
#if defined(__CUDA_ARCH__)
  return __fadd_rn(a, b);
#else
  return a + b;
#endif
}
template <typename T>
VFRAY_HD inline T min(T a, T b)
{
  return b < a ? b : a;
}
template <typename T>
VFRAY_HD inline T max(T a, T b)
{
  return a < b ? b : a;
}
template <typename T>
VFRAY_HD inline T clamp(T x, T lo, T hi)
{
  return min(max(x, lo), hi);
}
template <typename T>
VFRAY_HD inline bool isFinite(T x)
{
  return x - x == T(0);
}

/// Largest finite value below which exp(x * x) * erfc(x) is evaluated directly.
template <typename Real>
struct Limits;
/// smallDepth, smallSlope: where psi.h's series in (h, k) and in k = (b - a) / 2 take
/// over; lowDegreeDepth: below it the series in (h, k) stops at degree 3. Each
/// truncation error is below the type's rounding where it is used.
template <>
struct Limits<float>
{
  static constexpr float erfcxDirect = 9.0f;
  static constexpr float smallDepth = 0.05f;
  static constexpr float smallSlope = 0.05f;
  static constexpr float lowDegreeDepth = 0.005f;
};
template <>
struct Limits<double>
{
  static constexpr double erfcxDirect = 26.0;
  static constexpr double smallDepth = 0.005;
  static constexpr double smallSlope = 0.01;
  static constexpr double lowDegreeDepth = 1e-6;
};
} // namespace math
} // namespace vfray
