// Integration of one ray segment inside a tet: the scalar runs linearly from s0 to s1
// over the length, so the segment is split where it crosses transfer-function nodes;
// each piece then has linear colour and attenuation, integrated as the mode says
// (integration_mode.h): the closed form of psi.h, the mean values, or the Psi table.
#pragma once

#include "vfray/integration_mode.h"
#include "vfray/psi.h"
#include "vfray/psi_table.h"
#include "vfray/transfer_function.h"

namespace vfray
{

/// Compensated (Kahan) addition: a ray may add a million tiny contributions, whose
/// rounding would otherwise pile up in one direction.
/// Real: float, or a SIMD vector of floats (the OpenMP backend's packets).
template <typename Real>
VFRAY_HD_INLINE void kahanAdd(Real& sum, Real& comp, Real x)
{
  const Real y = x - comp;
  const Real t = sum + y;
  comp = (t - sum) - y;
  sum = t;
}

/// Premultiplied colour and opacity accumulated front to back along a ray. Opacity
/// rather than transmittance is kept so a nearly transparent ray keeps its relative
/// precision; both sums are compensated.
struct RayAccum
{
  glm::vec3 color{ 0.0f };
  float alpha = 0.0f;
  glm::vec3 colorComp{ 0.0f };
  float alphaComp = 0.0f;

  /// Never below 0: the compensated sum can leave alpha an ulp above 1.
  VFRAY_HD float transmittance() const { return math::max(1.0f - alpha, 0.0f); }

  /// The premultiplied colour and the opacity, which rounding keeps from exceeding 1.
  VFRAY_HD glm::vec4 rgba() const { return glm::vec4(color, math::min(alpha, 1.0f)); }

  /// Composites a segment of colour c and opacity a behind what is accumulated.
  VFRAY_HD void add(const glm::vec3& c, float a)
  {
    const float t = transmittance();
    kahanAdd(color.x, colorComp.x, t * c.x);
    kahanAdd(color.y, colorComp.y, t * c.y);
    kahanAdd(color.z, colorComp.z, t * c.z);
    kahanAdd(alpha, alphaComp, t * a);
  }
};

/// Colour and attenuation at scalar x in piece k (see TFView::pieceOf).
VFRAY_HD_INLINE void evalPiece(const TFView& tf, int k, float x, glm::vec3& color, float& tau)
{
  const TFNode& lo = tf.nodes[k];
  const TFNode& hi = tf.nodes[k + 1];
  const float w = math::clamp((x - lo.s) * lo.invWidth, 0.0f, 1.0f);
  color = lo.color + w * (hi.color - lo.color);
  tau = lo.tau + w * (hi.tau - lo.tau);
}

/// Averaged: the piece's mean colour (c_f + c_b) / 2 and mean attenuation, so the
/// opacity 1 - exp(-(a + b) / 2) is the exact one (the mean of a linear attenuation is
/// its integral; computed as Exact does) and each colour weighs half of it. Extremes as
/// pieceWeights.
VFRAY_HD_INLINE PieceWeights<float> averagedWeights(float a, float b)
{
  if (!(a >= 0.0f) || !(b >= 0.0f))
    return { 0.0f, 0.0f, 1.0f, 0.0f };
  const float h = 0.5f * (a + b);
  if (h < math::Limits<float>::smallDepth)
  {
    const float opacity = smallDepthOpacity(h);
    return { 0.5f * opacity, 0.5f * opacity, 1.0f - opacity, opacity };
  }
  const float opacity = -math::expm1(-h);
  return { 0.5f * opacity, 0.5f * opacity, math::exp(-h), opacity };
}

/// Weights of one piece of front and back depths a, b in mode M.
template <IntegrationMode M>
VFRAY_HD_INLINE PieceWeights<float> modeWeights(const PsiTableView& psi, float a, float b)
{
  if constexpr (M == IntegrationMode::Averaged)
    return averagedWeights(a, b);
  else if constexpr (M == IntegrationMode::PsiTable)
    return psiTableWeights(psi, a, b);
  else
    return pieceWeights(a, b);
}

/// Composites the segment (scalar s0 at its front, s1 at its back, given length) onto
/// acc in mode M (`psi` is read by PsiTable only). Pieces are visited in increasing
/// scalar: front to back when s1 > s0, back to front otherwise, with the matching
/// compositing order. `piece` carries the piece of the last segment from call to call
/// (any value to start). With skipClear, a segment whose scalars meet only zero
/// attenuation (TFView::clearFrom) returns after the piece lookup: every piece of it
/// would add nothing.
template <IntegrationMode M>
VFRAY_HD_INLINE void integrateSegment(const TFView& tf, const PsiTableView& psi, float s0, float s1, float length,
  RayAccum& acc, int& piece, bool skipClear = true)
{
  if (!(length > 0.0f))
    return;
  const bool ascending = s1 > s0;
  const float lo = ascending ? s0 : s1;
  const float hi = ascending ? s1 : s0;
  const float span = hi - lo;

  int k = tf.firstPiece(lo, piece);
  piece = k;
  if (skipClear && tf.clearFrom(k, hi))
    return;
  if (!(tf.nodes[k + 1].s < hi))
  {
    // The common case: one piece holds the whole segment.
    glm::vec3 c0, c1;
    float t0, t1;
    evalPiece(tf, k, s0, c0, t0);
    evalPiece(tf, k, s1, c1, t1);
    if (t0 > 0.0f || t1 > 0.0f)
    {
      const PieceWeights<float> w = modeWeights<M>(psi, t0 * length, t1 * length);
      acc.add(w.front * c0 + w.back * c1, w.opacity);
    }
    return;
  }

  glm::vec3 segColor(0.0f);
  float segT = 1.0f, segAlpha = 0.0f;
  float sa = lo;
  for (;;)
  {
    // At a step several nodes share one scalar: move to the last (the right limit).
    while (!(tf.nodes[k + 1].s > sa))
      ++k;
    const bool last = !(tf.nodes[k + 1].s < hi);
    const float sb = last ? hi : tf.nodes[k + 1].s;
    glm::vec3 ca, cb;
    float ta, tb;
    evalPiece(tf, k, sa, ca, ta);
    evalPiece(tf, k, sb, cb, tb);
    if (ta > 0.0f || tb > 0.0f)
    {
      const float d = span > 0.0f ? length * ((sb - sa) / span) : length;
      // Travel order: ascending runs sa -> sb, descending sb -> sa.
      const PieceWeights<float> w =
        ascending ? modeWeights<M>(psi, ta * d, tb * d) : modeWeights<M>(psi, tb * d, ta * d);
      const glm::vec3 c = ascending ? w.front * ca + w.back * cb : w.front * cb + w.back * ca;
      if (ascending)
        segColor += segT * c;
      else
        segColor = c + w.transmittance * segColor;
      segAlpha += segT * w.opacity;
      segT *= w.transmittance;
    }
    if (last)
      break;
    sa = sb;
    ++k;
  }
  acc.add(segColor, segAlpha);
}

} // namespace vfray
