// A compact encoding of the layout's topology: per tet, the XOR of its four vertex ids
// (and its zero-volume flag, in the bit the XOR never uses) and four differences between
// each neighbour's index and the tet's own, 24 bits each in a 16 B record or, where the
// tets keep so local an order that nearly every neighbour is that close, 16 bits each in
// a 12 B record (the layout's width, RecordWidth), with an escape table for the
// neighbours farther away. A ray entering a tet carries its entry face's three vertex
// ids, so the fourth is the XOR with them; the slot of a face is the rank of its
// opposite vertex among the tet's four ids. Measured sizes: vfray-encoding
// (Testing/Benchmarks/README.md#vfray-encoding). buildLayout builds it beside tetList and
// conTet (Layout::compact), the backends hold it on the device in their place, and
// CompactFetch (traverse.h) reads it for traversal.
#pragma once

#include "vfray/config.h"
#include "vfray/default_init.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace vfray
{

/// Field values that are not differences (as deltaField gives them, whatever the width).
constexpr int32_t kDeltaBoundary = -(1 << 23); ///< no neighbour: a boundary face
constexpr int32_t kDeltaFar = -(1 << 23) + 1;  ///< in the escape table
/// The largest difference a 24-bit field holds, and its negative the smallest: the two
/// lowest 24-bit values are taken by the markers above.
constexpr int64_t kMaxDelta = (int64_t(1) << 23) - 2;
/// The same for a 16-bit field (a narrow record's).
constexpr int64_t kMaxNarrowDelta = (int64_t(1) << 15) - 2;
/// Whether a neighbour `delta` tets away fits a field of differences up to maxDelta
/// (else it is escaped).
constexpr bool withinDelta(int64_t delta, int64_t maxDelta)
{
  return delta >= -maxDelta && delta <= maxDelta;
}
/// Returned by CompactView::neighbour for a boundary face.
constexpr uint64_t kNoNeighbour = ~uint64_t(0);
/// Set in a record's x where the tet has zero volume: vertex ids are below 2^31, so
/// their XOR never has this bit, and the flag costs no bitset.
constexpr uint32_t kZeroVolumeBit = 0x80000000u;

/// A layout's record width. Narrow records (12 B: x and four 16-bit fields in y and z)
/// are chosen where they make the topology smaller and escape at most one neighbour
/// reference in kNarrowEscapeShare: a lookup in the escape table is a bisection of
/// dependent loads, which steps into it must wait for. Wide records (16 B: four 24-bit
/// fields in y, z and w) everywhere else.
enum class RecordWidth
{
  Auto,
  Narrow,
  Wide,
};
constexpr uint64_t kNarrowEscapeShare = 1024;

/// The XOR of the tet's four vertex ids, from its record.
VFRAY_HD_INLINE int xorOfIds(const glm::uvec4& record)
{
  return int(record.x & ~kZeroVolumeBit);
}

/// Field `slot` (0 to 3) of a record's differences, sign-extended, with the markers as
/// kDeltaBoundary and kDeltaFar. A narrow record's w is unused.
VFRAY_HD_INLINE int32_t deltaField(const glm::uvec4& c, int slot, bool narrow)
{
  if (narrow)
  {
    const uint32_t word = slot < 2 ? c.y : c.z;
    const int32_t v = int32_t(((slot & 1) ? word >> 16 : word & 0xffffu) << 16) >> 16;
    return v == -(1 << 15) ? kDeltaBoundary : v == -(1 << 15) + 1 ? kDeltaFar : v;
  }
  const uint32_t bits = slot == 0 ? c.y & 0xffffffu
    : slot == 1                   ? (c.y >> 24) | ((c.z & 0xffffu) << 8)
    : slot == 2                   ? (c.z >> 16) | ((c.w & 0xffu) << 16)
                                  : c.w >> 8;
  return int32_t(bits << 8) >> 8;
}

/// Sets field `slot` to `value` (a difference within kMaxDelta, or kMaxNarrowDelta for a
/// narrow record, kDeltaBoundary or kDeltaFar).
inline void setDeltaField(glm::uvec4& c, int slot, int32_t value, bool narrow)
{
  if (narrow)
  {
    const int32_t v = value == kDeltaBoundary ? -(1 << 15) : value == kDeltaFar ? -(1 << 15) + 1 : value;
    const uint32_t bits = uint32_t(v) & 0xffffu;
    uint32_t& word = slot < 2 ? c.y : c.z;
    word = (slot & 1) ? (word & 0x0000ffffu) | (bits << 16) : (word & 0xffff0000u) | bits;
    return;
  }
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

/// The neighbour of tet `tet`, whose record (`narrow` or not) is `record`, across the
/// face of slot `slot`; kNoNeighbour at the boundary. Indices are 64-bit: a mesh may pass
/// 2^32 tets.
VFRAY_HD_INLINE uint64_t neighbourOf(
  const glm::uvec4& record, uint64_t tet, int slot, const EscapeTable& escapes, bool narrow)
{
  const int32_t d = deltaField(record, slot, narrow);
  if (d == kDeltaBoundary)
    return kNoNeighbour;
  if (d != kDeltaFar)
    return uint64_t(int64_t(tet) + d);
  return escapes.find(tet * 4 + uint64_t(slot));
}

/// A boundary face as a ray's entry needs it without tetList: its vertex ids wound
/// outward, and its tet (16 B, where extFaces' 8 B need the tet's 16 B record).
struct BoundaryFace
{
  int v[3];
  uint32_t tet;
};
static_assert(sizeof(BoundaryFace) == 16);

/// Trivially copyable view of a CompactTopology (host or device pointers).
struct CompactView
{
  /// The records, 3 words a tet where narrow, else 4: x, the XOR of the vertex ids and
  /// kZeroVolumeBit; then the fields.
  const uint32_t* words = nullptr;
  bool narrow = false;
  EscapeTable escapes;
  const BoundaryFace* boundary = nullptr; ///< in extFaces' order
  uint32_t numBoundary = 0;

  /// Tet t's record (a narrow record's w is 0).
  VFRAY_HD_INLINE glm::uvec4 record(uint64_t t) const
  {
    if (narrow)
    {
      const uint32_t* w = words + 3 * t;
      return { w[0], w[1], w[2], 0u };
    }
    return reinterpret_cast<const glm::uvec4*>(words)[t];
  }
  VFRAY_HD_INLINE bool zeroVolume(uint64_t t) const { return (words[(narrow ? 3 : 4) * t] & kZeroVolumeBit) != 0; }
  VFRAY_HD_INLINE uint64_t neighbour(uint64_t tet, int slot) const
  {
    return neighbourOf(record(tet), tet, slot, escapes, narrow);
  }
};
static_assert(std::is_trivially_copyable_v<CompactView>);

/// The encoded topology on the host.
struct CompactTopology
{
  DefaultInitVector<uint32_t> words; ///< 3 (narrow) or 4 a tet
  bool narrow = false;
  std::vector<uint64_t> escapeSlots;
  std::vector<uint64_t> escapeTets;
  std::vector<BoundaryFace> boundary;

  std::size_t wordsPerTet() const { return narrow ? 3 : 4; }
  std::size_t numTets() const { return words.size() / wordsPerTet(); }
  /// Sizes the records for n tets, zeroed.
  void resize(std::size_t n, bool narrowRecords)
  {
    narrow = narrowRecords;
    words.assign(n * wordsPerTet(), 0u);
  }
  /// Sizes the records for n tets, unset: for a build that sets every one (setRecord).
  void resizeUnset(std::size_t n, bool narrowRecords)
  {
    narrow = narrowRecords;
    words.resize(n * wordsPerTet());
  }
  void setRecord(std::size_t t, const glm::uvec4& r)
  {
    uint32_t* w = words.data() + wordsPerTet() * t;
    w[0] = r.x;
    w[1] = r.y;
    w[2] = r.z;
    if (!narrow)
      w[3] = r.w;
  }
  glm::uvec4 record(std::size_t t) const { return view().record(t); }
  std::size_t bytes() const
  {
    return words.size() * sizeof(uint32_t) + (escapeSlots.size() + escapeTets.size()) * sizeof(uint64_t) +
      boundary.size() * sizeof(BoundaryFace);
  }
  CompactView view() const
  {
    return { words.data(), narrow, { escapeSlots.data(), escapeTets.data(), escapeSlots.size() }, boundary.data(),
      uint32_t(boundary.size()) };
  }
};

struct Layout;

/// Auto's choice of width for numTets tets with `refs` neighbour references, narrowFar
/// of them beyond kMaxNarrowDelta and wideFar beyond kMaxDelta: narrow where its escapes
/// are few enough and it comes out smaller.
bool narrowRecordsPay(std::size_t numTets, std::size_t refs, std::size_t narrowFar, std::size_t wideFar);

/// Encodes the layout's tetList, conTet and extFaces in records of `width` (Auto: as
/// RecordWidth says). Differences beyond maxDelta (capped at the width's largest; smaller
/// in tests, to fill the escape table) are escaped.
CompactTopology buildCompactTopology(
  const Layout& layout, int64_t maxDelta = kMaxDelta, RecordWidth width = RecordWidth::Auto);

} // namespace vfray
