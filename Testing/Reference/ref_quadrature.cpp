#include "ref_quadrature.h"

#include <algorithm>
#include <cmath>

namespace vfref
{

const GaussRule& gaussLegendre()
{
  static const GaussRule rule = [] {
    // Roots of P_n by Newton from Chebyshev-like guesses; weights 2 / ((1 - x^2) P_n'(x)^2).
    GaussRule r{};
    const int n = kGaussPoints;
    for (int i = 0; i < n; ++i)
    {
      double x = std::cos(3.14159265358979323846 * (double(i) + 0.75) / (double(n) + 0.5));
      double dp = 1.0;
      for (int iter = 0; iter < 100; ++iter)
      {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= n; ++k)
        {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / double(k);
          p0 = p1;
          p1 = p2;
        }
        dp = double(n) * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-17)
          break;
      }
      r.x[i] = x;
      r.w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    return r;
  }();
  return rule;
}

namespace
{
/// One piece: the transfer function is linear (per channel) on the scalar range.
void integratePiece(const TransferEval& tf, double sA, double sB, double length, double tolerance, RayAccum& acc)
{
  const double sMid = 0.5 * (sA + sB);
  const auto color = tf.color().pieceAt(sMid);
  const auto opacity = tf.opacity().pieceAt(sMid);
  const double invUnit = tf.invUnitDistance();
  auto scalarAt = [&](double u) { return sA + (sB - sA) * (u / length); };
  auto tauAt = [&](double s) { return std::max(opacity(s)[0], 0.0) * invUnit; };

  // Attenuation is linear in u on the piece: from two interior samples (the ends may be
  // steps), tau(u) = alpha + beta u and depth(u) = alpha u + beta u^2 / 2.
  const double tauA = tauAt(scalarAt(0.25 * length));
  const double tauB = tauAt(scalarAt(0.75 * length));
  const double beta = 2.0 * (tauB - tauA) / length;
  const double alpha = 0.5 * (3.0 * tauA - tauB);
  const double pieceDepth = 0.5 * length * (tauA + tauB);
  if (tauA == 0.0 && tauB == 0.0)
    return; // no attenuation, hence no emission

  const GaussRule& g = gaussLegendre();
  auto estimate = [&](int n, double out[3]) {
    const double h = length / double(n);
    double sum[3] = { 0.0, 0.0, 0.0 };
    for (int m = 0; m < n; ++m)
    {
      const double a = double(m) * h;
      for (int q = 0; q < kGaussPoints; ++q)
      {
        const double u = a + 0.5 * h * (1.0 + g.x[q]);
        const double s = scalarAt(u);
        const auto c = color(s);
        const double f = g.w[q] * tauAt(s) * std::exp(-(alpha * u + 0.5 * beta * u * u));
        sum[0] += f * c[0];
        sum[1] += f * c[1];
        sum[2] += f * c[2];
      }
    }
    for (int k = 0; k < 3; ++k)
      out[k] = 0.5 * h * sum[k];
  };

  double prev[3], cur[3];
  estimate(1, prev);
  for (int n = 2;; n *= 2)
  {
    estimate(n, cur);
    const double change =
      std::max({ std::fabs(cur[0] - prev[0]), std::fabs(cur[1] - prev[1]), std::fabs(cur[2] - prev[2]) });
    if (change <= tolerance || n >= kMaxSubintervals)
      break;
    std::copy(cur, cur + 3, prev);
  }

  const double T = std::exp(-acc.depth);
  for (int k = 0; k < 3; ++k)
    acc.rgb[k] += T * cur[k];
  acc.depth += pieceDepth;
}
} // namespace

void integrateStretch(const TransferEval& tf, double sA, double sB, double length, double tolerance, RayAccum& acc)
{
  if (!(length > 0.0))
    return;
  const std::vector<double>& br = tf.breakpoints();
  const double lo = std::min(sA, sB), hi = std::max(sA, sB);
  // Breakpoints strictly inside (lo, hi), in the order the ray meets them.
  auto first = std::upper_bound(br.begin(), br.end(), lo);
  auto last = std::lower_bound(br.begin(), br.end(), hi);
  const std::ptrdiff_t count = std::max<std::ptrdiff_t>(last - first, 0);
  double u0 = 0.0, s0 = sA;
  for (std::ptrdiff_t k = 0; k <= count; ++k)
  {
    double u1, s1;
    if (k == count)
    {
      u1 = length;
      s1 = sB;
    }
    else
    {
      s1 = sB >= sA ? first[k] : first[count - 1 - k];
      u1 = std::clamp(length * ((s1 - sA) / (sB - sA)), u0, length);
    }
    if (u1 > u0)
      integratePiece(tf, s0, s1, u1 - u0, tolerance, acc);
    u0 = u1;
    s0 = s1;
  }
}

} // namespace vfref
