// Per-ray traversal: from an entry (a boundary face, or the tet holding the eye), walk
// through conTet, integrating each cell's segment, until the ray leaves the mesh, its
// far depth is reached, it is opaque enough to stop, or its step bound is spent.
#pragma once

#include "vfray/frame_spec.h"
#include "vfray/integrate.h"
#include "vfray/layout.h"
#include "vfray/plucker.h"

#include <type_traits>

namespace vfray
{

struct TraceParams
{
  MeshView mesh;
  TFView tf;
  IntegrationMode integration = IntegrationMode::Exact; ///< what the launcher specialises on
  PsiTableView psi;                                     ///< read in PsiTable mode only
  float stopAlpha = INFINITY;  ///< early termination once the opacity reaches this (infinity: none)
  uint32_t maxSteps = 0;       ///< tet visits per ray
  bool skipTransparent = true; ///< segments meeting only zero attenuation skip integration
  bool depth = false;          ///< rays stop at a per-pixel far depth (FrameParams::farDepth)
  /// World length per layout length (LayoutFrame::scale, a power of two): the transfer
  /// function's attenuation, the far depth and the depth image are per world length.
  float lengthScale = 1.0f;
};
static_assert(std::is_trivially_copyable_v<TraceParams>);

struct RayState
{
  RayAccum acc;
  float tCursor = 0.0f; ///< the ray is integrated up to here; nothing before it again
  float tFar = 0.0f;    ///< opaque geometry (or infinity)
  uint32_t steps = 0;
  int piece = -1;         ///< transfer-function piece of the last segment, a search hint
  bool done = false;      ///< nothing more to add
  bool truncated = false; ///< stopped by the step bound
};

/// The scalar at t of the segment [t0, t1] (scalars s0, s1), interpolated linearly. Every
/// caller interpolates with this one formula, so that layers compared at one t agree bit
/// for bit with what is integrated.
VFRAY_HD_INLINE float scalarAlong(float t0, float s0, float t1, float s1, float t)
{
  return s0 + (s1 - s0) * ((t - t0) * (1.0f / (t1 - t0)));
}

/// Integrates [ta, tb] of the segment [t0, t1] (scalars s0, s1), when not empty: the
/// scalars at its ends by interpolation, unless they are the segment's own.
template <class S>
VFRAY_HD_INLINE void integrateBetween(
  const TraceParams& P, float t0, float s0, float t1, float s1, float ta, float tb, RayState& st)
{
  if (tb > ta)
  {
    float sa = s0, sb = s1;
    if (ta > t0 || tb < t1)
    {
      sa = scalarAlong(t0, s0, t1, s1, ta);
      sb = scalarAlong(t0, s0, t1, s1, tb);
    }
    integrateSegment<S::mode>(P.tf, P.psi, sa, sb, (tb - ta) * P.lengthScale, st.acc, st.piece, P.skipTransparent);
    st.tCursor = tb;
    if (S::stop(P.stopAlpha) && st.acc.alpha >= P.stopAlpha)
      st.done = true;
  }
}

/// Integrates the part of [t0, t1] (scalars s0, s1) not yet integrated and before tFar.
/// Every function from here up to the kernels takes the frame's FrameSpec S as a
/// template parameter: each mode, and each set of features, compiled on its own.
template <class S>
VFRAY_HD_INLINE void integrateClipped(const TraceParams& P, float t0, float s0, float t1, float s1, RayState& st)
{
  const float ta = math::max(t0, st.tCursor);
  const float tb = S::depth(P.depth) ? math::min(t1, st.tFar) : t1;
  integrateBetween<S>(P, t0, s0, t1, s1, ta, tb, st);
  if (S::depth(P.depth) && t1 >= st.tFar)
    st.done = true;
}

/// The face through which a ray enters a tet, carried from step to step: vertex ids,
/// positions relative to the ray origin, their distances along the ray and scalars,
/// wound so that the ray's sides along v0->v1, v1->v2, v2->v0 (w) are all negative.
struct CrossFace
{
  int id[3];
  glm::vec3 p[3];
  float t[3];
  float s[3];
  float w[3];

