// Watertight ray/edge orientation (Plücker side products). Every edge is evaluated in
// one canonical direction (lower vertex id first), so the two faces or tets that share
// it see exactly opposite values and a ray crosses exactly one of them. An exact zero is
// resolved by a symbolic perturbation of the ray direction (first along tie1, then
// tie2): the zero stays as the barycentric weight, its sign bit carries the decision.
#pragma once

#include "vfray/math.h"

#include <glm/glm.hpp>

namespace vfray
{

/// One ray as per-ray code sees it; vertex positions are taken relative to origin.
struct RayFrame
{
  glm::vec3 origin;
  glm::vec3 dir;  ///< unit
  glm::vec3 tie1; ///< perturbation directions, independent of dir
  glm::vec3 tie2;
};

/// A side value counts as positive when its sign bit is clear (+0 included).
VFRAY_HD_INLINE bool positive(float side)
{
  return !math::signbit(side);
}

/// glm::cross and glm::dot in their order of operations, with no fused multiply-add
/// (math::mulRn): the same value wherever they are evaluated.
VFRAY_HD_INLINE glm::vec3 crossRn(const glm::vec3& x, const glm::vec3& y)
{
  using math::addRn;
  using math::mulRn;
  return { addRn(mulRn(x.y, y.z), -mulRn(y.y, x.z)), addRn(mulRn(x.z, y.x), -mulRn(y.z, x.x)),
    addRn(mulRn(x.x, y.y), -mulRn(y.x, x.y)) };
}
VFRAY_HD_INLINE float dotRn(const glm::vec3& a, const glm::vec3& b)
{
  using math::addRn;
  using math::mulRn;
  return addRn(addRn(mulRn(a.x, b.x), mulRn(a.y, b.y)), mulRn(a.z, b.z));
}

/// Side of the ray relative to the directed edge ia -> ib, with pa, pb the edge's end
/// points relative to the ray origin. Positive when the ray passes the edge
/// counter-clockwise seen along the ray. Evaluated as dot(dir, p x (q - p)) from the
/// lower-id end p: the same value as dot(dir, p x q), but its rounding scales with the
/// edge's length rather than with the distance to the eye.
VFRAY_HD_INLINE float edgeSide(const RayFrame& r, int ia, const glm::vec3& pa, int ib, const glm::vec3& pb)
{
  const bool flip = ib < ia;
  const glm::vec3& p = flip ? pb : pa;
  const glm::vec3& q = flip ? pa : pb;
  const glm::vec3 m = crossRn(p, q - p);
  float s = dotRn(r.dir, m);
  if (s == 0.0f)
  {
    float tie = dotRn(r.tie1, m);
    if (tie == 0.0f)
      tie = dotRn(r.tie2, m);
    s = math::copysign(0.0f, tie);
  }
  return flip ? -s : s;
}

} // namespace vfray
