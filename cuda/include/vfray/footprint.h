// Screen footprint of a boundary face, for stages 1 and 2 (frame.h): is the face wholly
// outside the view, and which pixels can see it when it reaches behind a perspective
// eye. Both are conservative: a pixel centre whose ray enters the face where
// tracePixel uses the entry (t >= 0 in perspective, anywhere along a parallel ray) is
// never dropped.
#pragma once

#include "vfray/camera.h"
#include "vfray/math.h"

#include <float.h>

namespace vfray
{

/// Half-planes are drawn this many pixels beyond the image edge: the nearest pixel
/// centre is then 2 pixels inside, far more than the rounding of any per-pixel test.
constexpr float kFootprintMargin = 1.5f;
/// Relative tolerance of "beyond a plane" (about 80 float ulps of a vertex's distance
/// from the eye): a face that close to a plane through the eye is kept.
constexpr float kFootprintTolerance = 1e-5f;

/// Is triangle (a, b, cc) wholly behind a perspective eye (view depth < 0) or wholly
/// beyond one side plane of the view (left, right, bottom, top)? With (x, y, z) the
/// view coordinates and w = z (perspective) or 1 (parallel), the left plane is
/// x + hx w = 0, hx = (W / 2 + margin) * pixelSize, and so on: the points of every pixel
/// centre's ray (perspective: at t >= 0) lie on its side, so no such ray can enter.
VFRAY_HD inline bool outsideView(const Camera& c, const glm::vec3& a, const glm::vec3& b, const glm::vec3& cc)
{
  const float hx = (0.5f * float(c.width) + kFootprintMargin) * c.pixelSize;
  const float hy = (0.5f * float(c.height) + kFootprintMargin) * c.pixelSize;
  unsigned all = 0x1fu; // bit per plane: every vertex so far beyond it
  for (int k = 0; k < 3 && all; ++k)
  {
    const glm::vec3 p = (k == 0 ? a : k == 1 ? b : cc) - c.eye;
    const float x = glm::dot(p, c.right), y = glm::dot(p, c.up), z = glm::dot(p, c.forward);
    const float w = c.parallel ? 1.0f : z;
    const float r = glm::length(p);
    const float tx = kFootprintTolerance * (r + hx * math::abs(w));
    const float ty = kFootprintTolerance * (r + hy * math::abs(w));
    unsigned beyond = 0;
    beyond |= x + hx * w < -tx ? 1u : 0u;
    beyond |= hx * w - x < -tx ? 2u : 0u;
    beyond |= y + hy * w < -ty ? 4u : 0u;
    beyond |= hy * w - y < -ty ? 8u : 0u;
    beyond |= !c.parallel && z < -kFootprintTolerance * r ? 16u : 0u;
    all &= beyond;
  }
  return all != 0;
}

/// Bounding box [lo, hi] in continuous pixel coordinates of the pixel centres whose
/// perspective ray may pass through triangle (a, b, cc), given in boundaryEntry's
/// winding (the ray enters where its sides of a->b, b->cc, cc->a are all negative).
/// For the ray through pixel point (X, Y), direction D = forward + pixelSize ((X - W/2)
/// right + (Y - H/2) up), the side of edge p->q (relative to the eye) is
/// dot(D, p x q): linear in (X, Y). So the pixels a face may be entered from are the
/// image rectangle clipped by three half-planes, whatever lies behind the eye; each is
/// widened by a bound on the per-pixel test's rounding. False when none is left.
VFRAY_HD inline bool enteringPixels(
  const Camera& c, const glm::vec3& a, const glm::vec3& b, const glm::vec3& cc, glm::vec2& lo, glm::vec2& hi)
{
  const glm::vec2 half(0.5f * float(c.width), 0.5f * float(c.height));
  // The longest ray direction D (at the image's corners) scales the rounding bound.
  const float dMax = math::sqrt(1.0f + glm::dot(half, half) * c.pixelSize * c.pixelSize);
  // The rectangle of pixel centres, relative to the image centre; a convex polygon
  // gains at most one vertex per clip.
  constexpr int kMaxVerts = 8;
  glm::vec2 poly[kMaxVerts] = { { 0.5f - half.x, 0.5f - half.y }, { half.x - 0.5f, 0.5f - half.y },
    { half.x - 0.5f, half.y - 0.5f }, { 0.5f - half.x, half.y - 0.5f } };
  int n = 4;
  const glm::vec3 p[3] = { a - c.eye, b - c.eye, cc - c.eye };
  for (int e = 0; e < 3 && n > 0; ++e)
  {
    const glm::vec3& pa = p[e];
    const glm::vec3& pb = p[e == 2 ? 0 : e + 1];
    // Formed as edgeSide forms its side (from one end, with the edge vector), so that
    // its rounding scales with the edge's length, as the slack below assumes.
    const glm::vec3 m = glm::cross(pa, pb - pa);
    const float A = c.pixelSize * glm::dot(m, c.right), B = c.pixelSize * glm::dot(m, c.up);
    const float C = glm::dot(m, c.forward);
    const float slack = 64.0f * FLT_EPSILON * dMax * math::max(glm::length(pa), glm::length(pb)) * glm::length(pb - pa);
    glm::vec2 out[kMaxVerts];
    int k = 0;
    float s0 = A * poly[n - 1].x + B * poly[n - 1].y + C - slack;
    for (int v = 0; v < n; ++v)
    {
      const glm::vec2 q0 = poly[v == 0 ? n - 1 : v - 1], q1 = poly[v];
      const float s1 = A * q1.x + B * q1.y + C - slack;
      // Keep s <= 0; where the sign changes, the crossing (the denominator does not cancel).
      if ((s0 <= 0.0f) != (s1 <= 0.0f) && k < kMaxVerts)
        out[k++] = q0 + (s0 / (s0 - s1)) * (q1 - q0);
      if (s1 <= 0.0f && k < kMaxVerts)
        out[k++] = q1;
      s0 = s1;
    }
    n = k;
    for (int v = 0; v < n; ++v)
      poly[v] = out[v];
  }
  if (n == 0)
    return false;
  lo = glm::vec2(1e30f);
  hi = glm::vec2(-1e30f);
  for (int v = 0; v < n; ++v)
  {
    lo = glm::min(lo, poly[v] + half);
    hi = glm::max(hi, poly[v] + half);
  }
  return true;
}

} // namespace vfray
