// Tetrahedra of the reference renderer, each on its own (no connectivity): four face
// planes for Cyrus-Beck clipping of a ray, and the point scalars for barycentric
// interpolation.
#pragma once

#include "ref_vec.h"

#include "vfray/layout.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vfref
{

/// Face k is the one opposite vertex k. Its plane is computed from its three point ids
/// in ascending order, so two tets sharing the face get the same plane up to an exact
/// sign flip and therefore agree bit for bit on where a ray crosses it. The normal
/// points away from vertex k: inside the tet, dot(n_k, x - p0_k) <= 0 for every k.
struct TetGeom
{
  Vec3 n[4];
  Vec3 p0[4];
  double invH[4]; ///< 1 / dot(n_k, vertex_k - p0_k): barycentric k = dot(n_k, x - p0_k) * invH_k
  double s[4];    ///< point scalars
};

struct TetSet
{
  std::vector<TetGeom> geom;
  std::vector<uint32_t> source; ///< index of each kept tet in the input mesh
  std::size_t numZeroVolume = 0;
};

/// |6 V| below this times the longest edge cubed makes a tet zero-volume (skipped).
constexpr double kZeroVolumeRelative = 1e-10;

/// Keeps every tet of non-zero volume, whichever its orientation. Throws
/// std::invalid_argument for out-of-range ids, NaN or infinite points or scalars, or
/// arrays of inconsistent sizes.
TetSet prepareTets(const vfray::HostMesh& mesh);

/// A ray's part inside a tet, with the scalar at both ends.
struct Segment
{
  double tIn, tOut;
  double sIn, sOut;
  uint32_t tet; ///< index in the TetSet (ties broken by it, for determinism)
};

/// Clips origin + t dir, t in [tMin, tMax], against the closed tet. Returns true and
/// fills seg (not seg.tet) when the part inside has positive length.
bool clipRay(const TetGeom& g, const Vec3& origin, const Vec3& dir, double tMin, double tMax, Segment& seg);

} // namespace vfref
