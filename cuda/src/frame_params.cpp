// Host set-up of a frame, the same for every backend: the options checked, the
// per-ray parameters on the host layout, and the tet holding a perspective eye.
#include "vfray/error.h"
#include "vfray/frame_params.h"
#include "vfray/render_options.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace vfray
{

namespace
{
/// Six times the signed volumes of tet t with p in place of each vertex: all >= 0 when
/// p is inside (positive tets); their sum is the tet's own.
void subVolumes(const Layout& layout, std::ptrdiff_t t, const glm::dvec3& p, double d[4])
{
  const glm::ivec4 ids = layout.tetList[t];
  const glm::dvec3 v0(layout.vertList[ids.x]), v1(layout.vertList[ids.y]), v2(layout.vertList[ids.z]),
    v3(layout.vertList[ids.w]);
  d[0] = glm::dot(v1 - p, glm::cross(v2 - p, v3 - p));
  d[1] = glm::dot(p - v0, glm::cross(v2 - v0, v3 - v0));
  d[2] = glm::dot(v1 - v0, glm::cross(p - v0, v3 - v0));
  d[3] = glm::dot(v1 - v0, glm::cross(v2 - v0, p - v0));
}
/// Point p's least barycentric coordinate in tet t (negative outside), or -infinity for
/// a tet of no positive volume.
double leastBarycentric(const Layout& layout, std::ptrdiff_t t, const glm::dvec3& p)
{
  double d[4];
  subVolumes(layout, t, p, d);
  const double sum = d[0] + d[1] + d[2] + d[3];
  return sum > 0.0 ? std::min(std::min(d[0], d[1]), std::min(d[2], d[3])) / sum
                   : -std::numeric_limits<double>::infinity();
}

/// The scalar at point p in tet t: its cell's, or the vertices' interpolated.
float scalarAt(const Layout& layout, std::ptrdiff_t t, const glm::dvec3& p)
{
  if (layout.stats.cellScalars)
    return layout.cellScalars[std::size_t(t)];
  double d[4];
  subVolumes(layout, t, p, d);
  const double sum = d[0] + d[1] + d[2] + d[3];
  const glm::ivec4 ids = layout.tetList[t];
  return float((d[0] * layout.vertList[ids.x].w + d[1] * layout.vertList[ids.y].w + d[2] * layout.vertList[ids.z].w +
                 d[3] * layout.vertList[ids.w].w) /
    sum);
}

/// The tets an eye on their boundary lies in (to 1e-5 of their barycentric
/// coordinates), for rays to choose from by the point `step` along them.
void eyeStar(const Layout& layout, const glm::vec3& eye, float step, FrameParams& F)
{
  const std::ptrdiff_t nt = std::ptrdiff_t(layout.tetList.size());
  const glm::dvec3 p(eye);
  const MeshView m = layout.view();
  std::vector<uint32_t> star;
  for (std::ptrdiff_t t = 0; t < nt && star.size() < std::size_t(kEyeStar); ++t)
  {
    if (m.isZeroVolume(uint32_t(t)))
      continue;
    if (leastBarycentric(layout, t, p) >= -1e-5)
      star.push_back(uint32_t(t));
  }
  F.eyeStarCount = int(star.size());
  std::copy(star.begin(), star.end(), F.eyeStar);
  for (std::size_t k = 0; k < star.size(); ++k)
  {
    F.eyeStarIds[k] = layout.tetList[std::size_t(star[k])];
    // Overlapping tets (a soup) need not agree there.
    F.eyeStarScalars[k] = scalarAt(layout, star[k], p);
  }
  F.eyeStep = step;
}
} // namespace

Camera localCamera(const LayoutFrame& frame, const Camera& world)
{
  Camera c = world;
  c.eye = frame.toLocal(glm::dvec3(world.eye));
  if (world.parallel)
    c.pixelSize = world.pixelSize / frame.scale;
  return c;
}

Camera localCamera(const LayoutFrame& frame, const CameraDesc& world)
{
  CameraDesc d = world;
  const double scale = frame.scale;
  d.position = (world.position - frame.origin) / scale;
  d.focalPoint = (world.focalPoint - frame.origin) / scale;
  d.parallelScale = world.parallelScale / scale;
  return Camera::fromDesc(d);
}

uint32_t locatePoint(const Layout& layout, const glm::vec3& point, float& scalar, double* margin)
{
  const std::ptrdiff_t nt = std::ptrdiff_t(layout.tetList.size());
  const glm::dvec3 p(point);
  uint32_t found = kNoTet; // above every tet: the least found wins
  const MeshView m = layout.view();
#pragma omp parallel for reduction(min : found) schedule(static)
  for (std::ptrdiff_t t = 0; t < nt; ++t)
  {
    if (m.isZeroVolume(uint32_t(t)))
      continue;
    double d[4];
    subVolumes(layout, t, p, d);
    if (d[0] >= 0.0 && d[1] >= 0.0 && d[2] >= 0.0 && d[3] >= 0.0)
      found = std::min(found, uint32_t(t));
  }
  if (found == kNoTet)
  {
    // None holds it exactly: an eye on a face (a boundary face of a soup of tets, say)
    // rounds to either side of it. The tet it is nearest inside of, to 1e-5 of its
    // barycentric coordinates, holds it; else it is outside, and a boundary face just
    // behind it would keep every ray from the tet in front.
    double best = -1e-5;
#pragma omp parallel
    {
      double mineBest = best;
      uint32_t mine = kNoTet;
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t t = 0; t < nt; ++t)
      {
        if (m.isZeroVolume(uint32_t(t)))
          continue;
        const double least = leastBarycentric(layout, t, p);
        if (least > mineBest)
        {
          mineBest = least;
          mine = uint32_t(t);
        }
      }
#pragma omp critical
      if (mine != kNoTet && (mineBest > best || (mineBest == best && mine < found)))
      {
        best = mineBest;
        found = mine;
      }
    }
    if (found == kNoTet)
      return kNoTet;
  }
  double d[4];
  subVolumes(layout, found, p, d);
  const double sum = d[0] + d[1] + d[2] + d[3];
  if (margin)
    *margin = std::min(std::min(d[0], d[1]), std::min(d[2], d[3])) / sum;
  scalar = scalarAt(layout, found, p);
  return found;
}

