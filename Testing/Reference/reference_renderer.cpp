// Per-pixel driver of the reference renderer and the image error metrics.
#include "reference_renderer.h"

#include "ref_binning.h"
#include "ref_camera.h"
#include "ref_quadrature.h"
#include "ref_tet.h"
#include "ref_transfer.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace vfref
{

namespace
{
/// Past this optical depth the transmittance (< 5e-18) leaves nothing visible.
constexpr double kOpaqueDepth = 40.0;

struct PixelResult
{
  double rgba[4];
  double depth;
  int segments;
  int overlaps;
};

/// How far apart two distances along a ray may be and still name one point (a shared
/// face's two ends, to rounding).
double sameTolerance(double t)
{
  return 1e-9 * std::max(1.0, std::fabs(t));
}

PixelResult renderPixel(const RayCamera& cam, const TransferEval& tf, const TetSet& tets, const int64_t* ids,
  const TileBins& bins, int i, int j, double tMax, double tolerance, std::vector<Segment>& segs, std::vector<int>& next,
  std::vector<char>& chained, std::vector<int>& heads)
{
  Vec3 origin, dir;
  cam.ray(i, j, origin, dir);
  segs.clear();
  auto test = [&](const Candidate& c) {
    Segment s;
    if (c.covers(i, j) && clipRay(tets.geom[c.tet], origin, dir, 0.0, tMax, s))
    {
      s.tet = c.tet;
      segs.push_back(s);
    }
  };
  const std::size_t tile = std::size_t(bins.tileOf(i, j));
  for (std::size_t k = bins.offsets[tile]; k < bins.offsets[tile + 1]; ++k)
    test(bins.items[k]);
  for (const Candidate& c : bins.everywhere)
    test(c);
  std::sort(segs.begin(), segs.end(),
    [](const Segment& a, const Segment& b) { return std::tie(a.tIn, a.tOut, a.tet) < std::tie(b.tIn, b.tOut, b.tet); });

  PixelResult r{ { 0.0, 0.0, 0.0, 0.0 }, std::numeric_limits<double>::infinity(), int(segs.size()), 0 };
  if (!segs.empty())
    r.depth = segs.front().tIn;
  // Segments that begin before those sorted ahead of them end: cells that overlap along
  // this ray (a shared face gives equal ends, to rounding).
  double reach = -std::numeric_limits<double>::infinity();
  for (const Segment& s : segs)
  {
    if (s.tOut > s.tIn && s.tIn < reach - sameTolerance(reach))
      ++r.overlaps;
    reach = std::max(reach, s.tOut);
  }
  // Where cells overlap, which one's scalar counts is a convention, the renderer's: the
  // ray's overlapping parts are intervals, each a chain of cells one beginning where the
  // one before ends (a face or, across a zero-volume tet, a point between them), taken
  // in the order they are entered and each integrated only past what those before
  // covered. Tets of interpenetrating layers begin where another ends only by chance.
  const std::size_t n = segs.size();
  next.assign(n, -1);
  chained.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a)
  {
    const double end = segs[a].tOut, eps = sameTolerance(end);
    auto b = std::size_t(std::lower_bound(segs.begin() + std::ptrdiff_t(a) + 1, segs.end(), end - eps,
                           [](const Segment& x, double t) { return x.tIn < t; }) -
      segs.begin());
    int best = -1, bestShared = -1;
    for (; b < n && segs[b].tIn <= end + eps; ++b)
    {
      if (chained[b])
        continue;
      int shared = 0;
      for (int u = 0; u < 4; ++u)
        for (int v = 0; v < 4; ++v)
          shared += ids[4 * std::size_t(tets.source[segs[a].tet]) + std::size_t(u)] ==
              ids[4 * std::size_t(tets.source[segs[b].tet]) + std::size_t(v)]
            ? 1
            : 0;
      if (shared > bestShared)
      {
        best = int(b);
        bestShared = shared;
      }
    }
    if (best >= 0)
    {
      next[a] = best;
      chained[std::size_t(best)] = 1;
    }
  }
  // Intervals that begin at one point (the two layers of a cut fold) are entered in the
  // order of their first cells' ids.
  heads.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (!chained[k])
      heads.push_back(int(k));
  for (std::size_t a = 0, b; a < heads.size(); a = b)
  {
    const double t = segs[std::size_t(heads[a])].tIn, eps = sameTolerance(t);
    for (b = a + 1; b < heads.size() && segs[std::size_t(heads[b])].tIn <= t + eps; ++b)
    {
    }
    std::sort(heads.begin() + std::ptrdiff_t(a), heads.begin() + std::ptrdiff_t(b),
      [&](int x, int y) { return tets.source[segs[std::size_t(x)].tet] < tets.source[segs[std::size_t(y)].tet]; });
  }
  RayAccum acc;
  double cursor = 0.0;
  for (const int head : heads)
  {
    if (acc.depth > kOpaqueDepth)
      break;
    for (int k = head; k >= 0 && acc.depth <= kOpaqueDepth; k = next[std::size_t(k)])
    {
      const Segment& s = segs[std::size_t(k)];
      const double t0 = std::max(s.tIn, cursor);
      if (!(s.tOut > t0))
        continue;
      const double len = s.tOut - s.tIn;
      const double s0 = t0 == s.tIn ? s.sIn : s.sIn + (s.sOut - s.sIn) * ((t0 - s.tIn) / len);
      integrateStretch(tf, s0, s.sOut, s.tOut - t0, tolerance, acc);
      cursor = s.tOut;
    }
  }
  r.rgba[0] = acc.rgb[0];
  r.rgba[1] = acc.rgb[1];
  r.rgba[2] = acc.rgb[2];
  r.rgba[3] = -std::expm1(-acc.depth);
  return r;
}
} // namespace

