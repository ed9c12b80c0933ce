// Transfer function: piecewise-linear RGB and opacity over the scalar, as VTK's
// vtkColorTransferFunction and vtkPiecewiseFunction define them (clamped outside the
// control points). Attenuation = opacity / unitDistance (VTK's unstructured-grid
// convention). The table merges both functions into one sorted node list; a scalar
// where either function jumps gets two nodes (left and right limits).
#pragma once

#include "vfray/config.h"
#include "vfray/mesh.h"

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
