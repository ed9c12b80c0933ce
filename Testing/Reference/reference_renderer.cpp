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

/// The scalar at t of segment s (linear along it).
double scalarAt(const Segment& s, double t)
{
  return s.sIn + (s.sOut - s.sIn) * ((t - s.tIn) / (s.tOut - s.tIn));
}

/// Integrates [a, b], which every segment of `held` holds: the upper envelope of their
/// scalars (lines over [a, b]), piece by piece where one rises above another.
void integrateEnvelope(const TransferEval& tf, const std::vector<Segment>& segs, const std::vector<int>& held, double a,
  double b, double tolerance, RayAccum& acc)
{
  const std::size_t n = held.size();
  std::vector<double> va(n), vb(n);
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    va[i] = scalarAt(segs[std::size_t(held[i])], a);
    vb[i] = scalarAt(segs[std::size_t(held[i])], b);
    if (va[i] > va[w] || (va[i] == va[w] && vb[i] > vb[w]))
      w = i;
  }
  double x = a;
  for (std::size_t piece = 0; piece <= n; ++piece)
  {
    double c = b;
    std::size_t next = n;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (i == w || !(vb[i] > vb[w]))
        continue;
      const double da = va[w] - va[i], db = vb[i] - vb[w];
      const double tc = da > 0.0 ? std::clamp(a + (b - a) * (da / (da + db)), x, b) : x;
      if (next == n || tc < c)
      {
        c = tc;
        next = i;
      }
    }
    const double len = b - a;
    const double sx = va[w] + (vb[w] - va[w]) * ((x - a) / len), sc = va[w] + (vb[w] - va[w]) * ((c - a) / len);
    if (c > x)
      integrateStretch(tf, sx, sc, c - x, tolerance, acc);
    if (next == n)
      return;
    x = c;
    w = next;
  }
}

PixelResult renderPixel(const RayCamera& cam, const TransferEval& tf, const TetSet& tets, const TileBins& bins, int i,
  int j, double tMax, double tolerance, std::vector<Segment>& segs, std::vector<double>& events, std::vector<int>& held)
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
  // Where cells overlap, each point takes the largest scalar of the cells holding it,
  // and counts once. The ray is cut at every cell's ends; each stretch between two cuts
  // is held by the cells that begin at or before it and end at or after it.
  events.clear();
  for (const Segment& s : segs)
  {
    events.push_back(s.tIn);
    events.push_back(s.tOut);
  }
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end()), events.end());
  RayAccum acc;
  std::size_t begun = 0; // segments with tIn at or before the stretch's start
  held.clear();
  for (std::size_t e = 0; e + 1 < events.size() && acc.depth <= kOpaqueDepth; ++e)
  {
    const double a = events[e], b = events[e + 1];
    for (; begun < segs.size() && segs[begun].tIn <= a; ++begun)
      held.push_back(int(begun));
    held.erase(
      std::remove_if(held.begin(), held.end(), [&](int k) { return segs[std::size_t(k)].tOut < b; }), held.end());
    if (held.size() == 1)
    {
      const Segment& s = segs[std::size_t(held[0])];
      integrateStretch(
        tf, a == s.tIn ? s.sIn : scalarAt(s, a), b == s.tOut ? s.sOut : scalarAt(s, b), b - a, tolerance, acc);
    }
    else if (!held.empty())
      integrateEnvelope(tf, segs, held, a, b, tolerance, acc);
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
    std::vector<double> events;
    std::vector<int> held;
    for (int i = 0; i < W; ++i)
    {
      const std::size_t p = std::size_t(j) * std::size_t(W) + std::size_t(i);
      const double tMax = farT ? (*farT)[p] : std::numeric_limits<double>::infinity();
      const PixelResult r = renderPixel(cam, tf, tets, bins, i, j, tMax, opt.tolerance, segs, events, held);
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