Image render(const vfray::Scene& scene, const Options& opt, const std::vector<double>* farT)
{
  const RayCamera cam = RayCamera::fromDesc(scene.camera);
  const TransferEval tf(scene.tf);
  const int W = cam.width, H = cam.height;
  const std::size_t numPixels = std::size_t(W) * std::size_t(H);
  if (farT && farT->size() != numPixels)
    throw std::invalid_argument("reference render: farT must hold width * height values");
  if (!(opt.tolerance > 0.0))
    throw std::invalid_argument("reference render: tolerance must be positive");
  const TetSet tets = prepareTets(scene.mesh);
  const TileBins bins = binTets(tets, scene.mesh, cam);

  Image img;
  img.width = W;
  img.height = H;
  img.rgba.assign(4 * numPixels, 0.0);
  img.depth.assign(numPixels, std::numeric_limits<double>::infinity());
  img.segments.assign(numPixels, 0);
  img.overlaps.assign(numPixels, 0);

  const int threads = opt.numThreads > 0 ? opt.numThreads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int j = 0; j < H; ++j)
  {
    std::vector<Segment> segs;
    std::vector<int> next;
    std::vector<char> chained;
    std::vector<int> heads;
    for (int i = 0; i < W; ++i)
    {
      const std::size_t p = std::size_t(j) * std::size_t(W) + std::size_t(i);
      const double tMax = farT ? (*farT)[p] : std::numeric_limits<double>::infinity();
      const PixelResult r =
        renderPixel(cam, tf, tets, scene.mesh.tets.data(), bins, i, j, tMax, opt.tolerance, segs, next, chained, heads);
      std::copy(r.rgba, r.rgba + 4, &img.rgba[4 * p]);
      img.depth[p] = r.depth;
      img.segments[p] = r.segments;
      img.overlaps[p] = r.overlaps;
    }
  }
  return img;
}

ImageError compare(const std::vector<double>& a, const std::vector<float>& b)
{
  if (a.size() != b.size() || a.size() % 4 != 0)
    throw std::invalid_argument("reference compare: images differ in size (or are not RGBA)");
  ImageError e{ 0.0, 0.0, 0.0, 0.0 };
  const std::size_t n = a.size() / 4;
  if (n == 0)
    return e;
  double sumRGB = 0.0, sumA = 0.0;
  bool nanRGB = false, nanA = false; // a NaN anywhere makes the metrics NaN, never hidden
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 4; ++c)
    {
      const double d = std::fabs(a[4 * p + c] - double(b[4 * p + c]));
      if (std::isnan(d))
        (c < 3 ? nanRGB : nanA) = true;
      if (c < 3)
      {
        sumRGB += d * d;
        e.maxRGB = std::max(e.maxRGB, d);
      }
      else
        sumA += d * d;
      e.maxRGBA = std::max(e.maxRGBA, d);
    }
  e.rmseRGB = std::sqrt(sumRGB / double(3 * n));
  e.rmseRGBA = std::sqrt((sumRGB + sumA) / double(4 * n));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (nanRGB)
    e.maxRGB = nan;
  if (nanRGB || nanA)
    e.maxRGBA = nan;
  return e;
}

} // namespace vfref
