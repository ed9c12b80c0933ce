#include "vfray/compact_topology.h"
#include "parallel_errors.h"
#include "vfray/error.h"
#include "vfray/layout.h"

#include <omp.h>

#include <algorithm>
#include <string>
#include <utility>

namespace vfray
{

namespace
{
/// The neighbour across the face opposite local vertex i of tet t, or -1.
int64_t neighbourAcross(const Layout& layout, std::size_t t, int i)
{
  // The face opposite local vertex i is local face (i + 1) & 3 (traverse.h).
  const uint32_t nb = component(layout.conTet[t], (i + 1) & 3);
  return nb == kNoTet ? -1 : int64_t(nb);
}

/// Auto's choice: narrow where its escapes are few enough and it comes out smaller.
bool narrowRecords(const Layout& layout, int64_t maxDelta)
{
  const std::size_t n = layout.tetList.size();
  const int64_t narrowMax = std::min(maxDelta, kMaxNarrowDelta), wideMax = std::min(maxDelta, kMaxDelta);
  std::size_t refs = 0, narrowFar = 0, wideFar = 0;
#pragma omp parallel for reduction(+ : refs, narrowFar, wideFar) schedule(static)
  for (std::ptrdiff_t ti = 0; ti < std::ptrdiff_t(n); ++ti)
    for (int i = 0; i < 4; ++i)
    {
      const int64_t nb = neighbourAcross(layout, std::size_t(ti), i);
      if (nb < 0)
        continue;
      const int64_t d = nb - int64_t(ti);
      ++refs;
      narrowFar += withinDelta(d, narrowMax) ? 0 : 1;
      wideFar += withinDelta(d, wideMax) ? 0 : 1;
    }
  return narrowRecordsPay(n, refs, narrowFar, wideFar);
}
} // namespace

bool narrowRecordsPay(std::size_t numTets, std::size_t refs, std::size_t narrowFar, std::size_t wideFar)
{
  const double escapeBytes = 2.0 * sizeof(uint64_t);
  return narrowFar * kNarrowEscapeShare <= refs &&
    12.0 * double(numTets) + escapeBytes * double(narrowFar) < 16.0 * double(numTets) + escapeBytes * double(wideFar);
}

CompactTopology buildCompactTopology(const Layout& layout, int64_t maxDelta, RecordWidth width)
{
  if (maxDelta < 1 || maxDelta > kMaxDelta)
    throw Error("buildCompactTopology: the largest difference must be 1 to " + std::to_string(kMaxDelta) + ", not " +
      std::to_string(maxDelta));
  const std::size_t n = layout.tetList.size();
  const bool narrow = width == RecordWidth::Auto ? narrowRecords(layout, maxDelta) : width == RecordWidth::Narrow;
  if (narrow)
    maxDelta = std::min(maxDelta, kMaxNarrowDelta);
  CompactTopology c;
  c.resizeUnset(n, narrow); // the loop below sets every record
  // Escapes are rare: each thread lists its own, and they are merged and sorted after.
  std::vector<std::vector<std::pair<uint64_t, uint64_t>>> perThread(static_cast<std::size_t>(omp_get_max_threads()));
  ParallelErrors errors; // the lists grow: out of memory is an error, not an abort
  const MeshView host = layout.view();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ti = 0; ti < std::ptrdiff_t(n); ++ti)
  {
    const std::size_t t = std::size_t(ti);
    const glm::ivec4 tv = layout.tetList[t];
    const int ids[4] = { tv.x, tv.y, tv.z, tv.w };
    int rank[4];
    vertexRanks(ids, rank);
    glm::uvec4 out(
      uint32_t(tv.x ^ tv.y ^ tv.z ^ tv.w) | (host.isZeroVolume(uint32_t(t)) ? kZeroVolumeBit : 0u), 0u, 0u, 0u);
    for (int i = 0; i < 4; ++i)
    {
      const int64_t across = neighbourAcross(layout, t, i);
      int32_t field = kDeltaBoundary;
      if (across >= 0)
      {
        const uint64_t neighbour = uint64_t(across);
        const int64_t delta = across - int64_t(t);
        if (withinDelta(delta, maxDelta))
          field = int32_t(delta);
        else
        {
          field = kDeltaFar;
          errors.run([&] {
            perThread[std::size_t(omp_get_thread_num())].emplace_back(uint64_t(t) * 4 + uint64_t(rank[i]), neighbour);
          });
        }
      }
      setDeltaField(out, rank[i], field, narrow);
    }
    c.setRecord(t, out);
  }
  errors.rethrow();
  std::vector<std::pair<uint64_t, uint64_t>> escapes; // (tet * 4 + slot, neighbour)
  for (const auto& list : perThread)
    escapes.insert(escapes.end(), list.begin(), list.end());
  c.boundary.reserve(layout.extFaces.size());
  for (const uint64_t ext : layout.extFaces)
  {
    const uint32_t t = uint32_t(ext >> 2);
    const glm::ivec3 v = boundaryFaceIds(layout.tetList[t], int(ext & 3));
    c.boundary.push_back({ { v.x, v.y, v.z }, t });
  }
  // Listed in no set order: sorted by slot, for the bisection.
  std::sort(escapes.begin(), escapes.end());
  c.escapeSlots.reserve(escapes.size());
  c.escapeTets.reserve(escapes.size());
  for (const auto& [slot, neighbour] : escapes)
  {
    c.escapeSlots.push_back(slot);
    c.escapeTets.push_back(neighbour);
  }
  return c;
}

} // namespace vfray
