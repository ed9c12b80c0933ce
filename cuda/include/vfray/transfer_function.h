// Transfer function: piecewise-linear RGB and opacity over the scalar, as VTK's
// vtkColorTransferFunction and vtkPiecewiseFunction define them (clamped outside the
// control points). Attenuation = opacity / unitDistance (VTK's unstructured-grid
// convention). The table merges both functions into one sorted node list; a scalar
// where either function jumps gets two nodes (left and right limits).
#pragma once

#include "vfray/config.h"
#include "vfray/layout.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <type_traits>
#include <vector>

namespace vfray
{

struct ColorPoint
{
  float s, r, g, b;
};
struct OpacityPoint
{
  float s, a;
};

/// What the user sets.
struct TransferFunction
{
  std::vector<ColorPoint> color;
  std::vector<OpacityPoint> opacity;
  float unitDistance = 1.0f;
};

/// One node of the merged table: scalar, colour, attenuation (per unit length).
struct TFNode
{
  float s;
  glm::vec3 color;
  float tau;
  float invWidth; ///< 1 / (next node's s - s), 0 for the last node or a step
  /// A segment whose integration starts in this node's piece (see TFView::firstPiece)
  /// and ends at a scalar <= clearTo meets only zero attenuation: the start of the next
  /// piece above with nonzero attenuation (+infinity if none), -infinity when this
  /// piece's own attenuation is nonzero. Kept in the node so that it travels with the
  /// table (uploads, byte counts) and costs the lookup the integration does anyway.
  float clearTo;
};

/// Trivially copyable view of the table for per-ray code. nodes[-1] and nodes[numNodes]
/// are sentinels at -FLT_MAX and FLT_MAX with the end values and invWidth 0, so every
/// piece k in [-1, numNodes - 1] is a lerp between nodes k and k + 1, and the constant
/// extensions need no special case.
struct TFView
{
  const TFNode* nodes = nullptr;
  int numNodes = 0;

  /// Index of the last node with s <= x, or -1 below the first node: x lies in the
  /// piece between nodes k and k + 1. Binary search: tables may be long.
  VFRAY_HD int pieceOf(float x) const
  {
    int lo = -1, hi = numNodes - 1;
    while (lo < hi)
    {
      const int mid = (lo + hi + 1) >> 1;
      if (nodes[mid].s <= x)
        lo = mid;
      else
        hi = mid - 1;
    }
    return lo;
  }

  /// pieceOf(x), trying `hint` (a piece index) first: consecutive segments of a ray
  /// mostly stay in one piece.
  VFRAY_HD int pieceOf(float x, int hint) const
  {
    if (nodes[hint].s <= x && x < nodes[hint + 1].s)
      return hint;
    return pieceOf(x);
  }

  /// The first piece a segment with scalars from lo up integrates: pieceOf(lo, hint),
  /// past the zero-width pieces of a step at lo (the right limit).
  VFRAY_HD int firstPiece(float lo, int hint) const
  {
    int k = pieceOf(lo, hint);
    // Past steps at lo; the last piece (up to the upper sentinel) ends it, also for
    // lo = FLT_MAX, which the sentinel equals.
    while (k < numNodes - 1 && !(nodes[k + 1].s > lo))
      ++k;
    return k;
  }

  /// Is the attenuation zero over every piece a segment integrates whose scalars run
  /// over [lo, hi], k = firstPiece(lo)? O(1): it integrates the pieces from k up to
  /// the one holding hi, and a piece starting at hi is not one of them.
  VFRAY_HD bool clearFrom(int k, float hi) const { return hi <= nodes[k].clearTo; }
  VFRAY_HD bool clear(float lo, float hi) const { return clearFrom(firstPiece(lo, -1), hi); }
};
static_assert(std::is_trivially_copyable_v<TFView>);

/// Host owner of the merged table.
class TFTable
{
public:
  /// Throws vfray::Error when either function is empty, has a NaN, or the unit
  /// distance is not positive and finite.
  explicit TFTable(const TransferFunction& tf);

  TFView view() const { return { Nodes.data() + 1, int(Nodes.size()) - 2 }; }
  /// The nodes, without the sentinels.
  std::vector<TFNode> nodes() const { return { Nodes.begin() + 1, Nodes.end() - 1 }; }
  /// Every node with its sentinels, as view() addresses them (what a backend uploads).
  const std::vector<TFNode>& storage() const { return Nodes; }
  /// New for every table built (see Identity).
  uint64_t id() const { return Id.value(); }

private:
  std::vector<TFNode> Nodes; ///< with a sentinel at each end
  Identity Id;
};

} // namespace vfray
