// Merges the colour and opacity functions into one sorted node table.
#include "vfray/transfer_function.h"
#include "vfray/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vfray
{
namespace
{
/// A piecewise-linear function of one or more channels, sorted by scalar (stable, so a
/// repeated scalar keeps the user's order and makes a step).
template <typename P>
std::vector<P> sortedPoints(std::vector<P> pts, const char* name)
{
  if (pts.empty())
    throw Error(std::string("transfer function: the ") + name + " function has no points");
  for (const P& p : pts)
  {
    const float* f = reinterpret_cast<const float*>(&p);
    for (std::size_t k = 0; k < sizeof(P) / sizeof(float); ++k)
      if (!std::isfinite(f[k]))
        throw Error(std::string("transfer function: the ") + name + " function has a NaN or infinite value");
  }
  std::stable_sort(pts.begin(), pts.end(), [](const P& a, const P& b) { return a.s < b.s; });
  return pts;
}

/// Left (side < 0) or right (side > 0) limit of a sorted piecewise-linear function at s.
template <typename P, typename Get>
float limitAt(const std::vector<P>& pts, float s, int side, Get get)
{
  if (s < pts.front().s || (s == pts.front().s && side < 0))
    return get(pts.front());
  if (s > pts.back().s || (s == pts.back().s && side > 0))
    return get(pts.back());
  // First point with p.s >= s (left limit) or p.s > s (right limit).
  auto it = side < 0 ? std::lower_bound(pts.begin(), pts.end(), s, [](const P& p, float x) { return p.s < x; })
                     : std::upper_bound(pts.begin(), pts.end(), s, [](float x, const P& p) { return x < p.s; });
  if (side < 0 && it->s == s)
    return get(*it);
  if (side > 0 && it != pts.begin() && (it - 1)->s == s)
    return get(*(it - 1));
  const P& hi = *it;
  const P& lo = *(it - 1);
  const float w = (s - lo.s) / (hi.s - lo.s);
  return get(lo) + w * (get(hi) - get(lo));
}
} // namespace

TFTable::TFTable(const TransferFunction& tf)
{
  if (!(tf.unitDistance > 0.0f) || !std::isfinite(tf.unitDistance))
    throw Error("transfer function: unit distance must be positive and finite");
  const auto color = sortedPoints(tf.color, "colour");
  const auto opacity = sortedPoints(tf.opacity, "opacity");

  std::vector<float> s;
  for (const auto& p : color)
    s.push_back(p.s);
  for (const auto& p : opacity)
    s.push_back(p.s);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());

  auto node = [&](float x, int side) {
    TFNode n;
    n.s = x;
    n.color = { limitAt(color, x, side, [](const ColorPoint& p) { return p.r; }),
      limitAt(color, x, side, [](const ColorPoint& p) { return p.g; }),
      limitAt(color, x, side, [](const ColorPoint& p) { return p.b; }) };
    const float a = limitAt(opacity, x, side, [](const OpacityPoint& p) { return p.a; });
    // Attenuations past the float range (unit distances below about 3e-39) are kept at
    // FLT_MAX: a depth over any length above 1 is then infinite, and a lerp between two
    // such nodes stays finite (inf - inf would be NaN, a transparent piece).
    n.tau =
      float(std::min(double(std::max(a, 0.0f)) / double(tf.unitDistance), double(std::numeric_limits<float>::max())));
    n.invWidth = 0.0f;
    n.clearTo = 0.0f; // set once the table is complete
    return n;
  };
  for (float x : s)
  {
    const TFNode left = node(x, -1);
    const TFNode right = node(x, +1);
    Nodes.push_back(left);
    if (left.color != right.color || left.tau != right.tau)
      Nodes.push_back(right);
  }
  for (std::size_t k = 0; k + 1 < Nodes.size(); ++k)
    if (Nodes[k + 1].s > Nodes[k].s)
      Nodes[k].invWidth = 1.0f / (Nodes[k + 1].s - Nodes[k].s);
  TFNode below = Nodes.front(), above = Nodes.back();
  below.s = -std::numeric_limits<float>::max();
  above.s = std::numeric_limits<float>::max();
  below.invWidth = above.invWidth = 0.0f;
  Nodes.insert(Nodes.begin(), below);
  Nodes.push_back(above);

  // clearTo, from the top: piece k lies between Nodes[k] and Nodes[k + 1] (here with
  // the sentinels, so from 0); zero-width pieces are never integrated, so they never
  // count as nonzero.
  constexpr float inf = std::numeric_limits<float>::infinity();
  float bound = inf;
  Nodes.back().clearTo = inf;
  for (std::size_t k = Nodes.size() - 1; k-- > 0;)
  {
    const bool nonzero = Nodes[k + 1].s > Nodes[k].s && (Nodes[k].tau > 0.0f || Nodes[k + 1].tau > 0.0f);
    if (nonzero)
      bound = Nodes[k].s;
    Nodes[k].clearTo = nonzero ? -inf : bound;
  }
}

} // namespace vfray
