#include "ref_transfer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace vfref
{

template <int K>
typename PiecewiseLinear<K>::Linear PiecewiseLinear<K>::pieceAt(double x) const
{
  Linear f;
  // Index of the last point with s <= x.
  const auto it = std::upper_bound(s.begin(), s.end(), x);
  if (it == s.begin())
  {
    f.a = v.front();
    f.s0 = s.front();
    return f;
  }
  const std::size_t k = std::size_t(it - s.begin()) - 1;
  f.a = v[k];
  f.s0 = s[k];
  if (k + 1 < s.size())
  {
    const double ds = s[k + 1] - s[k]; // > 0: s[k + 1] > x >= s[k]
    for (int c = 0; c < K; ++c)
      f.b[c] = (v[k + 1][c] - v[k][c]) / ds;
  }
  return f;
}

template struct PiecewiseLinear<1>;
template struct PiecewiseLinear<3>;

namespace
{
template <int K, typename P, typename Get>
PiecewiseLinear<K> build(const std::vector<P>& pts, const char* name, Get get)
{
  if (pts.empty())
    throw std::invalid_argument(std::string("reference transfer function: no ") + name + " points");
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  for (const P& p : pts)
  {
    bool finite = std::isfinite(p.s);
    for (double x : get(p))
      finite = finite && std::isfinite(x);
    if (!finite)
      throw std::invalid_argument(
        std::string("reference transfer function: NaN or infinite value in the ") + name + " points");
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a].s < pts[b].s; });
  PiecewiseLinear<K> f;
  for (std::size_t i : order)
  {
    f.s.push_back(double(pts[i].s));
    f.v.push_back(get(pts[i]));
  }
  return f;
}
} // namespace

TransferEval::TransferEval(const vfray::TransferFunction& tf)
{
  if (!(tf.unitDistance > 0.0f) || !std::isfinite(tf.unitDistance))
    throw std::invalid_argument("reference transfer function: unit distance must be positive and finite");
  Color = build<3>(tf.color, "colour", [](const vfray::ColorPoint& p) {
    return std::array<double, 3>{ double(p.r), double(p.g), double(p.b) };
  });
  Opacity =
    build<1>(tf.opacity, "opacity", [](const vfray::OpacityPoint& p) { return std::array<double, 1>{ double(p.a) }; });
  InvUnit = 1.0 / double(tf.unitDistance);
  Breaks = Color.s;
  Breaks.insert(Breaks.end(), Opacity.s.begin(), Opacity.s.end());
  // tau clamps negative opacity to 0: where the opacity crosses zero between two points,
  // split there too so that tau is linear on every piece between breakpoints.
  for (std::size_t k = 0; k + 1 < Opacity.s.size(); ++k)
  {
    const double a0 = Opacity.v[k][0], a1 = Opacity.v[k + 1][0];
    if ((a0 < 0.0 && a1 > 0.0) || (a0 > 0.0 && a1 < 0.0))
      Breaks.push_back(Opacity.s[k] + (Opacity.s[k + 1] - Opacity.s[k]) * (a0 / (a0 - a1)));
  }
  std::sort(Breaks.begin(), Breaks.end());
  Breaks.erase(std::unique(Breaks.begin(), Breaks.end()), Breaks.end());
}

double TransferEval::tauAt(double s) const
{
  return std::max(Opacity(s)[0], 0.0) * InvUnit;
}

} // namespace vfref
