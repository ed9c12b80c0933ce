// Exact emission-absorption over one piece with linear attenuation and linear colour
// (Williams-Max-Stein; Moreland-Angel's Psi), evaluated stably for every a, b >= 0.
//
// With a = tau_front * d, b = tau_back * d and T(u) = exp(-a u - (b - a) u^2 / 2):
//   zeta = T(1) = exp(-(a + b) / 2),   Psi = integral_0^1 T(u) du,
//   I = c_front (1 - Psi) + c_back (Psi - zeta).
// Regimes: a power series for small (a + b); an expansion in k = (b - a) / 2 when a is
// close to b (where the closed forms below would cancel); otherwise for k > 0 the scaled
// complementary error function erfcx, for k < 0 Dawson's integral, both written so
// every exponent is <= 0.
#pragma once

#include "vfray/math.h"

namespace vfray
{

template <typename Real>
struct PieceWeights
{
  Real front;         ///< weight of the front colour, 1 - Psi
  Real back;          ///< weight of the back colour, Psi - zeta
  Real transmittance; ///< zeta
  Real opacity;       ///< 1 - zeta, to full relative precision when small
};

/// erfcx(x) = exp(x^2) erfc(x) for x >= 0, to a few ulps.
template <typename Real>
VFRAY_HD inline Real erfcx(Real x)
{
  if (x < math::Limits<Real>::erfcxDirect)
  {
    // exp(x^2) with the rounding error of x^2 restored through fma.
    const Real x2 = x * x;
    const Real x2err = math::fma(x, x, -x2);
    return math::exp(x2) * math::erfc(x) * (Real(1) + x2err);
  }
  // Asymptotic series; at the switch point its next term is below the type's epsilon.
  const Real z = Real(1) / (Real(2) * x * x);
  const Real series =
    Real(1) - z * (Real(1) - Real(3) * z * (Real(1) - Real(5) * z * (Real(1) - Real(7) * z * (Real(1) - Real(9) * z))));
  return series / (x * Real(1.7724538509055160273));
}

/// Dawson's integral F(x) = exp(-x^2) integral_0^x exp(t^2) dt for x >= 0 (Rybicki's
/// exponential sum; spacing 0.4 for float, 0.2 for double).
template <typename Real>
VFRAY_HD inline Real dawson(Real x)
{
  if (x > Real(50))
  {
    // Asymptotic series 1/(2x) sum (2n-1)!! / (2x^2)^n.
    const Real z = Real(1) / (Real(2) * x * x);
    return (Real(1) + z * (Real(1) + Real(3) * z * (Real(1) + Real(5) * z * (Real(1) + Real(7) * z)))) / (Real(2) * x);
  }
  if (x < Real(0.2))
  {
    // Alternating series x * sum (-2 x^2)^n / (2n+1)!!.
    const Real x2 = x * x;
    Real term = x, sum = x;
    for (int n = 1; n <= 8; ++n)
    {
      term *= Real(-2) * x2 / Real(2 * n + 1);
      sum += term;
    }
    return sum;
  }
  constexpr bool single = sizeof(Real) == sizeof(float);
  constexpr Real h = single ? Real(0.4) : Real(0.2);
  constexpr int terms = single ? 6 : 16;
  const Real c[16] = { Real(0.8521437889662113), Real(0.23692775868212165), Real(0.01831563888873418),
    Real(0.0003936690406550776), Real(2.352575200009771e-06), Real(3.90893843426485e-09), Real(0), Real(0), Real(0),
    Real(0), Real(0), Real(0), Real(0), Real(0), Real(0), Real(0) };
  const Real cd[16] = { Real(0.9607894391523232), Real(0.697676326071031), Real(0.36787944117144233),
    Real(0.14085842092104495), Real(0.039163895098987066), Real(0.007907054051593435), Real(0.0011592291739045903),
    Real(0.00012340980408667956), Real(9.540162873079214e-06), Real(5.355347802793099e-07), Real(2.182957795125478e-08),
    Real(6.461431773106085e-10), Real(1.3887943864964021e-11), Real(2.167568882618954e-13),
    Real(2.4565953687921255e-15), Real(2.0217158486953322e-17) };
  const int n0 = 2 * int(Real(0.5) * x / h + Real(0.5));
  const Real xp = x - Real(n0) * h;
  Real e1 = math::exp(Real(2) * xp * h);
  const Real e2 = e1 * e1;
  Real d1 = Real(n0 + 1), d2 = d1 - Real(2), sum = Real(0);
  for (int i = 0; i < terms; ++i, d1 += Real(2), d2 -= Real(2), e1 *= e2)
    sum += (single ? c[i] : cd[i]) * (e1 / d1 + Real(1) / (d2 * e1));
  return Real(0.56418958354775628695) * math::exp(-xp * xp) * sum;
}

/// The scalar type of Real: Real itself, or a SIMD vector's element type (the OpenMP
/// backend's packets evaluate the small-depth polynomials below on vectors of floats).
template <typename Real>
struct ScalarOf
{
  using type = Real;
};

/// 1 - exp(-h) for 0 <= h < Limits::smallDepth as a polynomial of degree 4 (below
/// Limits::lowDegreeDepth) or 7, to full relative precision.
template <typename Real>
VFRAY_HD_INLINE Real lowDegreeOpacity(Real h)
{
  using C = typename ScalarOf<Real>::type;
  return h * (C(1) - h * (C(0.5) - h * (C(1.0 / 6) - h * C(1.0 / 24))));
}
template <typename Real>
VFRAY_HD_INLINE Real highDegreeOpacity(Real h)
{
  using C = typename ScalarOf<Real>::type;
  return h *
    (C(1) -
      h *
        (C(0.5) - h * (C(1.0 / 6) - h * (C(1.0 / 24) - h * (C(1.0 / 120) - h * (C(1.0 / 720) - h * C(1.0 / 5040)))))));
}

/// 1 - Psi = integral_0^1 (1 - T(u)) du for h = (a + b) / 2 < Limits::smallDepth,
/// k = (b - a) / 2, |k| <= h, as a polynomial in (h, k) of total degree 3 (below
/// Limits::lowDegreeDepth) or 5.
template <typename Real>
VFRAY_HD_INLINE Real lowDegreeFront(Real h, Real k)
{
  using C = typename ScalarOf<Real>::type;
  return h * (C(1.0 / 2) - h * (C(1.0 / 6) - h * C(1.0 / 24))) +
    k *
    ((C(-1.0 / 6) + h * (C(1.0 / 12) - h * C(1.0 / 40))) + k * ((C(-1.0 / 60) + h * C(1.0 / 120)) + k * C(-1.0 / 840)));
}
template <typename Real>
VFRAY_HD_INLINE Real highDegreeFront(Real h, Real k)
{
  using C = typename ScalarOf<Real>::type;
  const Real f0 = h * (C(1.0 / 2) - h * (C(1.0 / 6) - h * (C(1.0 / 24) - h * (C(1.0 / 120) - h * C(1.0 / 720)))));
  const Real f1 = C(-1.0 / 6) + h * (C(1.0 / 12) - h * (C(1.0 / 40) - h * (C(1.0 / 180) - h * C(1.0 / 1008))));
  const Real f2 = C(-1.0 / 60) + h * (C(1.0 / 120) - h * (C(1.0 / 420) - h * C(1.0 / 2016)));
  const Real f3 = C(-1.0 / 840) + h * (C(1.0 / 1680) - h * C(1.0 / 6048));
  const Real f4 = C(-1.0 / 15120) + h * C(1.0 / 30240);
  const C f5 = C(-1.0 / 332640);
  return f0 + k * (f1 + k * (f2 + k * (f3 + k * (f4 + k * f5))));
}

/// 1 - exp(-h) for 0 <= h < Limits::smallDepth.
template <typename Real>
VFRAY_HD_INLINE Real smallDepthOpacity(Real h)
{
  return h < math::Limits<Real>::lowDegreeDepth ? lowDegreeOpacity(h) : highDegreeOpacity(h);
}

/// Weights of a piece with h = (a + b) / 2 < Limits::smallDepth, k = (b - a) / 2;
/// zeta needs only absolute precision.
template <typename Real>
VFRAY_HD_INLINE PieceWeights<Real> smallDepthWeights(Real h, Real k)
{
  const bool low = h < math::Limits<Real>::lowDegreeDepth;
  Real front = low ? lowDegreeFront(h, k) : highDegreeFront(h, k);
  const Real oneMinusZeta = low ? lowDegreeOpacity(h) : highDegreeOpacity(h);
  front = math::clamp(front, Real(0), oneMinusZeta);
  return { front, oneMinusZeta - front, Real(1) - oneMinusZeta, oneMinusZeta };
}

/// Weights of one piece. a, b are optical depths (attenuation times length) at its
/// front and back, >= 0, possibly huge or infinite.
template <typename Real>
VFRAY_HD_INLINE PieceWeights<Real> pieceWeights(Real a, Real b)
{
  const Real h = Real(0.5) * (a + b);
  const Real k = Real(0.5) * (b - a);
  // The common case first; the comparisons are false for NaN.
  if (h < math::Limits<Real>::smallDepth && a >= Real(0) && b >= Real(0))
    return smallDepthWeights(h, k);

  if (!(a >= Real(0)) || !(b >= Real(0)))
    return { Real(0), Real(0), Real(1), Real(0) }; // NaN or negative: contributes nothing
  if (!math::isFinite(a) || !math::isFinite(b))
    return { Real(1), Real(0), Real(0), Real(1) }; // opaque at once: the front colour
  if (math::abs(k) <= math::Limits<Real>::smallSlope)
  {
    // a close to b: the erfcx/Dawson difference would cancel. Expand in k:
    // Psi = sum_n (-k)^n / n! M_2n + O(k^6 M12 / 720), M_n = int_0^1 u^n e^(-a u) du.
    const Real ea = math::exp(-a);
    Real m[11]; // M_0 .. M_10
    if (a <= Real(2))
    {
      // Downward recurrence M_n = (a M_(n+1) + e^(-a)) / (n + 1), stable for a <= n + 1;
      // started at n = 16 from M_16 ~ e^(-a) / (17 - a), whose error is damped by
      // a / (n + 1) at every step.
      const Real inv[16] = { Real(1), Real(1.0 / 2), Real(1.0 / 3), Real(1.0 / 4), Real(1.0 / 5), Real(1.0 / 6),
        Real(1.0 / 7), Real(1.0 / 8), Real(1.0 / 9), Real(1.0 / 10), Real(1.0 / 11), Real(1.0 / 12), Real(1.0 / 13),
        Real(1.0 / 14), Real(1.0 / 15), Real(1.0 / 16) };
      Real mn = ea / (Real(17) - a);
      for (int n = 15; n >= 0; --n)
      {
        mn = (a * mn + ea) * inv[n];
        if (n <= 10)
          m[n] = mn;
      }
    }
    else
    {
      // Upward recurrence M_n = (n M_(n-1) - e^(-a)) / a; its error grows as n! / a^n,
      // which only the small k^n terms see.
      m[0] = -math::expm1(-a) / a;
      for (int n = 1; n <= 10; ++n)
        m[n] = (Real(n) * m[n - 1] - ea) / a;
    }
    // 1 - M0 = a (M0 - M1) and M0 - e^(-a) = a M1, both free of cancellation.
    const Real f0 = a * (m[0] - m[1]);
    const Real b0 = a * m[1];
    Real corr = Real(0), kn = Real(1);
    for (int n = 1; n <= 5; ++n)
    {
      kn *= -k / Real(n);
      corr += kn * m[2 * n];
    }
    // zeta = e^(-a) e^(-k); with |k| <= 0.05 the series of 1 - e^(-k) is exact to
    // k^6 / 720, and 1 - zeta = a M0 + e^(-a) (1 - e^(-k)) has no cancellation.
    const Real omk = k * (Real(1) - k * (Real(0.5) - k * (Real(1.0 / 6) - k * (Real(1.0 / 24) - k * Real(1.0 / 120)))));
    const Real oneMinusZeta = a * m[0] + ea * omk;
    const Real zeta = ea - ea * omk;
    const Real front = math::clamp(f0 - corr, Real(0), oneMinusZeta);
    const Real back = math::clamp(b0 + ea * omk + corr, Real(0), oneMinusZeta);
    return { front, back, zeta, oneMinusZeta };
  }

  const Real oneMinusZeta = -math::expm1(-h);
  const Real zeta = math::exp(-h);
  Real psi;
  if (k > Real(0))
  {
    const Real rk = math::sqrt(k);
    const Real x0 = a / (Real(2) * rk), x1 = b / (Real(2) * rk);
    psi = Real(0.88622692545275801365) / rk * (erfcx(x0) - zeta * erfcx(x1));
  }
  else
  {
    const Real rm = math::sqrt(-k);
    const Real y1 = a / (Real(2) * rm), y0 = b / (Real(2) * rm);
    psi = (dawson(y1) - zeta * dawson(y0)) / rm;
  }
  psi = math::clamp(psi, zeta, Real(1));
  return { Real(1) - psi, psi - zeta, zeta, oneMinusZeta };
}

} // namespace vfray