  /// Distance and scalar where the ray crosses: barycentric weight of a vertex = side
  /// of the opposite edge. False when all weights vanish (the ray in the face's plane).
  VFRAY_HD_INLINE bool hit(float& tHit, float& sHit) const
  {
    const float u0 = math::abs(w[1]), u1 = math::abs(w[2]), u2 = math::abs(w[0]);
    const float sum = u0 + u1 + u2;
    if (!(sum > 0.0f))
      return false;
    const float inv = 1.0f / sum;
    tHit = (u0 * t[0] + u1 * t[1] + u2 * t[2]) * inv;
    sHit = (u0 * s[0] + u1 * s[1] + u2 * s[2]) * inv;
    return true;
  }
};

/// Vertex `id` relative to the ray origin, its distance along the ray and its scalar.
VFRAY_HD_INLINE void loadVertex(const MeshView& m, const RayFrame& r, int id, glm::vec3& p, float& t, float& s)
{
  const glm::vec4 v = m.verts[id];
  p = glm::vec3(v) - r.origin;
  t = glm::dot(p, r.dir);
  s = v.w;
}

/// The face of vertices a, b, c (wound outward), with the ray's sides along that winding.
VFRAY_HD_INLINE void faceOf(const MeshView& m, const RayFrame& r, int a, int b, int c, CrossFace& F)
{
  F.id[0] = a;
  F.id[1] = b;
  F.id[2] = c;
  VFRAY_UNROLL
  for (int k = 0; k < 3; ++k)
    loadVertex(m, r, F.id[k], F.p[k], F.t[k], F.s[k]);
  VFRAY_UNROLL
  for (int e = 0; e < 3; ++e)
  {
    const int n = e == 2 ? 0 : e + 1;
    F.w[e] = edgeSide(r, F.id[e], F.p[e], F.id[n], F.p[n]);
  }
}

/// Face f of the tet of vertex ids tv wound outward, with the ray's sides along that
/// winding.
VFRAY_HD_INLINE void outwardFace(const MeshView& m, const RayFrame& r, const glm::ivec4& tv, int f, CrossFace& F)
{
  faceOf(m, r, component(tv, outwardFaceVertex(f, 0)), component(tv, outwardFaceVertex(f, 1)),
    component(tv, outwardFaceVertex(f, 2)), F);
}

/// Face f of `tet` wound outward, with the ray's sides along that winding.
VFRAY_HD_INLINE void outwardFace(const MeshView& m, const RayFrame& r, uint32_t tet, int f, CrossFace& F)
{
  outwardFace(m, r, m.tets[tet], f, F);
}

/// Reverses a face's winding (the same face seen from the other tet).
VFRAY_HD_INLINE void reverseFace(CrossFace& F)
{
  // (v0, v1, v2) -> (v0, v2, v1): sides v0->v2, v2->v1, v1->v0.
  const float w0 = -F.w[2], w1 = -F.w[1], w2 = -F.w[0];
  F.w[0] = w0;
  F.w[1] = w1;
  F.w[2] = w2;
  const int id = F.id[1];
  F.id[1] = F.id[2];
  F.id[2] = id;
  const glm::vec3 p = F.p[1];
  F.p[1] = F.p[2];
  F.p[2] = p;
  float x = F.t[1];
  F.t[1] = F.t[2];
  F.t[2] = x;
  x = F.s[1];
  F.s[1] = F.s[2];
  F.s[2] = x;
}

VFRAY_HD_INLINE bool allNegative(const float w[3])
{
  return !positive(w[0]) && !positive(w[1]) && !positive(w[2]);
}

/// Does the ray enter the mesh through boundary face `ext` (tet << 2 | face, as extFaces
/// lists it), read from the host's tetList? On entry gives the face, the distance and
/// the scalar there.
VFRAY_HD inline bool boundaryEntry(const MeshView& m, const RayFrame& r, uint64_t ext, CrossFace& F, float& t, float& s)
{
  const glm::ivec3 v = boundaryFaceIds(m.tets[uint32_t(ext >> 2)], int(ext & 3));
  faceOf(m, r, v.x, v.y, v.z, F);
  return allNegative(F.w) && F.hit(t, s);
}

/// The same through boundary face `b` of the compact topology, from the face's own
/// vertex ids: the same face, distance and scalar, bit for bit.
VFRAY_HD_INLINE bool compactBoundaryEntry(
  const MeshView& m, const RayFrame& r, const BoundaryFace& b, CrossFace& F, float& t, float& s)
{
  faceOf(m, r, b.v[0], b.v[1], b.v[2], F);
  return allNegative(F.w) && F.hit(t, s);
}

/// The segment of `tet` from (t0, s0) to where the ray leaves it through face F: that
/// point (t1, s1), and with cell scalars the tet's own scalar at both ends.
template <class S>
VFRAY_HD_INLINE void segmentOf(
  const TraceParams& P, uint32_t tet, const CrossFace& F, float& t0, float& s0, float& t1, float& s1)
{
  if (!F.hit(t1, s1))
  {
    t1 = t0; // the ray lies in the face's plane
    s1 = s0;
  }
  t1 = math::max(t1, t0);
  if (S::cell(P.mesh))
  {
    // Constant in the cell: the segment's scalar is the tet's own, whatever the face
    // interpolation (of vertex w, unused) gives.
    s0 = P.mesh.cellScalars[tet];
    s1 = s0;
  }
}

/// Integrates `tet` from (t0, s0) to where the ray leaves it through face F, and gives
/// that point (t1, s1). A zero-volume tet adds nothing. Returns false once the ray stops.
template <class S>
VFRAY_HD_INLINE bool crossTet(
  const TraceParams& P, uint32_t tet, const CrossFace& F, float t0, float s0, float& t1, float& s1, RayState& st)
{
  segmentOf<S>(P, tet, F, t0, s0, t1, s1);
  if (!P.mesh.isZeroVolume(tet))
    integrateClipped<S>(P, t0, s0, t1, s1, st);
  else if (S::depth(P.depth) && t1 >= st.tFar)
    st.done = true;
  return !st.done;
}

/// When rounding near a vertex gives the three new sides one sign, no face has the exit
/// pattern: the candidate whose worst side is closest to it.
VFRAY_HD inline int closestExit(const float x[3], const float w[3])
{
  int k = 0;
  float best = 0.0f;
  for (int c = 0; c < 3; ++c)
  {
    const int n = c == 2 ? 0 : c + 1;
    const float worst = math::max(-x[n], math::max(x[c], w[c]));
    if (c == 0 || worst < best)
    {
      best = worst;
      k = c;
    }
  }
  return k;
}

/// What a step reads of the tet `tet` it enters through F: its vertex d not on F (id
/// and x, y, z, scalar); then, once the step knows its exit, the one neighbour across it.
/// DirectFetch reads the host's tetList and conTet (the reference of tests);
/// CompactFetch, the compact topology, which a frame reads.
struct DirectFetch
{
  glm::ivec4 tv; ///< the tet read last: its vertex ids
  glm::uvec4 nb; ///< and its neighbours (conTet)

