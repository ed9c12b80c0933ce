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

} // namespace vfray
