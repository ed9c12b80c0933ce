// The paper's computedFaces buffer (§4.4), for its face schedule: a small per-thread
// table of what traversal steps read of the tets they enter. A thread traces nearby
// pixels of one visible face one after the other; their rays cross mostly the same
// tets, so the second ray reads them from the table rather than from the topology. The
// slot is the entry face's centroid depth along the ray, mapped linearly over the
// volume's depth range, as in the paper; the tet id and the entry face's opposite
// vertex in the slot tell a hit from a collision.
#pragma once

#include "vfray/traverse.h"

namespace vfray
{

/// Slots per thread of the face schedule's cache, on every backend.
constexpr int kFaceCacheSlots = 32;

template <int N>
struct FaceCache
{
  static_assert(N > 0);
  uint32_t key[N];
  int vertex[N];        ///< id of the cached vertex not on the entry face
  glm::uvec4 record[N]; ///< the tet's compact record
  glm::vec4 vd[N];
  float tLo = 0.0f;
  float scale = 0.0f;
  CompactFetch read; ///< the tet of the current step, from the table or the topology

  VFRAY_HD void clear()
  {
    for (int k = 0; k < N; ++k)
      key[k] = 0xffffffffu;
  }

  /// Maps depths along ray r over the sphere (centre, radius) holding the volume.
  VFRAY_HD void setRange(const RayFrame& r, const glm::vec3& centre, float radius)
  {
    tLo = glm::dot(centre - r.origin, r.dir) - radius;
    scale = radius > 0.0f ? float(N) / (2.0f * radius) : 0.0f;
  }

  VFRAY_HD_INLINE void operator()(const MeshView& m, uint32_t tet, const CrossFace& F, int& d, glm::vec4& vdOut)
  {
    const float centroid = (F.t[0] + F.t[1] + F.t[2]) * (1.0f / 3.0f);
    const float u = (centroid - tLo) * scale;
    const int slot = !(u > 0.0f) ? 0 : u >= float(N - 1) ? N - 1 : int(u);
    if (key[slot] == tet)
    {
      d = xorOfIds(record[slot]) ^ F.id[0] ^ F.id[1] ^ F.id[2];
      if (vertex[slot] == d)
      {
        read.set(tet, record[slot], F, d); // the vertex as cached
        vdOut = vd[slot];
        return;
      }
      read.read(m, tet, record[slot], F, d, vdOut);
    }
    else
    {
      read(m, tet, F, d, vdOut);
      key[slot] = tet;
      record[slot] = read.record;
    }
    vertex[slot] = d;
    vd[slot] = vdOut;
  }

  VFRAY_HD_INLINE void enter(const MeshView& m, uint32_t tet, const glm::ivec4& tv) { read.enter(m, tet, tv); }
  VFRAY_HD_INLINE uint32_t next(const MeshView& m, int omitted) const { return read.next(m, omitted); }
};

/// The compact topology read directly, with the cache's interface: the face schedule
/// without the computedFaces cache.
struct NoFaceCache : CompactFetch
{
  VFRAY_HD void clear() {}
  VFRAY_HD void setRange(const RayFrame&, const glm::vec3&, float) {}
};

} // namespace vfray
