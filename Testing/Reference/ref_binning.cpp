#include "ref_binning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vfref
{

namespace
{
/// Pixel margin around each projected box: generous against rounding.
constexpr double kMarginPixels = 1.0;

enum class Reach
{
  None,       ///< no pixel's ray can meet it at t > 0
  Everywhere, ///< bin in every tile
  Box,        ///< the pixels of a box
};

/// Bounding box, in continuous pixel coordinates, of the projection of the tet's part
/// that rays meet at t > 0 (a superset of it).
Reach projectedBox(const Vec3 P[4], const RayCamera& cam, double& xmin, double& xmax, double& ymin, double& ymax)
{
  double z[4];
  double maxEdge = 0.0;
  int ahead = 0; // vertices strictly in front of the eye (or the parallel start plane)
  for (int k = 0; k < 4; ++k)
  {
    z[k] = cam.viewDepth(P[k]);
    ahead += z[k] > 0.0;
    for (int m = k + 1; m < 4; ++m)
      maxEdge = std::max(maxEdge, norm(P[m] - P[k]));
  }
  if (ahead == 0)
    return Reach::None; // the whole tet is at t <= 0 along every ray

  // Perspective: the tet's part in front of the plane z = delta projects to the convex
  // hull of its clipped vertices. What lies at 0 < z < delta and projects into the image
  // (plus a margin) is within R of the eye; a tet whose box (grown by R) holds the eye
  // is a candidate everywhere.
  const double delta = 1e-6 * maxEdge;
  Vec3 pts[8];
  int n = 0;
  if (cam.parallel)
    for (int k = 0; k < 4; ++k)
      pts[n++] = P[k];
  else
  {
    const double hx = (0.5 * cam.width + 2.0 * kMarginPixels) * cam.pixelSize;
    const double hy = (0.5 * cam.height + 2.0 * kMarginPixels) * cam.pixelSize;
    const double R = 2.0 * delta * std::sqrt(1.0 + hx * hx + hy * hy);
    bool eyeInBox = true;
    const double e[3] = { cam.eye.x, cam.eye.y, cam.eye.z };
    for (int a = 0; a < 3; ++a)
    {
      double lo = INFINITY, hi = -INFINITY;
      for (int k = 0; k < 4; ++k)
      {
        const double c = a == 0 ? P[k].x : a == 1 ? P[k].y : P[k].z;
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
      eyeInBox = eyeInBox && e[a] >= lo - R && e[a] <= hi + R;
    }
    if (eyeInBox)
      return Reach::Everywhere;
    for (int k = 0; k < 4; ++k)
    {
      if (z[k] >= delta)
        pts[n++] = P[k];
      for (int m = k + 1; m < 4; ++m)
        if ((z[k] < delta) != (z[m] < delta))
        {
          const double w = (delta - z[k]) / (z[m] - z[k]);
          pts[n++] = P[k] + w * (P[m] - P[k]);
        }
    }
  }
  xmin = ymin = INFINITY;
  xmax = ymax = -INFINITY;
  for (int k = 0; k < n; ++k)
  {
    double px, py;
    if (!cam.parallel && !(cam.viewDepth(pts[k]) > 0.0))
      return Reach::Everywhere;
    cam.project(pts[k], px, py);
    if (!std::isfinite(px) || !std::isfinite(py))
      return Reach::Everywhere;
    xmin = std::min(xmin, px);
    xmax = std::max(xmax, px);
    ymin = std::min(ymin, py);
    ymax = std::max(ymax, py);
  }
  return Reach::Box;
}
} // namespace

TileBins binTets(const TetSet& tets, const vfray::HostMesh& mesh, const RayCamera& cam, int tileSize)
{
  if (cam.width > 65535 || cam.height > 65535)
    throw std::invalid_argument("reference render: image larger than 65535 pixels");
  TileBins bins;
  bins.tileSize = tileSize;
  bins.tilesX = (cam.width + tileSize - 1) / tileSize;
  bins.tilesY = (cam.height + tileSize - 1) / tileSize;
  const std::size_t numTiles = std::size_t(bins.tilesX) * std::size_t(bins.tilesY);
  const std::size_t nt = tets.geom.size();

  std::vector<Reach> reach(nt, Reach::None);
  std::vector<int> box(4 * nt, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t t = 0; t < nt; ++t)
  {
    const int64_t* ids = &mesh.tets[4 * std::size_t(tets.source[t])];
    Vec3 P[4];
    for (int k = 0; k < 4; ++k)
    {
      const float* q = &mesh.points[3 * std::size_t(ids[k])];
      P[k] = Vec3{ double(q[0]), double(q[1]), double(q[2]) };
    }
    double xmin, xmax, ymin, ymax;
    const Reach r = projectedBox(P, cam, xmin, xmax, ymin, ymax);
    if (r != Reach::Box)
    {
      reach[t] = r;
      continue;
    }
    // Pixel i's centre is at i + 0.5; keep the range inside the image before rounding.
    const double lo = -2.0, hiX = double(cam.width) + 2.0, hiY = double(cam.height) + 2.0;
    xmin = std::max(xmin - 0.5 - kMarginPixels, lo);
    ymin = std::max(ymin - 0.5 - kMarginPixels, lo);
    xmax = std::min(xmax - 0.5 + kMarginPixels, hiX);
    ymax = std::min(ymax - 0.5 + kMarginPixels, hiY);
    const int i0 = std::max(int(std::ceil(xmin)), 0);
    const int j0 = std::max(int(std::ceil(ymin)), 0);
    const int i1 = std::min(int(std::floor(xmax)), cam.width - 1);
    const int j1 = std::min(int(std::floor(ymax)), cam.height - 1);
    if (!(i0 <= i1 && j0 <= j1))
      continue;
    reach[t] = Reach::Box;
    box[4 * t + 0] = i0;
    box[4 * t + 1] = i1;
    box[4 * t + 2] = j0;
    box[4 * t + 3] = j1;
  }

  // Counting sort into tiles, serially in tet order: deterministic, ascending per tile.
  std::vector<std::size_t> count(numTiles + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (reach[t] == Reach::Everywhere)
      bins.everywhere.push_back({ uint32_t(t), 0, uint16_t(cam.width - 1), 0, uint16_t(cam.height - 1) });
    if (reach[t] != Reach::Box)
      continue;
    for (int ty = box[4 * t + 2] / tileSize; ty <= box[4 * t + 3] / tileSize; ++ty)
      for (int tx = box[4 * t + 0] / tileSize; tx <= box[4 * t + 1] / tileSize; ++tx)
        ++count[std::size_t(ty) * std::size_t(bins.tilesX) + std::size_t(tx) + 1];
  }
  for (std::size_t k = 0; k < numTiles; ++k)
    count[k + 1] += count[k];
  bins.offsets = count;
  bins.items.resize(count[numTiles]);
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (reach[t] != Reach::Box)
      continue;
    const Candidate c{ uint32_t(t), uint16_t(box[4 * t + 0]), uint16_t(box[4 * t + 1]), uint16_t(box[4 * t + 2]),
      uint16_t(box[4 * t + 3]) };
    for (int ty = c.j0 / tileSize; ty <= c.j1 / tileSize; ++ty)
      for (int tx = c.i0 / tileSize; tx <= c.i1 / tileSize; ++tx)
        bins.items[count[std::size_t(ty) * std::size_t(bins.tilesX) + std::size_t(tx)]++] = c;
  }
  return bins;
}

} // namespace vfref