FrameParams frameParams(const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& opt)
{
  if (!(opt.earlyTermination > 0.0f && opt.earlyTermination <= 1.0f))
    throw Error("render: early termination threshold must be in (0, 1]");
  FrameParams F;
  F.trace.mesh = layout.frameView();
  F.trace.tf = tf.view();
  // A threshold of 1 is no early termination: rays go on through opaque layers, as with
  // the feature compiled out (FrameSpec::stop).
  F.trace.stopAlpha = opt.earlyTermination < 1.0f ? opt.earlyTermination : INFINITY;
  F.trace.depth = opt.farDepth != nullptr;
  F.trace.integration = opt.integration;
  F.trace.skipTransparent = opt.skipTransparent;
  F.trace.lengthScale = layout.frame.scale;
  // The table is built on the first PsiTable frame; the other modes never touch it.
  if (opt.integration == IntegrationMode::PsiTable)
    F.trace.psi = psiTableView();
  F.trace.maxSteps = opt.maxStepsPerRay
    ? opt.maxStepsPerRay
    : uint32_t(std::min<std::size_t>(2 * layout.stats.numTets + 64, std::numeric_limits<uint32_t>::max()));
  F.camera = camera;
  F.farDepth = opt.farDepth;
  F.specialise = opt.specialise;
  // A perspective eye inside the mesh starts every ray in its tet.
  if (!camera.parallel)
  {
    const glm::vec3 lo = layout.frame.boundsMin, hi = layout.frame.boundsMax;
    if (glm::all(glm::greaterThanEqual(camera.eye, lo)) && glm::all(glm::lessThanEqual(camera.eye, hi)))
    {
      if (layout.tetList.empty())
        throw Error("render: the eye is inside the bounds of a layout made without a tet list (gridLayout), "
                    "where its tet cannot be found; place the eye outside the mesh's bounds");
      double margin = 1.0;
      F.eyeTet = locatePoint(layout, camera.eye, F.eyeScalar, &margin);
      if (F.eyeTet != kNoTet)
        F.eyeIds = layout.tetList[F.eyeTet];
      if (F.eyeTet != kNoTet && margin < 1e-6)
        eyeStar(layout, camera.eye, 1e-5f * glm::length(hi - lo), F);
    }
  }
  return F;
}

} // namespace vfray
