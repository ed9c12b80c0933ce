// A compact encoding of the layout's topology, 16 B a tet instead of tetList's and
// conTet's 32: the XOR of the tet's four vertex ids (and its zero-volume flag, in the
// bit the XOR never uses) and four 24-bit differences
// between each neighbour's index and the tet's own, with an escape table for the
// neighbours farther away. A ray entering a tet carries its entry face's three vertex
// ids, so the fourth is the XOR with them; the slot of a face is the rank of its
// opposite vertex among the tet's four ids. Measured sizes: vfray-encoding
// (Testing/Benchmarks/README.md#vfray-encoding). buildLayout builds it beside tetList and
// conTet (Layout::compact), the backends hold it on the device in their place, and
// CompactFetch (traverse.h) reads it for traversal.
#pragma once

#include "vfray/config.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace vfray
{

/// The 24-bit field values that are not differences.
constexpr int32_t kDeltaBoundary = -(1 << 23); ///< no neighbour: a boundary face
constexpr int32_t kDeltaFar = -(1 << 23) + 1;  ///< in the escape table
/// The largest difference a field holds, and its negative the smallest: the two lowest
/// 24-bit values are taken by the markers above.
constexpr int64_t kMaxDelta = (int64_t(1) << 23) - 2;
/// Returned by CompactView::neighbour for a boundary face.
constexpr uint64_t kNoNeighbour = ~uint64_t(0);
/// Set in a record's x where the tet has zero volume: vertex ids are below 2^31, so
/// their XOR never has this bit, and the flag costs no bitset.
constexpr uint32_t kZeroVolumeBit = 0x80000000u;

/// The XOR of the tet's four vertex ids, from its record.
VFRAY_HD_INLINE int xorOfIds(const glm::uvec4& record)
{
  return int(record.x & ~kZeroVolumeBit);
}

/// Field `slot` (0 to 3) of a tet's three words of differences, sign-extended.
VFRAY_HD_INLINE int32_t deltaField(const glm::uvec4& c, int slot)
{
  const uint32_t bits = slot == 0 ? c.y & 0xffffffu
    : slot == 1                   ? (c.y >> 24) | ((c.z & 0xffffu) << 8)
    : slot == 2                   ? (c.z >> 16) | ((c.w & 0xffu) << 16)
                                  : c.w >> 8;
  return int32_t(bits << 8) >> 8;
}

/// Sets field `slot` to `value` (a difference within kMaxDelta, kDeltaBoundary or
/// kDeltaFar).
inline void setDeltaField(glm::uvec4& c, int slot, int32_t value)
{
  const uint32_t bits = uint32_t(value) & 0xffffffu;
  if (slot == 0)
    c.y = (c.y & 0xff000000u) | bits;
  else if (slot == 1)
  {
    c.y = (c.y & 0x00ffffffu) | (bits << 24);
    c.z = (c.z & 0xffff0000u) | (bits >> 8);
  }
  else if (slot == 2)
  {
    c.z = (c.z & 0x0000ffffu) | (bits << 16);
    c.w = (c.w & 0xffffff00u) | (bits >> 16);
  }
  else
    c.w = (c.w & 0x000000ffu) | (bits << 8);
}

/// Slots of four distinct vertex ids: rank[k] is the rank of ids[k] among them.
VFRAY_HD_INLINE void vertexRanks(const int ids[4], int rank[4])
{
  VFRAY_UNROLL
  for (int k = 0; k < 4; ++k)
  {
    int r = 0;
    VFRAY_UNROLL
    for (int q = 0; q < 4; ++q)
      r += ids[q] < ids[k] ? 1 : 0;
    rank[k] = r;
  }
}

/// The neighbours too far for a field: (tet * 4 + slot, neighbour) pairs by slot.
struct EscapeTable
{
  const uint64_t* slots = nullptr; ///< ascending, distinct
  const uint64_t* tets = nullptr;  ///< the neighbour of each
  uint64_t count = 0;

  /// The neighbour escaped at `key`, which must be in the table.
  VFRAY_HD_INLINE uint64_t find(uint64_t key) const
  {
    uint64_t lo = 0, hi = count;
    while (hi - lo > 1)
    {
      const uint64_t mid = lo + (hi - lo) / 2;
      if (slots[mid] <= key)
        lo = mid;
      else
        hi = mid;
    }
    return tets[lo];
  }
};

/// The neighbour of tet `tet`, whose record is `record`, across the face of slot
/// `slot`; kNoNeighbour at the boundary. Indices are 64-bit: a mesh may pass 2^32 tets.
VFRAY_HD_INLINE uint64_t neighbourOf(const glm::uvec4& record, uint64_t tet, int slot, const EscapeTable& escapes)
{
  const int32_t d = deltaField(record, slot);
  if (d == kDeltaBoundary)
    return kNoNeighbour;
  if (d != kDeltaFar)
    return uint64_t(int64_t(tet) + d);
  return escapes.find(tet * 4 + uint64_t(slot));
}

/// A boundary face as a ray's entry needs it without tetList: its vertex ids wound
/// outward, and its tet (16 B, where extFaces' 4 B needed the tet's 16 B record).
struct BoundaryFace
{
  int v[3];
  uint32_t tet;
};
static_assert(sizeof(BoundaryFace) == 16);

/// Trivially copyable view of a CompactTopology (host or device pointers).
struct CompactView
{
  const glm::uvec4* tets = nullptr; ///< x: XOR of the vertex ids and kZeroVolumeBit; y, z, w: the fields
  EscapeTable escapes;
  const BoundaryFace* boundary = nullptr; ///< in extFaces' order
  uint32_t numBoundary = 0;

  VFRAY_HD_INLINE uint64_t neighbour(uint64_t tet, int slot) const
  {
    return neighbourOf(tets[tet], tet, slot, escapes);
  }
};
static_assert(std::is_trivially_copyable_v<CompactView>);

/// The encoded topology on the host.
struct CompactTopology
{
  std::vector<glm::uvec4> tets;
  std::vector<uint64_t> escapeSlots;
  std::vector<uint64_t> escapeTets;
  std::vector<BoundaryFace> boundary;

  std::size_t bytes() const
  {
    return tets.size() * sizeof(glm::uvec4) + (escapeSlots.size() + escapeTets.size()) * sizeof(uint64_t) +
      boundary.size() * sizeof(BoundaryFace);
  }
  CompactView view() const
  {
    return { tets.data(), { escapeSlots.data(), escapeTets.data(), escapeSlots.size() }, boundary.data(),
      uint32_t(boundary.size()) };
  }
};

struct Layout;

/// Encodes the layout's tetList, conTet and extFaces. Differences beyond maxDelta (at most
/// kMaxDelta; smaller in tests, to fill the escape table) are escaped.
CompactTopology buildCompactTopology(const Layout& layout, int64_t maxDelta = kMaxDelta);

} // namespace vfray
