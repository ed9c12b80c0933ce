#include "vfray/compact_topology.h"

#include "vfray/error.h"

#include <algorithm>
#include <string>

namespace vfray
{

CompactTopology buildCompactTopology(const Layout& layout, int64_t maxDelta)
{
  if (maxDelta < 1 || maxDelta > kMaxDelta)
    throw Error("buildCompactTopology: the largest difference must be 1 to " + std::to_string(kMaxDelta) + ", not " +
      std::to_string(maxDelta));
  const std::size_t n = layout.tetList.size();
  CompactTopology c;
  c.tets.assign(n, glm::uvec4(0u));
  for (std::size_t t = 0; t < n; ++t)
  {
    const glm::ivec4 tv = layout.tetList[t];
    const int ids[4] = { tv.x, tv.y, tv.z, tv.w };
    int rank[4];
    vertexRanks(ids, rank);
    glm::uvec4& out = c.tets[t];
    out.x = uint32_t(tv.x ^ tv.y ^ tv.z ^ tv.w);
    for (int i = 0; i < 4; ++i)
    {
      // The face opposite local vertex i is local face (i + 1) & 3 (traverse.h).
      const int code = component(layout.conTet[t], (i + 1) & 3);
      int32_t field = kDeltaBoundary;
      if (code >= 0)
      {
        const int64_t delta = int64_t(uint32_t(code) >> 2) - int64_t(t);
        if (delta >= -maxDelta && delta <= maxDelta)
          field = int32_t(delta);
        else
        {
          field = kDeltaFar;
          c.escapeSlots.push_back(uint64_t(t) * 4 + uint64_t(rank[i]));
          c.escapeTets.push_back(uint64_t(uint32_t(code) >> 2));
        }
      }
      setDeltaField(out, rank[i], field);
    }
  }
  // Slots were appended tet by tet, each tet's in the order of its local vertices: sort
  // by slot, keeping each neighbour with its slot.
  std::vector<std::size_t> order(c.escapeSlots.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  std::sort(
    order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.escapeSlots[a] < c.escapeSlots[b]; });
  std::vector<uint64_t> slots(order.size()), tets(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    slots[k] = c.escapeSlots[order[k]];
    tets[k] = c.escapeTets[order[k]];
  }
  c.escapeSlots = std::move(slots);
  c.escapeTets = std::move(tets);
  return c;
}

} // namespace vfray