  VFRAY_HD_INLINE void operator()(const MeshView& m, uint32_t tet, const CrossFace& F, int& d, glm::vec4& vd)
  {
    tv = m.tets[tet];
    // The neighbours are loaded early: the next step waits on them, and so they are
    // fetched while this step computes.
    nb = m.conTet[tet];
    d = tv.x ^ tv.y ^ tv.z ^ tv.w ^ F.id[0] ^ F.id[1] ^ F.id[2];
    vd = m.verts[d];
  }

  /// Makes `tet`, whose vertex ids are `ids`, the tet read last, for next (a ray that
  /// starts inside it).
  VFRAY_HD_INLINE void enter(const MeshView& m, uint32_t tet, const glm::ivec4& ids)
  {
    tv = ids;
    nb = m.conTet[tet];
  }

  /// The neighbour of the tet read last across the face opposite its vertex `omitted`
  /// (local face (i + 1) & 3 for vertex i), or kNoTet at the boundary.
  VFRAY_HD_INLINE uint32_t next(const MeshView&, int omitted) const
  {
    return tv.x == omitted ? nb.y : tv.y == omitted ? nb.z : tv.z == omitted ? nb.w : nb.x;
  }
};

/// What a step reads, from the compact topology: the fourth vertex by the XOR, and then
/// the one neighbour across the exit, whose slot is the rank of the vertex the exit
/// leaves out among the tet's four ids.
struct CompactFetch
{
  glm::uvec4 record{ 0u }; ///< the tet read last: its record, index and vertex ids
  uint32_t tet = 0;
  int ids[4] = { 0, 0, 0, 0 };

