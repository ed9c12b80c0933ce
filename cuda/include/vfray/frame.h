// Per-frame, per-face and per-pixel stages of a frame (paper §4.2-4.4), written once
// for the OpenMP and CUDA backends:
//   1. visible faces: boundary faces the rays may enter through (back faces and faces
//      wholly outside the view culled),
//   2. projection: each visible face's screen bounding box (of its part in front of a
//      perspective eye),
//   3. ray casting: pixels inside a face (watertight test, so a pixel on a shared edge
//      belongs to one face) become entries; each pixel sorts its entries by depth and
//      traces them front to back, so non-convex meshes composite every interval in
//      order, with early termination and opaque geometry.
#pragma once

#include "vfray/camera.h"
#include "vfray/footprint.h"
#include "vfray/frame_params.h"
#include "vfray/layers.h"
#include "vfray/traverse.h"

namespace vfray
{

/// An entry of a ray into the mesh through a boundary face.
struct Entry
{
  float t;
  uint32_t face; ///< index into the boundary faces (MeshView::topo)

  VFRAY_HD bool before(const Entry& o) const { return t < o.t || (t == o.t && face < o.face); }
};

VFRAY_HD inline RayFrame rayFrame(const Camera& c, int i, int j)
{
  const Ray ray = c.ray(i, j);
  return { ray.origin, ray.dir, c.right, c.up };
}

template <class S>
VFRAY_HD inline RayFrame rayFrame(const Camera& c, int i, int j)
{
  const Ray ray = c.ray(i, j, S::parallel(c));
  return { ray.origin, ray.dir, c.right, c.up };
}

/// Stage 1: may rays enter through boundary face `b`? Culls faces that are clearly
/// back-facing and, with cullFootprint, faces wholly outside the view (outsideView);
/// the watertight per-pixel test decides the rest.
VFRAY_HD inline bool faceMayBeVisible(
  const MeshView& m, const Camera& c, const BoundaryFace& b, bool cullFootprint = true)
{
  const glm::vec3 a(m.verts[b.v[0]]), bb(m.verts[b.v[1]]), cc(m.verts[b.v[2]]);
  if (cullFootprint && outsideView(c, a, bb, cc))
    return false;
  if (m.isZeroVolume(b.tet))
    return true;
  const glm::vec3 n = glm::cross(bb - a, cc - a); // wound outward
  const glm::vec3 view = c.parallel ? c.forward : (a + bb + cc) * (1.0f / 3.0f) - c.eye;
  const float d = glm::dot(n, view);
  return d < 1e-4f * glm::length(n) * glm::length(view);
}

/// Stage 2: pixel range [x0, x1) x [y0, y1) that may hold centres inside boundary face
/// `b`; empty when the face is off screen. A face reaching behind a perspective eye gets
/// the pixels whose rays may cross it (enteringPixels) with cullFootprint, else the whole
/// screen.
VFRAY_HD inline glm::ivec4 faceBounds(
  const MeshView& m, const Camera& c, const BoundaryFace& b, bool cullFootprint = true)
{
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (int k = 0; k < 3; ++k)
  {
    glm::vec2 q;
    if (!c.project(glm::vec3(m.verts[b.v[k]]), q))
    {
      if (!cullFootprint)
        return { 0, 0, c.width, c.height };
      // In compactBoundaryEntry's winding.
      if (!enteringPixels(
            c, glm::vec3(m.verts[b.v[0]]), glm::vec3(m.verts[b.v[1]]), glm::vec3(m.verts[b.v[2]]), lo, hi))
        return { 0, 0, 0, 0 };
      break;
    }
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  // Centre k + 0.5 lies in [lo, hi] for k in [ceil(lo - 0.5), floor(hi - 0.5)]; one
  // pixel of margin on each side absorbs the projection's rounding.
  const glm::vec2 size(float(c.width), float(c.height));
  lo = glm::clamp(lo, glm::vec2(-2.0f), size + 2.0f);
  hi = glm::clamp(hi, glm::vec2(-2.0f), size + 2.0f);
  const int x0 = math::max(0, int(floorf(lo.x - 0.5f)));
  const int y0 = math::max(0, int(floorf(lo.y - 0.5f)));
  const int x1 = math::min(c.width, int(floorf(hi.x - 0.5f)) + 2);
  const int y1 = math::min(c.height, int(floorf(hi.y - 0.5f)) + 2);
  return { x0, y0, x1, y1 };
}

/// Sorts a pixel's entries (or segments) front to back by their before(): insertion
/// sort, as a pixel has few.
template <class T>
VFRAY_HD inline void sortByDepth(T* items, int count)
{
  for (int a = 1; a < count; ++a)
  {
    const T e = items[a];
    int b = a - 1;
    while (b >= 0 && e.before(items[b]))
    {
      items[b + 1] = items[b];
      --b;
    }
    items[b + 1] = e;
  }
}

/// How far inside the tet of vertex ids `ids` (positively oriented) point q lies, in
/// float: the least of the four signed volumes with q in place of each vertex, over the
/// tet's (its least barycentric coordinate; negative outside).
VFRAY_HD inline float tetMargin(const MeshView& m, const glm::ivec4& ids, const glm::vec3& q)
{
  const glm::vec3 a = glm::vec3(m.verts[ids.x]) - q, b = glm::vec3(m.verts[ids.y]) - q,
                  c = glm::vec3(m.verts[ids.z]) - q, d = glm::vec3(m.verts[ids.w]) - q;
  const float v0 = glm::dot(b, glm::cross(c, d)), v1 = glm::dot(a, glm::cross(d, c)),
              v2 = glm::dot(a, glm::cross(b, d)), v3 = glm::dot(a, glm::cross(c, b));
  const float sum = v0 + v1 + v2 + v3;
  return sum > 0.0f ? math::min(math::min(v0, v1), math::min(v2, v3)) / sum : -INFINITY;
}

/// The tet a ray from a perspective eye inside the mesh starts in: the eye's, or for an
/// eye on a vertex, edge or face, the tet of its star holding the point eyeStep along the
/// ray (to rounding: a ray grazing a face of the star takes the tet it is nearest inside
/// of, within 1e-3 of its barycentric coordinates); kNoTet where none does (the ray
/// leaves the mesh there). Gives the tet's vertex ids in `ids` and the scalar at the eye in it
/// in `scalar`.
VFRAY_HD inline uint32_t eyeTetOf(const FrameParams& F, const RayFrame& r, glm::ivec4& ids, float& scalar)
{
  ids = F.eyeIds;
  scalar = F.eyeScalar;
  if (F.eyeStarCount == 0)
    return F.eyeTet;
  const glm::vec3 q = r.origin + F.eyeStep * r.dir;
  int best = -1;
  float bestMargin = -1e-3f;
  for (int k = 0; k < F.eyeStarCount; ++k)
  {
    const float margin = tetMargin(F.trace.mesh, F.eyeStarIds[k], q);
    if (margin >= 0.0f)
    {
      ids = F.eyeStarIds[k];
      scalar = F.eyeStarScalars[k];
      return F.eyeStar[k];
    }
    if (margin > bestMargin)
    {
      bestMargin = margin;
      best = k;
    }
  }
  if (best < 0)
    return kNoTet;
  ids = F.eyeStarIds[best];
  scalar = F.eyeStarScalars[best];
  return F.eyeStar[best];
}

/// The eye's own piece of ray r: from the tet it starts in (eyeTetOf) to where it
/// leaves the mesh or stops. Returns false where the ray starts in no tet.
template <class S>
VFRAY_HD inline bool traceEyePiece(const FrameParams& F, const RayFrame& r, RayState& st)
{
  glm::ivec4 ids;
  float scalar;
  const uint32_t eyeTet = eyeTetOf(F, r, ids, scalar);
  if (eyeTet == kNoTet)
    return false;
  CompactFetch fetch;
  traceFromInside<S>(F.trace, r, eyeTet, ids, 0.0f, scalar, st, fetch);
  return true;
}

/// Stage 3 for one pixel, interval by interval: sorts its entries (in place) and traces
/// them as the frame's FrameSpec S says (see withFrameSpec). Returns true, with depth
/// written but not rgba, where an entry begins inside what is integrated (layers that
/// overlap, layers.h): the pixel is then traced again by traceOverlappingPixel, in a
/// pass of its own on the device, so that the layers' state does not weigh on this
/// loop's registers.
template <class S>
VFRAY_HD inline bool tracePixelIntervals(const FrameParams& F, int i, int j, Entry* entries, int count, glm::vec4& rgba,
  float& depth, uint32_t& steps, bool& truncated)
{
  sortByDepth(entries, count);
  const int pixel = j * F.camera.width + i;
  const RayFrame r = rayFrame<S>(F.camera, i, j);
  RayState st;
  st.tFar = S::depth(F.trace.depth) ? F.farDepth[pixel] / F.trace.lengthScale : INFINITY;
  depth = INFINITY;
  const bool fromEye = F.eyeTet != kNoTet && traceEyePiece<S>(F, r, st);
  if (fromEye)
    depth = 0.0f;
  bool traced = fromEye, overlap = false;
  for (int k = 0; k < count; ++k)
  {
    const BoundaryFace& b = F.trace.mesh.topo.boundary[entries[k].face];
    CrossFace face;
    float t, s;
    // Behind a perspective eye is not in view; a parallel ray starting inside the mesh
    // is integrated from t = 0 on (st.tCursor).
    if (!compactBoundaryEntry(F.trace.mesh, r, b, face, t, s) || (t < 0.0f && !S::parallel(F.camera)))
      continue;
    if (depth == INFINITY)
      depth = math::max(t, 0.0f);
    if (traced && t < st.tCursor && !st.truncated)
    {
      overlap = true;
      break;
    }
    if (st.done || (S::depth(F.trace.depth) && t >= st.tFar))
      break;
    CompactFetch fetch;
    traceFrom<S>(F.trace, r, b.tet, face, t, s, st, fetch);
    traced = true;
  }
  if (!overlap)
    rgba = st.acc.rgba();
  depth *= F.trace.lengthScale;
  steps = st.steps;
  truncated = st.truncated;
  return overlap;
}

/// A pixel whose ray's layers overlap, traced from its start (the eye's tet where the
/// frame's eye is in the mesh) following them side by side (traceLayers), over its
/// `count` items (its Entry or Segment list, sorted): its colour, and the steps and
/// truncation of this pass.
template <class S, class Item>
VFRAY_HD inline void traceOverlappingPixel(
  const FrameParams& F, int i, int j, const Item* items, int count, glm::vec4& rgba, uint32_t& steps, bool& truncated)
{
  const int pixel = j * F.camera.width + i;
  const RayFrame r = rayFrame<S>(F.camera, i, j);
  RayState st;
  st.tFar = S::depth(F.trace.depth) ? F.farDepth[pixel] / F.trace.lengthScale : INFINITY;
  glm::ivec4 ids{ 0 };
  float scalar = 0.0f;
  const uint32_t eyeTet = F.eyeTet != kNoTet ? eyeTetOf(F, r, ids, scalar) : kNoTet;
  traceLayers<S>(F.trace, r, eyeTet, ids, scalar, items, count, !S::parallel(F.camera), st);
  rgba = st.acc.rgba();
  steps = st.steps;
  truncated = st.truncated;
}

/// The second pass where the first left the pixel, in the host's backends: its colour,
/// its steps added to the first pass's, and its truncation.
template <class S, class Item>
VFRAY_HD inline void traceOverlapsToo(
  const FrameParams& F, int i, int j, const Item* items, int count, glm::vec4& rgba, uint32_t& steps, bool& truncated)
{
  uint32_t more = 0;
  traceOverlappingPixel<S>(F, i, j, items, count, rgba, more, truncated);
  steps += more;
}

/// Stage 3 for one pixel, both passes: the host's backends.
template <class S>
VFRAY_HD inline void tracePixel(const FrameParams& F, int i, int j, Entry* entries, int count, glm::vec4& rgba,
  float& depth, uint32_t& steps, bool& truncated)
{
  if (tracePixelIntervals<S>(F, i, j, entries, count, rgba, depth, steps, truncated))
    traceOverlapsToo<S>(F, i, j, entries, count, rgba, steps, truncated);
}

} // namespace vfray

namespace vfray
{

/// The paper's face schedule runs stage 3 per visible face rather than per pixel: each
/// entry is traced on its own to where its ray leaves the mesh, and a last per-pixel
/// pass composites the pieces front to back. Segment is one such piece.
struct Segment
{
  float t;       ///< entry distance; +infinity for an entry the ray does not use
  float tEnd;    ///< where the piece's integration ended (its exit, or where it stopped)
  uint32_t face; ///< index into the boundary faces, which orders equal distances as Entry does
  glm::vec4 rgba;

