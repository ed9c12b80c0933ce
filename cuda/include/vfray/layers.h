// Where a ray's intervals overlap (the layers of a tangled mesh passing through each
// other), every point of the ray takes the largest scalar of the layers holding it, and
// is integrated once. The rule looks only at the point, not at where the ray came
// from: the image does not depend on the view's history along the ray, on how the
// mesh is cut into ranks' pieces, or on the order of its cells. A ray meets overlaps
// rarely, so it is traced interval by interval (traceFrom) until an entry begins inside
// what is integrated; then the ray is traced again from its start here, following its
// layers side by side.
#pragma once

#include "vfray/traverse.h"

namespace vfray
{

/// The most layers a ray follows at once (the folded grid of the tests has rays with
/// nine). A ray entering more at one point leaves out the entries past it and counts as
/// truncated.
constexpr int kMaxLayers = 16;

/// One layer the ray follows: the tet it is in and its segment there, the face by which
/// it leaves (wound as the next tet sees it: its vertex ids and the ray's sides along
/// them, from which CrossFace's other fields are read again) and that next tet.
struct Layer
{
  int id[3] = { 0, 0, 0 };
  float w[3] = { 0.0f, 0.0f, 0.0f };
  uint32_t tet = 0;
  uint32_t next = kNoTet;
  float t0 = 0.0f, s0 = 0.0f, t1 = 0.0f, s1 = 0.0f;
  bool zero = false; ///< a zero-volume tet: holds no point

  /// The scalar at t of [t0, t1], as integrateBetween interpolates it; at t0 its own,
  /// which a tet of zero length along the ray has too.
  VFRAY_HD_INLINE float at(float t) const { return t == t0 ? s0 : scalarAlong(t0, s0, t1, s1, t); }

  VFRAY_HD_INLINE void keep(const CrossFace& F)
  {
    VFRAY_UNROLL
    for (int k = 0; k < 3; ++k)
    {
      id[k] = F.id[k];
      w[k] = F.w[k];
    }
  }

