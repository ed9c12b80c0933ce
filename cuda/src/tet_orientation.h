// A tet's orientation as the layout builds judge it (buildLayout, gridLayout), so that
// both flip and flag the same tets.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace vfray
{

/// Six times the signed volume, in double, and the tet's longest squared edge.
inline double orientation(const glm::vec4* v, const glm::ivec4& t, double& longest2)
{
  const glm::dvec3 a(v[t.x]), b(v[t.y]), c(v[t.z]), d(v[t.w]);
  const glm::dvec3 e[6] = { b - a, c - a, d - a, c - b, d - b, d - c };
  longest2 = 0.0;
  for (const auto& x : e)
    longest2 = std::max(longest2, glm::dot(x, x));
  return glm::dot(e[0], glm::cross(e[1], e[2]));
}

/// Zero volume relative to the longest edge, so that the test does not depend on the
/// mesh's units.
inline bool hasZeroVolume(double det, double longest2)
{
  return std::fabs(det) <= 1e-10 * longest2 * std::sqrt(longest2);
}

/// Flat within the rounding of its float coordinates, `largest` the largest of their
/// magnitudes: |det| no more than the first-order bound on how far rounding each
/// coordinate to float (by up to 2^-24 of `largest`) moves it, 3 edges each moved by up
/// to 2 sqrt(3) 2^-24 largest, times longest2; 12 rounds that up. The sign of such a
/// tet's volume, and so the side of a face it lies on, is the rounding's.
inline bool flatWithinRounding(double det, double longest2, double largest)
{
  return std::fabs(det) <= 12.0 * 0x1p-24 * largest * longest2;
}

} // namespace vfray