  VFRAY_HD bool before(const Segment& o) const { return t < o.t || (t == o.t && face < o.face); }
};

/// Traces pixel `pixel`'s ray from its entry (face, t, s) through boundary face k on its
/// own, as tracePixel<S> would from there.
template <class S, class Fetch>
VFRAY_HD inline Segment traceSegment(const FrameParams& F, const RayFrame& r, int pixel, uint32_t k,
  const CrossFace& face, float t, float s, Fetch& fetch, uint32_t& steps, bool& truncated)
{
  Segment seg{ t, t, k, glm::vec4(0.0f) };
  steps = 0;
  truncated = false;
  if (t < 0.0f && !S::parallel(F.camera))
  {
    seg.t = INFINITY; // behind the eye
    return seg;
  }
  RayState st;
  st.tFar = S::depth(F.trace.depth) ? F.farDepth[pixel] / F.trace.lengthScale : INFINITY;
  if (S::depth(F.trace.depth) && t >= st.tFar)
    return seg; // counts for the depth, adds nothing
  traceFrom<S>(F.trace, r, F.trace.mesh.topo.boundary[k].tet, face, t, s, st, fetch);
  seg.rgba = st.acc.rgba();
  seg.tEnd = math::max(t, st.tCursor);
  steps = st.steps;
  truncated = st.truncated;
  return seg;
}

/// The face schedule's last pass for one pixel: sorts its segments (in place) and
/// composites them front to back after the eye's own segment, stopping where
/// tracePixel would (S: the eye's own segment). As tracePixelIntervals, returns true,
/// with depth written but not rgba, where a piece begins inside what is composited
/// (layers that overlap): the pixel is then traced again by traceOverlappingPixel.
template <class S>
VFRAY_HD inline bool compositeSegmentIntervals(const FrameParams& F, int i, int j, Segment* segs, int count,
  glm::vec4& rgba, float& depth, uint32_t& steps, bool& truncated)
{
  sortByDepth(segs, count);
  const int pixel = j * F.camera.width + i;
  RayState st;
  st.tFar = S::depth(F.trace.depth) ? F.farDepth[pixel] / F.trace.lengthScale : INFINITY;
  depth = INFINITY;
  const RayFrame r = rayFrame<S>(F.camera, i, j);
  const bool fromEye = F.eyeTet != kNoTet && traceEyePiece<S>(F, r, st);
  if (fromEye)
    depth = 0.0f;
  bool traced = fromEye, overlap = false;
  for (int k = 0; k < count; ++k)
  {
    const Segment& seg = segs[k];
    if (seg.t == INFINITY)
      break; // only unused entries follow
    if (depth == INFINITY)
      depth = math::max(seg.t, 0.0f);
    if (traced && seg.t < st.tCursor && !st.truncated)
    {
      overlap = true;
      break;
    }
    if ((S::depth(F.trace.depth) && seg.t >= st.tFar) ||
      (S::stop(F.trace.stopAlpha) && st.acc.alpha >= F.trace.stopAlpha) || st.done)
      break;
    // What the piece integrated starts at 0 where its entry lies behind a parallel
    // view's plane (st.tCursor starts there too).
    st.acc.add(glm::vec3(seg.rgba), seg.rgba.w);
    st.tCursor = math::max(st.tCursor, seg.tEnd);
    traced = true;
  }
  if (!overlap)
    rgba = st.acc.rgba();
  depth *= F.trace.lengthScale;
  steps = st.steps;
  truncated = st.truncated;
  return overlap;
}

/// The face schedule's last pass, both passes: the host's backends.
template <class S>
VFRAY_HD inline void compositeSegments(const FrameParams& F, int i, int j, Segment* segs, int count, glm::vec4& rgba,
  float& depth, uint32_t& steps, bool& truncated)
{
  if (compositeSegmentIntervals<S>(F, i, j, segs, count, rgba, depth, steps, truncated))
    traceOverlapsToo<S>(F, i, j, segs, count, rgba, steps, truncated);
}

} // namespace vfray
