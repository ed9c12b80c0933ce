#include "ref_tet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace vfref
{

TetSet prepareTets(const vfray::HostMesh& mesh)
{
  const std::size_t np = mesh.scalars.size();
  if (mesh.points.size() != 3 * np)
    throw std::invalid_argument("reference mesh: points and scalars differ in count");
  if (mesh.tets.size() % 4 != 0)
    throw std::invalid_argument("reference mesh: tet array size is not a multiple of 4");
  const std::size_t nt = mesh.tets.size() / 4;
  if (nt > std::size_t(std::numeric_limits<uint32_t>::max()))
    throw std::invalid_argument("reference mesh: too many tets");
  for (std::size_t p = 0; p < np; ++p)
    if (!std::isfinite(mesh.points[3 * p]) || !std::isfinite(mesh.points[3 * p + 1]) ||
      !std::isfinite(mesh.points[3 * p + 2]) || !std::isfinite(mesh.scalars[p]))
      throw std::invalid_argument("reference mesh: NaN or infinite value at point " + std::to_string(p));
  for (std::size_t k = 0; k < mesh.tets.size(); ++k)
    if (mesh.tets[k] < 0 || std::size_t(mesh.tets[k]) >= np)
      throw std::invalid_argument("reference mesh: tet " + std::to_string(k / 4) + " has an out-of-range point id");

  auto point = [&](int64_t id) {
    const float* q = &mesh.points[3 * std::size_t(id)];
    return Vec3{ double(q[0]), double(q[1]), double(q[2]) };
  };

  std::vector<TetGeom> geom(nt);
  std::vector<char> keep(nt, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t t = 0; t < nt; ++t)
  {
    const int64_t* ids = &mesh.tets[4 * t];
    Vec3 P[4];
    for (int k = 0; k < 4; ++k)
      P[k] = point(ids[k]);
    double maxEdge2 = 0.0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        maxEdge2 = std::max(maxEdge2, dot(P[b] - P[a], P[b] - P[a]));
    const double vol6 = dot(cross(P[1] - P[0], P[2] - P[0]), P[3] - P[0]);
    const double maxEdge = std::sqrt(maxEdge2);
    if (!(std::fabs(vol6) > kZeroVolumeRelative * maxEdge * maxEdge * maxEdge))
      continue; // zero volume (also a repeated point)

    TetGeom& g = geom[t];
    bool ok = true;
    for (int k = 0; k < 4; ++k)
    {
      int64_t f[3];
      for (int m = 0, c = 0; m < 4; ++m)
        if (m != k)
          f[c++] = ids[m];
      std::sort(f, f + 3);
      const Vec3 a = point(f[0]);
      Vec3 n = cross(point(f[1]) - a, point(f[2]) - a);
      double h = dot(n, P[k] - a);
      if (h > 0.0)
      {
        n = -n;
        h = -h;
      }
      if (!(h < 0.0))
        ok = false;
      g.n[k] = n;
      g.p0[k] = a;
      g.invH[k] = 1.0 / h;
      g.s[k] = double(mesh.scalars[std::size_t(ids[k])]);
    }
    keep[t] = ok ? 1 : 0;
  }

  TetSet set;
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (!keep[t])
    {
      ++set.numZeroVolume;
      continue;
    }
    set.geom.push_back(geom[t]);
    set.source.push_back(uint32_t(t));
  }
  return set;
}

bool clipRay(const TetGeom& g, const Vec3& origin, const Vec3& dir, double tMin, double tMax, Segment& seg)
{
  double num[4], den[4];
  double tIn = tMin, tOut = tMax;
  for (int k = 0; k < 4; ++k)
  {
    // Plane value along the ray: num + t den; inside where <= 0.
    num[k] = dot(g.n[k], origin - g.p0[k]);
    den[k] = dot(g.n[k], dir);
    if (den[k] > 0.0)
      tOut = std::min(tOut, -num[k] / den[k]);
    else if (den[k] < 0.0)
      tIn = std::max(tIn, -num[k] / den[k]);
    else if (num[k] > 0.0)
      return false;
    if (tIn > tOut)
      return false;
  }
  if (!(tIn < tOut))
    return false;

  // Barycentric coordinates at both ends, normalised to sum 1.
  auto scalarAt = [&](double t) {
    double sum = 0.0, ws = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      const double lambda = std::max((num[k] + t * den[k]) * g.invH[k], 0.0);
      sum += lambda;
      ws += lambda * g.s[k];
    }
    return sum > 0.0 ? ws / sum : 0.25 * (g.s[0] + g.s[1] + g.s[2] + g.s[3]);
  };
  seg.tIn = tIn;
  seg.tOut = tOut;
  seg.sIn = scalarAt(tIn);
  seg.sOut = scalarAt(tOut);
  return true;
}

} // namespace vfref