  /// Makes tet t, of record `rec`, entered through F with d its fourth vertex, the tet
  /// read last.
  VFRAY_HD_INLINE void set(uint32_t t, const glm::uvec4& rec, const CrossFace& F, int d)
  {
    record = rec;
    tet = t;
    ids[0] = F.id[0];
    ids[1] = F.id[1];
    ids[2] = F.id[2];
    ids[3] = d;
  }

  /// From the tet's record (read by the caller: the face cache keeps records).
  VFRAY_HD_INLINE void read(
    const MeshView& m, uint32_t t, const glm::uvec4& rec, const CrossFace& F, int& d, glm::vec4& vd)
  {
    d = xorOfIds(rec) ^ F.id[0] ^ F.id[1] ^ F.id[2];
    vd = m.verts[d];
    set(t, rec, F, d);
  }

  VFRAY_HD_INLINE void operator()(const MeshView& m, uint32_t t, const CrossFace& F, int& d, glm::vec4& vd)
  {
    read(m, t, m.topo.record(t), F, d, vd);
  }

  /// As DirectFetch::enter: the eye's tet, its ids from the host's tetList.
  VFRAY_HD_INLINE void enter(const MeshView& m, uint32_t t, const glm::ivec4& tv)
  {
    record = m.topo.record(t);
    tet = t;
    ids[0] = tv.x;
    ids[1] = tv.y;
    ids[2] = tv.z;
    ids[3] = tv.w;
  }

  /// As DirectFetch::next, through the escape table where the field says so.
  VFRAY_HD_INLINE uint32_t next(const MeshView& m, int omitted) const
  {
    int slot = 0;
    VFRAY_UNROLL
    for (int k = 0; k < 4; ++k)
      slot += ids[k] < omitted ? 1 : 0;
    const uint64_t n = neighbourOf(record, tet, slot, m.topo.escapes, m.topo.narrow);
    return n == kNoNeighbour ? kNoTet : uint32_t(n);
  }
};

/// The step's exit from `tet`, entered through F (Plücker traversal: three new side
/// values per tet). With F = (v0, v1, v2), d the tet's fourth vertex and x_k the side of
/// d -> v_k, the ray leaves through the face keeping F's edge (v_k, v_(k+1)) for the k
/// with x_k < 0 <= x_(k+1). Seen from the next tet that face is (v_k, v_(k+1), d), with
/// sides F.w[k] (known), -x_(k+1) and x_k: all negative again. F becomes it, in place;
/// returns the vertex it leaves out. `fetch` reads what the step needs of the tet.
template <class Fetch>
VFRAY_HD_INLINE int exitFace(const MeshView& m, const RayFrame& r, uint32_t tet, CrossFace& F, Fetch& fetch)
{
  int d;
  glm::vec4 vd;
  fetch(m, tet, F, d, vd);
  const glm::vec3 pd = glm::vec3(vd) - r.origin;
  const float td = glm::dot(pd, r.dir), sd = vd.w;
  float x[3];
  VFRAY_UNROLL
  for (int k = 0; k < 3; ++k)
    x[k] = edgeSide(r, d, pd, F.id[k], F.p[k]);

  const bool neg[3] = { !positive(x[0]), !positive(x[1]), !positive(x[2]) };
  int k = neg[0] && !neg[1] ? 0 : neg[1] && !neg[2] ? 1 : neg[2] && !neg[0] ? 2 : -1;
  const bool clean = k >= 0;
  if (!clean)
    k = closestExit(x, F.w);
  // In place: the omitted vertex's slot takes d, which keeps the winding cyclic:
  // (v_k, v_(k+1), d) with sides F.w[k], -x_(k+1), x_k. Slots are chosen by selects
  // over constant indices, so the face stays in registers on the device.
  const int k1 = k == 2 ? 0 : k + 1, k2 = k1 == 2 ? 0 : k1 + 1;
  const float xk = k == 0 ? x[0] : k == 1 ? x[1] : x[2];
  const float xk1 = k1 == 0 ? x[0] : k1 == 1 ? x[1] : x[2];
  int omitted = 0;
  VFRAY_UNROLL
  for (int q = 0; q < 3; ++q)
  {
    if (q == k2)
    {
      omitted = F.id[q];
      F.id[q] = d;
      F.p[q] = pd;
      F.t[q] = td;
      F.s[q] = sd;
      F.w[q] = xk;
    }
    else if (q == k1)
      F.w[q] = -xk1;
  }
  if (!clean)
    for (float& w : F.w)
      w = math::min(w, -0.0f); // the fallback may carry a wrong sign
  return omitted;
}

/// Walks from `tet`, entered through F at t0 with scalar s0, to where the ray leaves the
/// mesh or stops, a step (exitFace) per tet. `fetch` reads what a step needs of the tet
/// it enters and gives the neighbour across its exit (DirectFetch: the layout).
template <class S, class Fetch>
VFRAY_HD inline void traceFrom(
  const TraceParams& P, const RayFrame& r, uint32_t tet, CrossFace F, float t0, float s0, RayState& st, Fetch& fetch)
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
    const int omitted = exitFace(m, r, tet, F, fetch);
    float t1, s1;
    if (!crossTet<S>(P, tet, F, t0, s0, t1, s1, st))
      return;

