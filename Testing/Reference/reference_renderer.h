// VF-Ray's independent float64 reference renderer. It shares no code with the main
// renderer and uses no mesh connectivity: each pixel's ray is clipped against every tet
// binned to its screen tile, the segments are sorted along the ray, and the
// emission-absorption model is integrated with adaptive Gauss-Legendre quadrature.
//
// Semantics: VTK camera (pixel centres, row 0 at the bottom; perspective rays start at
// the eye, parallel rays on the plane through the camera position, t >= 0 only);
// piecewise-linear colour and opacity, clamped, tau = opacity / unitDistance; scalar
// linear in each tet; zero-volume tets contribute nothing, inverted tets are valid;
// premultiplied C = int c tau T dt, alpha = 1 - T(end); where cells overlap, each point
// of the ray takes the largest scalar of the cells holding it and counts once.
#pragma once

#include "vfray/scene.h"

#include <vector>

namespace vfref
{

struct Options
{
  double tolerance = 1e-10; ///< absolute, per quadrature piece
  int numThreads = 0;       ///< 0: OpenMP default
};

struct Image
{
  int width = 0, height = 0;
  std::vector<double> rgba;  ///< 4 per pixel, premultiplied, row 0 at the bottom, index 4 * (j * W + i)
  std::vector<double> depth; ///< t of the first non-empty segment, +infinity where none
  std::vector<int> segments; ///< number of tet segments of positive length per pixel
  /// Per pixel, the segments that begin before those sorted ahead of them end: where
  /// cells overlap along the ray, and the scalar is the largest of theirs (above).
  std::vector<int> overlaps;
};

/// farT (W * H values, or nullptr): per-pixel t where integration stops (opaque
/// geometry). Throws std::invalid_argument for invalid input.
Image render(const vfray::Scene& scene, const Options& opt = {}, const std::vector<double>* farT = nullptr);

/// Errors between two premultiplied RGBA images of the same size (4 values per pixel):
/// over RGB only and over RGBA.
struct ImageError
{
  double rmseRGB, maxRGB, rmseRGBA, maxRGBA;
};
/// a: reference, b: float image. Throws std::invalid_argument when the sizes differ.
ImageError compare(const std::vector<double>& a, const std::vector<float>& b);

} // namespace vfref
