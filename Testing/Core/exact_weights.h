// The weights of one piece by long-double quadrature of their definition (no closed
// form), for the tests of the integrator and of the integration modes.
#pragma once

#include "vfray/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vfray_test
{

/// front = int (1 - T), back = int (T - T(1)), T(u) = exp(-a u - (b - a) u^2 / 2), by
/// 16-point Gauss-Legendre on the geometric intervals [2^-(k+1), 2^-k] (and [0, 2^-80]),
/// which resolve the boundary layer of width 1/a at u = 0.
struct ExactWeights
{
  long double front, back, zeta, opacity;
};

/// a or b infinite: the limits (the ray is stopped at once, Psi = 0: the front colour).
inline ExactWeights exactWeights(long double a, long double b)
{
  if (std::isinf(a) || std::isinf(b))
    return { 1.0L, 0.0L, 0.0L, 1.0L };
  static const long double x[8] = { 0.0950125098376374401853193354249581L, 0.281603550779258913230460501460496L,
    0.458016777657227386342419442983578L, 0.617876244402643748446671764048791L, 0.755404408355003033895101194847442L,
    0.865631202387831743880467897712393L, 0.944575023073232576077988415534608L, 0.989400934991649932596154173450333L };
  static const long double w[8] = { 0.189450610455068496285396723208283L, 0.182603415044923588866763667969220L,
    0.169156519395002538189312079030360L, 0.149595988816576732081501730547479L, 0.124628971255533872052476282192016L,
    0.0951585116824927848099251076022463L, 0.0622535239386478928628438369943776L,
    0.0271524594117540948517805724560181L };
  const long double k = 0.5L * (b - a);
  auto phi = [&](long double u) { return a * u + k * u * u; };
  const long double phi1 = phi(1.0L);
  ExactWeights e{ 0.0L, 0.0L, std::exp(-phi1), -std::expm1(-phi1) };
  auto add = [&](long double lo, long double hi) {
    const long double c = 0.5L * (lo + hi), r = 0.5L * (hi - lo);
    for (int i = 0; i < 8; ++i)
      for (int sgn = -1; sgn <= 1; sgn += 2)
      {
        const long double u = c + sgn * r * x[i];
        const long double p = phi(u);
        e.front += r * w[i] * -std::expm1(-p);
        e.back += r * w[i] * std::exp(-p) * -std::expm1(-(phi1 - p));
      }
  };
  add(0.0L, std::ldexp(1.0L, -80));
  for (int j = 80; j >= 1; --j)
  {
    // Subdivide each dyadic interval further so the quadrature converges for large a.
    const long double lo = std::ldexp(1.0L, -j), hi = std::ldexp(1.0L, -j + 1);
    for (int m = 0; m < 8; ++m)
      add(lo + (hi - lo) * m / 8, lo + (hi - lo) * (m + 1) / 8);
  }
  return e;
}

/// Premultiplied colour and opacity of a stretch of ray.
struct ExactRGBA
{
  long double rgb[3];
  long double alpha;
};

/// Colour and attenuation of the table's piece holding scalar `mid`, at scalar x, in
/// double (the table's float nodes are what the renderer integrates).
inline void pieceAt(const std::vector<vfray::TFNode>& n, double mid, double x, long double rgb[3], long double& tau)
{
  std::size_t k = 0;
  while (k + 1 < n.size() && double(n[k + 1].s) <= mid)
    ++k;
  long double w = 0.0L;
  if (mid >= double(n.front().s) && k + 1 < n.size())
    w = std::clamp((long double)(x - double(n[k].s)) / (long double)(double(n[k + 1].s) - double(n[k].s)), 0.0L, 1.0L);
  const vfray::TFNode& lo = n[k];
  const vfray::TFNode& hi = k + 1 < n.size() ? n[k + 1] : n[k];
  for (int c = 0; c < 3; ++c)
    rgb[c] = (long double)lo.color[c] + w * ((long double)hi.color[c] - (long double)lo.color[c]);
  tau = (long double)lo.tau + w * ((long double)hi.tau - (long double)lo.tau);
}

/// A stretch with the scalar linear from s0 (front) to s1 (back) over `length`, split
/// at the table's nodes, each piece by quadrature, composited in long double.
/// The scalars where a stretch from s0 to s1 is split: its ends and the table's nodes
/// strictly between them, ascending (repeats kept).
inline std::vector<double> stretchCuts(const std::vector<vfray::TFNode>& n, double s0, double s1)
{
  std::vector<double> cuts = { s0, s1 };
  for (const vfray::TFNode& node : n)
    if (double(node.s) > std::min(s0, s1) && double(node.s) < std::max(s0, s1))
      cuts.push_back(double(node.s));
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

inline ExactRGBA exactStretch(const vfray::TFTable& table, double s0, double s1, double length)
{
  const std::vector<vfray::TFNode> n = table.nodes();
  std::vector<double> cuts = stretchCuts(n, s0, s1);
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  if (s1 < s0)
    std::reverse(cuts.begin(), cuts.end());
  ExactRGBA out{ { 0.0L, 0.0L, 0.0L }, 0.0L };
  long double T = 1.0L;
  const std::size_t pieces = cuts.size() > 1 ? cuts.size() - 1 : 1;
  for (std::size_t p = 0; p < pieces; ++p)
  {
    const double x = cuts[p], y = cuts.size() > 1 ? cuts[p + 1] : cuts[p];
    const long double d = s0 == s1 ? (long double)length : (long double)length * std::fabs(y - x) / std::fabs(s1 - s0);
    long double cx[3], cy[3], tx, ty;
    pieceAt(n, 0.5 * (x + y), x, cx, tx);
    pieceAt(n, 0.5 * (x + y), y, cy, ty);
    const ExactWeights w = exactWeights(tx * d, ty * d);
    for (int c = 0; c < 3; ++c)
      out.rgb[c] += T * (w.front * cx[c] + w.back * cy[c]);
    out.alpha += T * w.opacity;
    T *= w.zeta;
  }
  return out;
}

} // namespace vfray_test