  /// The face kept, as the walk carried it: the same values bit for bit.
  VFRAY_HD_INLINE CrossFace face(const MeshView& m, const RayFrame& r) const
  {
    CrossFace F;
    VFRAY_UNROLL
    for (int k = 0; k < 3; ++k)
    {
      F.id[k] = id[k];
      loadVertex(m, r, id[k], F.p[k], F.t[k], F.s[k]);
      F.w[k] = w[k];
    }
    return F;
  }
};

/// The segment of L.tet, entered through F at (L.t0, L.s0), and the next tet.
template <class S>
VFRAY_HD_INLINE void crossLayer(const TraceParams& P, const RayFrame& r, CrossFace F, Layer& L)
{
  CompactFetch fetch;
  const int omitted = exitFace(P.mesh, r, L.tet, F, fetch);
  segmentOf<S>(P, L.tet, F, L.t0, L.s0, L.t1, L.s1);
  L.zero = P.mesh.isZeroVolume(L.tet);
  L.next = fetch.next(P.mesh, omitted);
  L.keep(F);
}

/// Spends a step of the ray's bound; false (the ray truncated) when none is left.
VFRAY_HD_INLINE bool takeStep(const TraceParams& P, RayState& st)
{
  if (st.steps >= P.maxSteps)
  {
    st.truncated = st.done = true;
    return false;
  }
  ++st.steps;
  return true;
}

/// L moves into its next tet; false when it leaves the mesh or the step bound is spent.
template <class S>
VFRAY_HD_INLINE bool stepLayer(const TraceParams& P, const RayFrame& r, Layer& L, RayState& st)
{
  if (L.next == kNoTet || !takeStep(P, st))
    return false;
  L.tet = L.next;
  L.t0 = L.t1;
  L.s0 = L.s1;
  crossLayer<S>(P, r, L.face(P.mesh, r), L);
  return true;
}

/// Integrates [a, b], which every layer of L either holds (t0 <= a, b <= t1) or not at
/// all: the upper envelope of the scalars of those that are not zero-volume, each piece
/// with its own layer's scalars, split where another layer's rises above it.
template <class S>
VFRAY_HD inline void integrateEnvelope(const TraceParams& P, const Layer* L, int n, float a, float b, RayState& st)
{
  auto holds = [&](int i) { return !L[i].zero && L[i].t0 <= a && L[i].t1 >= b; };
  int w = -1;
  float wa = 0.0f, wb = 0.0f;
  for (int i = 0; i < n; ++i)
  {
    if (!holds(i))
      continue;
    const float va = L[i].at(a), vb = L[i].at(b);
    if (w < 0 || va > wa || (va == wa && vb > wb))
    {
      w = i;
      wa = va;
      wb = vb;
    }
  }
  float x = a;
  // Each switch goes to a layer ending higher: at most n pieces.
  for (int piece = 0; w >= 0 && piece < n; ++piece)
  {
    float c = b;
    int nw = -1;
    float na = 0.0f, nb = 0.0f;
    for (int i = 0; i < n; ++i)
    {
      if (i == w || !holds(i))
        continue;
      const float va = L[i].at(a), vb = L[i].at(b);
      if (!(vb > wb))
        continue;
      const float da = wa - va, db = vb - wb; // the lines cross once, past x
      const float tc = da > 0.0f ? math::min(math::max(a + (b - a) * (da / (da + db)), x), b) : x;
      if (nw < 0 || tc < c)
      {
        c = tc;
        nw = i;
        na = va;
        nb = vb;
      }
    }
    const Layer& W = L[w];
    const float ta = math::max(x, st.tCursor);
    const float tb = S::depth(P.depth) ? math::min(c, st.tFar) : c;
    integrateBetween<S>(P, W.t0, W.s0, W.t1, W.s1, ta, tb, st);
    if (nw < 0 || st.done)
      break;
    x = c;
    w = nw;
    wa = na;
    wb = nb;
  }
}

/// Removes L[i], keeping the others' order (the first layer wins ties).
VFRAY_HD_INLINE void dropLayer(Layer* L, int& n, int i)
{
  for (int k = i + 1; k < n; ++k)
    L[k - 1] = L[k];
  --n;
}

/// Two layers in one tet from one point follow one path: one is kept.
VFRAY_HD_INLINE void dropCopies(Layer* L, int& n)
{
  for (int i = 0; i < n; ++i)
    for (int j = n - 1; j > i; --j)
      if (L[j].tet == L[i].tet && L[j].t0 == L[i].t0)
        dropLayer(L, n, j);
}

/// Traces a ray from its start, following its layers side by side: the layer from the
/// eye's tet `eyeTet` (kNoTet: none; its vertex ids eyeIds, the scalar at the eye
/// eyeScalar), then one from each of `count` entries (Entry or Segment: `face`, sorted
/// front to back) that the ray enters through, as tracePixel takes them (behindEye:
/// entries before t = 0 are left out, as a perspective eye's).
template <class S, class Item>
VFRAY_HD_NOINLINE void traceLayers(const TraceParams& P, const RayFrame& r, uint32_t eyeTet, const glm::ivec4& eyeIds,
  float eyeScalar, const Item* items, int count, bool behindEye, RayState& st)
{
  const MeshView& m = P.mesh;
  Layer L[kMaxLayers];
  int n = 0;
  float a = INFINITY; // where the next stretch begins
  if (eyeTet != kNoTet && takeStep(P, st))
  {
    Layer& E = L[n++];
    E.tet = eyeTet;
    CrossFace F;
    const int f = insideExit(m, r, eyeIds, F);
    E.t0 = 0.0f;
    E.s0 = eyeScalar;
    segmentOf<S>(P, eyeTet, F, E.t0, E.s0, E.t1, E.s1);
    E.zero = m.isZeroVolume(eyeTet);
    CompactFetch fetch;
    fetch.enter(m, eyeTet, eyeIds);
    E.next = fetch.next(m, component(eyeIds, (f + 3) & 3));
    reverseFace(F);
    E.keep(F);
    a = 0.0f;
  }
  // The next entry the ray is traced from: its face, distance, scalar and tet.
  int k = 0;
  CrossFace face;
  float tn = INFINITY, sn = 0.0f;
  uint32_t tetn = 0;
  auto pending = [&]() {
    for (; k < count; ++k)
    {
      const BoundaryFace& b = m.topo.boundary[items[k].face];
      if (!compactBoundaryEntry(m, r, b, face, tn, sn) || (tn < 0.0f && behindEye))
        continue;
      if (S::depth(P.depth) && tn >= st.tFar)
        break;
      tetn = b.tet;
      ++k;
      return true;
    }
    k = count;
    return false;
  };
  bool have = pending();
  while (!st.done)
  {
    for (; have && !st.done && (n == 0 || tn <= a); have = pending())
    {
      if (n == kMaxLayers)
      {
        st.truncated = true;
        continue;
      }
      if (!takeStep(P, st))
        break;
      if (n == 0)
        a = tn; // else tn <= a: a later start, by rounding, loses only that hair
      Layer& N = L[n++];
      N.tet = tetn;
      N.t0 = tn;
      N.s0 = sn;
      crossLayer<S>(P, r, face, N);
      dropCopies(L, n);
    }
    if (n == 0 || st.done)
      break;
    float b = have ? tn : INFINITY;
    for (int i = 0; i < n; ++i)
      b = math::min(b, L[i].t1);
    if (b > a)
      integrateEnvelope<S>(P, L, n, a, b, st);
    if (S::depth(P.depth) && b >= st.tFar)
      st.done = true;
    if (st.done)
      break;
    for (int i = 0; i < n;)
    {
      if (L[i].t1 <= b && !stepLayer<S>(P, r, L[i], st))
      {
        if (st.done)
          return;
        dropLayer(L, n, i);
        continue;
      }
      ++i;
    }
    dropCopies(L, n);
    a = math::max(a, b);
  }
}

} // namespace vfray