    // The exit face is the one opposite the omitted vertex.
    const uint32_t next = fetch.next(m, omitted);
    if (next == kNoTet)
      return; // left the mesh
    tet = next;
    t0 = t1;
    s0 = s1;
  }
}

template <class S>
VFRAY_HD inline void traceFrom(
  const TraceParams& P, const RayFrame& r, uint32_t tet, const CrossFace& F, float t0, float s0, RayState& st)
{
  DirectFetch fetch;
  traceFrom<S>(P, r, tet, F, t0, s0, st, fetch);
}

/// The face by which a ray starting inside the tet of vertex ids tv (in the layout's
/// order) leaves it: the face with all outward sides positive (or, after rounding, the
/// closest to it), its sides clamped to that. Returns the face's local index f, which
/// leaves out local vertex (f + 3) & 3.
VFRAY_HD inline int insideExit(const MeshView& m, const RayFrame& r, const glm::ivec4& tv, CrossFace& best)
{
  int bestFace = -1;
  float bestScore = 0.0f;
  for (int f = 0; f < 4; ++f)
  {
    CrossFace F;
    outwardFace(m, r, tv, f, F);
    const float score = math::min(F.w[0], math::min(F.w[1], F.w[2]));
    if (bestFace < 0 || score > bestScore)
    {
      bestScore = score;
      bestFace = f;
      best = F;
    }
  }
  for (float& w : best.w)
    w = math::max(w, 0.0f);
  return bestFace;
}

/// Starts a ray inside `tet` (the eye's), whose vertex ids are tv in the layout's order,
/// at t0 with scalar s0, leaving it by insideExit. `fetch` gives the neighbour across
/// that face (enter, then next) and the rest of the walk.
template <class S, class Fetch>
VFRAY_HD inline void traceFromInside(const TraceParams& P, const RayFrame& r, uint32_t tet, const glm::ivec4& tv,
  float t0, float s0, RayState& st, Fetch& fetch)
{
  const MeshView& m = P.mesh;
  CrossFace best;
  const int bestFace = insideExit(m, r, tv, best);
  ++st.steps;
  float t1, s1;
  if (!crossTet<S>(P, tet, best, t0, s0, t1, s1, st))
    return;
  fetch.enter(m, tet, tv);
  const uint32_t next = fetch.next(m, component(tv, (bestFace + 3) & 3));
  if (next == kNoTet)
    return;
  reverseFace(best);
  traceFrom<S>(P, r, next, best, t1, s1, st, fetch);
}

/// The same through the layout (tetList and conTet).
template <class S>
VFRAY_HD inline void traceFromInside(
  const TraceParams& P, const RayFrame& r, uint32_t tet, float t0, float s0, RayState& st)
{
  DirectFetch fetch;
  traceFromInside<S>(P, r, tet, P.mesh.tets[tet], t0, s0, st, fetch);
}

} // namespace vfray
