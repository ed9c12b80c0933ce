// Emission-absorption quadrature of the reference renderer. A stretch of ray where the
// scalar is linear in t is split where the scalar crosses a transfer-function
// breakpoint; on each piece the attenuation is linear in t, so the optical depth is
// integrated in closed form, and the emission c tau exp(-depth) with composite
// Gauss-Legendre, doubling the sub-intervals until two estimates agree.
#pragma once

#include "ref_transfer.h"

namespace vfref
{

/// Front-to-back state of one ray.
struct RayAccum
{
  double rgb[3] = { 0.0, 0.0, 0.0 }; ///< premultiplied colour so far
  double depth = 0.0;                ///< optical depth so far (transmittance exp(-depth))
};

constexpr int kGaussPoints = 8;
constexpr int kMaxSubintervals = 1 << 14;

/// Nodes on [-1, 1] and weights of the kGaussPoints-point Gauss-Legendre rule.
struct GaussRule
{
  double x[kGaussPoints];
  double w[kGaussPoints];
};
const GaussRule& gaussLegendre();

/// Composites a stretch of the given length, scalar linear from sA to sB, onto acc.
/// tolerance: absolute, on each piece's colour.
void integrateStretch(const TransferEval& tf, double sA, double sB, double length, double tolerance, RayAccum& acc);

} // namespace vfref
