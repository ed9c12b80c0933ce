// Moreland and Angel's partial pre-integration (2004): the front weight 1 - Psi(a, b)
// of psi.h tabulated once, in float64, over both optical depths, and interpolated
// bilinearly. The opacity 1 - exp(-(a + b) / 2) is computed, not tabulated.
//
// Each depth t in [0, inf] is mapped to g in [0, 1] by t = g / (1 - g)^2. Moreland and
// Angel's t = g / (1 - g) leaves Psi ~ sqrt(pi / 2b) ~ sqrt(1 - g) along the edge of
// large b, whose interpolation error is 0.3 sqrt(1 / n) (0.013 at n = 512, measured);
// with the square, Psi is linear in 1 - g there and the error is 50 times smaller. Near
// 0, g ~ t, so Psi stays linear in g; below (a + b) / 2 = 0.05 the table is not read.
#pragma once

#include "vfray/math.h"
#include "vfray/psi.h"

#include <type_traits>
#include <vector>

namespace vfray
{

/// The table as per-ray code reads it: (n + 1) x (n + 1) values of 1 - Psi, row i for
/// the front depth at g = i / n, column j for the back depth.
struct PsiTableView
{
  const float* front = nullptr;
  int n = 0;
};
static_assert(std::is_trivially_copyable_v<PsiTableView>);

/// Cells per axis of the table.
constexpr int kPsiTableCells = 512;
/// The error in 1 - Psi, measured (test_integrate) and documented: at most
/// kPsiTableMaxError times the opacity 1 - exp(-(a + b) / 2). A piece's colour is off by
/// |c_b - c_f| times as much.
constexpr double kPsiTableMaxError = 2.5e-4;

/// g(t), the inverse of t = g / (1 - g)^2, rationalised so tiny t keep their relative
/// precision; beyond 1e12, 1 - 1 / sqrt(t) (exact to float rounding), so huge and
/// infinite t give 1 without overflow.
template <typename Real>
VFRAY_HD_INLINE Real psiTableCoordinate(Real t)
{
  if (!(t < Real(1e12)))
    return Real(1) - Real(1) / math::sqrt(t);
  return Real(2) * t / ((Real(2) * t + Real(1)) + math::sqrt(Real(4) * t + Real(1)));
}

/// Weights of one piece from the table. a, b >= 0 (NaN or negative: nothing, as
/// pieceWeights). Below (a + b) / 2 = Limits::smallDepth Exact's series is used: it is
/// exact and cheaper than a lookup. Indices are clamped to the table, so no depth reads
/// outside it.
VFRAY_HD_INLINE PieceWeights<float> psiTableWeights(const PsiTableView& T, float a, float b)
{
  if (!(a >= 0.0f) || !(b >= 0.0f))
    return { 0.0f, 0.0f, 1.0f, 0.0f };
  const float h = 0.5f * (a + b);
  if (h < math::Limits<float>::smallDepth)
    return smallDepthWeights(h, 0.5f * (b - a));
  const float opacity = -math::expm1(-h);
  const float n = float(T.n);
  const float x = psiTableCoordinate(a) * n, y = psiTableCoordinate(b) * n;
  const int i = math::min(int(x), T.n - 1), j = math::min(int(y), T.n - 1);
  const float fx = x - float(i), fy = y - float(j);
  const float* r0 = T.front + i * (T.n + 1) + j;
  const float* r1 = r0 + (T.n + 1);
  const float f = (1.0f - fx) * ((1.0f - fy) * r0[0] + fy * r0[1]) + fx * ((1.0f - fy) * r1[0] + fy * r1[1]);
  const float front = math::clamp(f, 0.0f, opacity);
  return { front, opacity - front, math::exp(-h), opacity };
}

/// The host table ((kPsiTableCells + 1)^2 values), built on first use from
/// pieceWeights<double> and kept for the process.
const std::vector<float>& psiTable();
inline PsiTableView psiTableView()
{
  return { psiTable().data(), kPsiTableCells };
}

} // namespace vfray
