// Per-ray traversal: from an entry (a boundary face, or the tet holding the eye), walk
// through conTet, integrating each cell's segment, until the ray leaves the mesh, its
// far depth is reached, it is opaque enough to stop, or its step bound is spent.
#pragma once

#include "vfray/integrate.h"
#include "vfray/mesh.h"
#include "vfray/plucker.h"

#include <type_traits>

namespace vfray
{

struct TraceParams
{
  MeshView mesh;
  TFView tf;
  float stopAlpha = 1.0f;         ///< early termination once the opacity reaches this
  uint32_t maxSteps = 0;          ///< tet visits per ray
};
static_assert(std::is_trivially_copyable_v<TraceParams>);

struct RayState
{
  RayAccum acc;
  float tCursor = 0.0f; ///< the ray is integrated up to here; nothing before it again
  float tFar = 0.0f;    ///< opaque geometry (or infinity)
  uint32_t steps = 0;
  int piece = -1;         ///< transfer-function piece of the last segment (a search hint)
  bool done = false;      ///< nothing more to add
  bool truncated = false; ///< stopped by the step bound
};

/// Integrates the part of [t0, t1] (scalars s0, s1) not yet integrated and before tFar.
VFRAY_HD_INLINE void integrateClipped(const TraceParams& P, float t0, float s0, float t1, float s1, RayState& st)
{
  const float ta = math::max(t0, st.tCursor);
  const float tb = math::min(t1, st.tFar);
  if (tb > ta)
  {
    float sa = s0, sb = s1;
    if (ta > t0 || tb < t1)
    {
      const float inv = 1.0f / (t1 - t0);
      sa = s0 + (s1 - s0) * ((ta - t0) * inv);
      sb = s0 + (s1 - s0) * ((tb - t0) * inv);
    }
    integrateSegment(P.tf, sa, sb, tb - ta, st.acc, st.piece);
    st.tCursor = tb;
    if (st.acc.alpha >= P.stopAlpha)
      st.done = true;
  }
  if (t1 >= st.tFar)
    st.done = true;
}

/// Loads a tet's vertices relative to the ray origin.
/// Plain arrays rather than glm vectors: their indices vary at run time, and glm's
/// operator[] is a switch.
VFRAY_HD_INLINE void loadTet(const MeshView& m, const RayFrame& r, uint32_t tet, int ids[4],
  glm::vec3 p[4], float s[4])
{
  const glm::ivec4 t = m.tets[tet];
  ids[0] = t.x;
  ids[1] = t.y;
  ids[2] = t.z;
  ids[3] = t.w;
  for (int k = 0; k < 4; ++k)
  {
    const glm::vec4 v = m.verts[ids[k]];
    p[k] = glm::vec3(v) - r.origin;
    s[k] = v.w;
  }
}

/// The three side values of face f of a loaded tet, along its outward winding.
VFRAY_HD inline void faceSides(const RayFrame& r, const int ids[4], const glm::vec3 p[4], int f,
  float w[3])
{
  const float sg = faceOutwardSign(f);
  for (int e = 0; e < 3; ++e)
  {
    const int i = faceVertex(f, e), j = faceVertex(f, e == 2 ? 0 : e + 1);
    w[e] = sg * edgeSide(r, ids[i], p[i], ids[j], p[j]);
  }
}

/// Tests whether the ray enters the mesh through boundary face `ext` (tet << 2 | face).
/// On entry gives the distance and the scalar there.
VFRAY_HD inline bool boundaryEntry(const MeshView& m, const RayFrame& r, uint32_t ext, float& t, float& s)
{
  const uint32_t tet = ext >> 2;
  const int f = int(ext & 3);
  int ids[4];
  glm::vec3 p[4];
  float sc[4];
  loadTet(m, r, tet, ids, p, sc);
  float w[3];
  faceSides(r, ids, p, f, w);
  if (positive(w[0]) || positive(w[1]) || positive(w[2]))
    return false; // not entering
  return triangleHit(p, sc, f, w[0], w[1], w[2], r.dir, t, s);
}

/// The exit face when nothing is known of the entry (the ray starts inside, or rounding
/// near a vertex left no face with the exit pattern): the face whose smallest side value
/// is largest, with its sides clamped to >= 0.
VFRAY_HD inline int searchExit(const RayFrame& r, const int ids[4], const glm::vec3 p[4], int entry,
  bool requirePattern, float w[3])
{
  int bestFace = -1;
  float best = 0.0f;
  for (int f = 0; f < 4; ++f)
  {
    if (f == entry)
      continue;
    float v[3];
    faceSides(r, ids, p, f, v);
    if (requirePattern && positive(v[0]) && positive(v[1]) && positive(v[2]))
    {
      w[0] = v[0];
      w[1] = v[1];
      w[2] = v[2];
      return f;
    }
    const float score = math::min(v[0], math::min(v[1], v[2]));
    if (bestFace < 0 || score > best)
    {
      best = score;
      bestFace = f;
      w[0] = math::max(v[0], 0.0f);
      w[1] = math::max(v[1], 0.0f);
      w[2] = math::max(v[2], 0.0f);
    }
  }
  return requirePattern ? -1 : bestFace;
}

/// Walks from `tet`, entered through local face `entry` (-1: the ray starts inside, at
/// t0 with scalar s0), to where the ray leaves the mesh or stops.
///
/// Entered through face e, the ray leaves through the face (of the three holding the
/// opposite vertex d) whose two edges at d have positive outward sides: the third edge
/// is shared with e, where the ray entered, so it is positive there already. A step thus
/// evaluates the three edges at d, picks the face from their signs, and evaluates the
/// exit face's third edge for its barycentric weights.
VFRAY_HD inline void traceInterval(const TraceParams& P, const RayFrame& r, uint32_t tet, int entry,
  float t0, float s0, RayState& st)
{
  const MeshView& m = P.mesh;
  for (;;)
  {
    if (st.steps >= P.maxSteps)
    {
      st.truncated = st.done = true;
      return;
    }
    ++st.steps;
    int ids[4];
    glm::vec3 p[4];
    float sc[4];
    loadTet(m, r, tet, ids, p, sc);

    int exitFace = -1;
    float w[3] = { 0.0f, 0.0f, 0.0f };
    if (entry >= 0)
    {
      // Entry face (A, B, C) = vertices (e, e+1, e+2), d = e+3; y_k = sigma_e * side(d -> k).
      // The three other faces leave by the signs of y alone:
      //   face e+1 (B, C, d): y_C > 0, y_B < 0;  face e+2 (C, d, A): y_A > 0, y_C < 0;
      //   face e+3 (d, A, B): y_B > 0, y_A < 0.
      const int A = entry, B = (entry + 1) & 3, C = (entry + 2) & 3, d = (entry + 3) & 3;
      const float sg = faceOutwardSign(entry);
      const float yA = sg * edgeSide(r, ids[d], p[d], ids[A], p[A]);
      const float yB = sg * edgeSide(r, ids[d], p[d], ids[B], p[B]);
      const float yC = sg * edgeSide(r, ids[d], p[d], ids[C], p[C]);
      const int bits = (positive(yA) ? 4 : 0) | (positive(yB) ? 2 : 0) | (positive(yC) ? 1 : 0);
      // Offset of the exit face from the entry face for each sign pattern; 0: none.
      constexpr uint32_t kOffsets = 0u | 1u << 2 | 3u << 4 | 3u << 6 | 2u << 8 | 1u << 10 | 2u << 12 | 0u << 14;
      const int offset = int(kOffsets >> (2 * bits)) & 3;
      if (offset == 1)
      {
        w[0] = -sg * edgeSide(r, ids[B], p[B], ids[C], p[C]);
        w[1] = yC;
        w[2] = -yB;
      }
      else if (offset == 2)
      {
        w[0] = -yC;
        w[1] = yA;
        w[2] = sg * edgeSide(r, ids[A], p[A], ids[C], p[C]);
      }
      else if (offset == 3)
      {
        w[0] = -yA;
        w[1] = -sg * edgeSide(r, ids[A], p[A], ids[B], p[B]);
        w[2] = yB;
      }
      exitFace = offset ? (entry + offset) & 3 : searchExit(r, ids, p, entry, false, w);
    }
    else
    {
      exitFace = searchExit(r, ids, p, entry, true, w);
      if (exitFace < 0)
        exitFace = searchExit(r, ids, p, entry, false, w);
    }

    float t1 = t0, s1 = s0;
    if (!triangleHit(p, sc, exitFace, w[0], w[1], w[2], r.dir, t1, s1))
    {
      t1 = t0;
      s1 = s0;
    }
    t1 = math::max(t1, t0);
    if (!m.isZeroVolume(tet))
      integrateClipped(P, t0, s0, t1, s1, st);
    else if (t1 >= st.tFar)
      st.done = true;
    if (st.done)
      return;

    const int next = m.conTet[tet][exitFace];
    if (next < 0)
      return; // left the mesh
    tet = uint32_t(next) >> 2;
    entry = next & 3;
    t0 = t1;
    s0 = s1;
  }
}

} // namespace vfray
