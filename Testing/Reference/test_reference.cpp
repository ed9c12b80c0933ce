// Tests of the reference renderer against closed forms and independent 1D integrals.
#include "reference_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace
{

using V3 = std::array<double, 3>;
using Field = std::function<double(const V3&)>;

/// Appends an n^3-cell grid over [lo, lo + size]^3, each cell split into the 6 Kuhn tets
/// (0, e_a, e_a + e_b, 1 1 1) for every permutation (a, b, c) of the axes: conforming.
void addGrid(vfray::HostMesh& m, int n, const V3& lo, double size, const Field& f)
{
  const int64_t base = int64_t(m.numPoints());
  auto id = [&](int i, int j, int k) { return base + (int64_t(k) * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        const V3 p{ lo[0] + size * i / n, lo[1] + size * j / n, lo[2] + size * k / n };
        m.points.insert(m.points.end(), { float(p[0]), float(p[1]), float(p[2]) });
        m.scalars.push_back(float(f(p)));
      }
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms)
        {
          int c[3] = { i, j, k };
          m.tets.push_back(id(c[0], c[1], c[2]));
          for (int a = 0; a < 3; ++a)
          {
            ++c[p[a]];
            m.tets.push_back(id(c[0], c[1], c[2]));
          }
        }
}

vfray::HostMesh cube(int n, const Field& f)
{
  vfray::HostMesh m;
  addGrid(m, n, { 0, 0, 0 }, 1.0, f);
  return m;
}
Field constant(double s)
{
  return [s](const V3&) { return s; };
}

vfray::TransferFunction constantTF(V3 c, double opacity, double unitDistance)
{
  vfray::TransferFunction tf;
  tf.color = { { 0.0f, float(c[0]), float(c[1]), float(c[2]) } };
  tf.opacity = { { 0.0f, float(opacity) } };
  tf.unitDistance = float(unitDistance);
  return tf;
}

vfray::CameraDesc parallelCam(glm::dvec3 pos, glm::dvec3 focal, glm::dvec3 up, double scale, int w, int h)
{
  vfray::CameraDesc c;
  c.position = pos;
  c.focalPoint = focal;
  c.viewUp = up;
  c.parallel = true;
  c.parallelScale = scale;
  c.width = w;
  c.height = h;
  return c;
}

vfray::CameraDesc perspectiveCam(glm::dvec3 pos, glm::dvec3 focal, glm::dvec3 up, double angle, int w, int h)
{
  vfray::CameraDesc c;
  c.position = pos;
  c.focalPoint = focal;
  c.viewUp = up;
  c.viewAngle = angle;
  c.width = w;
  c.height = h;
  return c;
}

/// The ray of pixel (i, j), written out again here from the camera conventions.
void testRay(const vfray::CameraDesc& c, int i, int j, glm::dvec3& o, glm::dvec3& d)
{
  const glm::dvec3 f = glm::normalize(c.focalPoint - c.position);
  const glm::dvec3 r = glm::normalize(glm::cross(f, c.viewUp));
  const glm::dvec3 u = glm::cross(r, f);
  const double ps = c.parallel ? 2.0 * c.parallelScale / c.height
                               : 2.0 * std::tan(c.viewAngle * 3.14159265358979323846 / 360.0) / c.height;
  const double cx = (i + 0.5 - 0.5 * c.width) * ps, cy = (j + 0.5 - 0.5 * c.height) * ps;
  if (c.parallel)
  {
    o = c.position + cx * r + cy * u;
    d = f;
  }
  else
  {
    o = c.position;
    d = glm::normalize(f + cx * r + cy * u);
  }
}

/// [t0, t1] of a ray (t >= 0) in the box [lo, hi]^3; false when it misses.
bool slab(const glm::dvec3& o, const glm::dvec3& d, double lo, double hi, double& t0, double& t1)
{
  t0 = 0.0;
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0)
    {
      if (o[a] < lo || o[a] > hi)
        return false;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

std::array<double, 4> pixel(const vfref::Image& img, int i, int j)
{
  const double* p = &img.rgba[4 * (std::size_t(j) * img.width + i)];
  return { p[0], p[1], p[2], p[3] };
}

void expectPixel(const vfref::Image& img, int i, int j, V3 c, double alpha, double tol)
{
  const auto p = pixel(img, i, j);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p[k], c[k], tol) << "pixel " << i << "," << j << " channel " << k;
  EXPECT_NEAR(p[3], alpha, tol) << "pixel " << i << "," << j << " alpha";
}

/// Closed form of a constant medium over length D.
void expectConstant(const vfref::Image& img, int i, int j, V3 c, double tau, double D, double tol)
{
  const double a = -std::expm1(-tau * D);
  expectPixel(img, i, j, { c[0] * a, c[1] * a, c[2] * a }, a, tol);
}

/// Independent 1D integral: RK4 on dC/dt = c tau T, dT/dt = -tau T along one ray where
/// the scalar is s(t), split at the given t values (kinks of the transfer function).
std::array<double, 4> integrateODE(
  const std::function<double(double)>& tau, const std::function<V3(double)>& color, std::vector<double> cuts, int steps)
{
  std::sort(cuts.begin(), cuts.end());
  std::array<double, 4> y{ 0, 0, 0, 1 }; // C, T
  auto rhs = [&](double t, const std::array<double, 4>& v) {
    const double ta = tau(t);
    const V3 c = color(t);
    return std::array<double, 4>{ c[0] * ta * v[3], c[1] * ta * v[3], c[2] * ta * v[3], -ta * v[3] };
  };
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    const double h = (cuts[p + 1] - cuts[p]) / steps;
    if (!(h > 0.0))
      continue;
    // Evaluate strictly inside the piece at its ends, so steps resolve to this piece.
    auto at = [&](double t) { return std::clamp(t, cuts[p] + 1e-14 * h, cuts[p + 1] - 1e-14 * h); };
    for (int k = 0; k < steps; ++k)
    {
      const double t = cuts[p] + k * h;
      auto add = [](std::array<double, 4> a, const std::array<double, 4>& b, double s) {
        for (int q = 0; q < 4; ++q)
          a[q] += s * b[q];
        return a;
      };
      const auto k1 = rhs(at(t), y);
      const auto k2 = rhs(at(t + 0.5 * h), add(y, k1, 0.5 * h));
      const auto k3 = rhs(at(t + 0.5 * h), add(y, k2, 0.5 * h));
      const auto k4 = rhs(at(t + h), add(y, k3, h));
      for (int q = 0; q < 4; ++q)
        y[q] += h / 6.0 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
    }
  }
  return { y[0], y[1], y[2], 1.0 - y[3] };
}

/// Values as the float transfer function stores them.
double fl(double x)
{
  return double(float(x));
}
const V3 kColor{ fl(0.2), fl(0.5), fl(0.8) };

// 1. Constant field and transfer function: C (1 - exp(-tau D)).
TEST(Reference, ConstantCubeParallel)
{
  vfray::Scene sc;
  sc.mesh = cube(1, constant(0.5));
  sc.tf = constantTF(kColor, 0.7, 0.5); // tau = 1.4
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 1.0, 8, 8);
  const vfref::Image img = vfref::render(sc);
  ASSERT_EQ(img.width, 8);
  ASSERT_EQ(img.height, 8);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
    {
      const bool inside = i >= 2 && i <= 5 && j >= 2 && j <= 5; // centres at 0.125 .. 0.875
      const std::size_t p = std::size_t(j) * 8 + i;
      if (inside)
      {
        expectConstant(img, i, j, kColor, fl(0.7) / fl(0.5), 1.0, 1e-9);
        EXPECT_NEAR(img.depth[p], 4.0, 1e-12);
        EXPECT_GE(img.segments[p], 1);
      }
      else
      {
        expectPixel(img, i, j, { 0, 0, 0 }, 0.0, 0.0);
        EXPECT_TRUE(std::isinf(img.depth[p]));
        EXPECT_EQ(img.segments[p], 0);
      }
    }
}

// Rays exactly on cell faces, edges and the mesh boundary (closed tets) count once.
TEST(Reference, ConstantGridRaysOnFacesAndEdges)
{
  vfray::Scene sc;
  sc.mesh = cube(4, constant(0.5));
  sc.tf = constantTF(kColor, 0.7, 0.5);
  // Pixel centres at x, y = 0, 0.125, ..., 1: on every cell boundary of the 4^3 grid.
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 0.5625, 9, 9);
  const vfref::Image img = vfref::render(sc);
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i)
      expectConstant(img, i, j, kColor, fl(0.7) / fl(0.5), 1.0, 1e-9);
  // A ray along the main diagonal lies on an edge of all 6 tets of each cell.
  sc.camera = perspectiveCam({ 2, 2, 2 }, { 0.5, 0.5, 0.5 }, { 0, 0, 1 }, 30.0, 9, 9);
  const vfref::Image diag = vfref::render(sc);
  expectConstant(diag, 4, 4, kColor, fl(0.7) / fl(0.5), std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(diag.depth[4 * 9 + 4], std::sqrt(3.0), 1e-12);
}

// Oblique perspective views, from outside and from inside the mesh, against the slab
// length of every pixel's ray.
TEST(Reference, ConstantGridPerspective)
{
  vfray::Scene sc;
  sc.mesh = cube(3, constant(0.3));
  sc.tf = constantTF(kColor, 0.9, 0.6); // tau = 1.5
  const vfray::CameraDesc cams[2] = {
    perspectiveCam({ 2.3, 1.7, 3.1 }, { 0.5, 0.5, 0.5 }, { 0, 1, 0 }, 40.0, 33, 29),
    perspectiveCam({ 0.4, 0.55, 0.45 }, { 0.5, 0.5, -1 }, { 0, 1, 0 }, 100.0, 17, 17),
  };
  for (const auto& cam : cams)
  {
    sc.camera = cam;
    const vfref::Image img = vfref::render(sc);
    int hit = 0;
    for (int j = 0; j < cam.height; ++j)
      for (int i = 0; i < cam.width; ++i)
      {
        glm::dvec3 o, d;
        testRay(cam, i, j, o, d);
        double t0, t1;
        const double D = slab(o, d, 0.0, 1.0, t0, t1) ? t1 - t0 : 0.0;
        hit += D > 0.0;
        expectConstant(img, i, j, kColor, fl(0.9) / fl(0.6), D, 1e-9);
        if (D > 0.0)
        {
          EXPECT_NEAR(img.depth[std::size_t(j) * cam.width + i], t0, 1e-9);
        }
      }
    EXPECT_GT(hit, 20);
  }
}

// A very opaque medium needs many quadrature sub-intervals.
TEST(Reference, HighAttenuationConverges)
{
  vfray::Scene sc;
  sc.mesh = cube(1, constant(0.5));
  sc.tf = constantTF(kColor, 1.0, 1.0 / 300.0); // tau = 300
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 0.5, 4, 4);
  const vfref::Image img = vfref::render(sc);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      expectConstant(img, i, j, kColor, 1.0 / fl(1.0 / 300.0), 1.0, 1e-9);
}

// 2. f = x: along -z the scalar is constant, so the constant closed form holds per pixel.
TEST(Reference, LinearFieldAlongZ)
{
  vfray::Scene sc;
  sc.mesh = cube(2, [](const V3& p) { return p[0]; });
  sc.tf.color = { { 0.0f, 0.0f, 1.0f, 0.5f }, { 1.0f, 1.0f, 0.0f, 0.5f } }; // (s, 1 - s, 0.5)
  sc.tf.opacity = { { 0.0f, 0.0f }, { 1.0f, 1.0f } };                       // tau = s
  sc.tf.unitDistance = 1.0f;
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 0.5, 8, 8);
  const vfref::Image img = vfref::render(sc);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
    {
      const double x = (i + 0.5) / 8.0;
      expectConstant(img, i, j, { x, 1 - x, 0.5 }, x, 1.0, 1e-9);
    }
}

// f = x viewed along -x: tau = 1 - u along the ray; closed forms through the integral
// of exp(-(u - u^2 / 2)) (Simpson, 20000 intervals).
TEST(Reference, LinearFieldAlongX)
{
  vfray::Scene sc;
  sc.mesh = cube(2, [](const V3& p) { return p[0]; });
  sc.tf.color = { { 1.0f, 1.0f, 0.0f, 0.5f }, { 0.0f, 0.0f, 1.0f, 0.5f } }; // unsorted
  sc.tf.opacity = { { 1.0f, 1.0f }, { 0.0f, 0.0f } };
  sc.tf.unitDistance = 1.0f;
  sc.camera = parallelCam({ 5, 0.5, 0.5 }, { 0, 0.5, 0.5 }, { 0, 0, 1 }, 0.5, 6, 6);
  const vfref::Image img = vfref::render(sc);
  const int n = 20000;
  double I = 0.0;
  for (int k = 0; k <= n; ++k)
  {
    const double u = double(k) / n;
    I += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * std::exp(-(u - 0.5 * u * u));
  }
  I /= 3.0 * n;
  const double alpha = 1.0 - std::exp(-0.5);
  const double r = 1.0 - I;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i)
    {
      expectPixel(img, i, j, { r, alpha - r, 0.5 * alpha }, alpha, 1e-9);
      EXPECT_NEAR(img.depth[std::size_t(j) * 6 + i], 4.0, 1e-12);
    }
}

// Steps in both functions (two points at one scalar), given unsorted.
TEST(Reference, StepTransferFunction)
{
  vfray::Scene sc;
  sc.mesh = cube(2, [](const V3& p) { return p[0]; });
  // Red below 0.5, blue above (left limit red, right limit blue).
  sc.tf.color = { { 0.5f, 1.0f, 0.0f, 0.0f }, { 0.5f, 0.0f, 0.0f, 1.0f } };
  // Sorted (stably): (0, 0), (0.5, 1), (0.5, 0), (1, 1): tau = 2x below 0.5, 2x - 1 above.
  sc.tf.opacity = { { 0.5f, 1.0f }, { 1.0f, 1.0f }, { 0.5f, 0.0f }, { 0.0f, 0.0f } };
  sc.tf.unitDistance = 1.0f;
  sc.camera = parallelCam({ 5, 0.5, 0.5 }, { 0, 0.5, 0.5 }, { 0, 0, 1 }, 0.5, 4, 4);
  const vfref::Image img = vfref::render(sc);
  // Blue half first (depth 1/4), then the red half (depth 1/4).
  const double a = -std::expm1(-0.25), T = std::exp(-0.25);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      expectPixel(img, i, j, { T * a, 0.0, a }, 1.0 - T * T, 1e-9);
}

// A general linear field and a transfer function with several pieces, oblique
// perspective rays across many tets, against an RK4 solution of the ODE per ray.
TEST(Reference, LinearFieldObliqueAgainstODE)
{
  // Dyadic grid and coefficients, so the float point scalars are exact.
  const double g[4] = { 0.25, 0.5, -0.125, 0.25 }; // s in [0.125, 1]
  vfray::Scene sc;
  sc.mesh = cube(4, [&](const V3& p) { return g[0] * p[0] + g[1] * p[1] + g[2] * p[2] + g[3]; });
  sc.tf.color = { { 0.0f, 1, 0, 0 }, { 0.5f, 0, 1, 0 }, { 1.0f, 0, 0, 1 } };
  sc.tf.opacity = { { 0.0f, 0.1f }, { 0.25f, 0.9f }, { 0.625f, 0.2f }, { 1.0f, 0.7f } };
  sc.tf.unitDistance = 0.4f;
  sc.camera = perspectiveCam({ 1.9, -0.7, 2.4 }, { 0.5, 0.5, 0.5 }, { 0, 0, 1 }, 45.0, 15, 13);
  const vfref::Image img = vfref::render(sc);

  auto lerp = [](const std::vector<std::pair<double, std::vector<double>>>& pts, double s, int c) {
    if (s <= pts.front().first)
      return pts.front().second[c];
    for (std::size_t k = 0; k + 1 < pts.size(); ++k)
      if (s <= pts[k + 1].first)
        return pts[k].second[c] +
          (pts[k + 1].second[c] - pts[k].second[c]) * (s - pts[k].first) / (pts[k + 1].first - pts[k].first);
    return pts.back().second[c];
  };
  const std::vector<std::pair<double, std::vector<double>>> col = { { 0.0, { 1, 0, 0 } }, { 0.5, { 0, 1, 0 } },
    { 1.0, { 0, 0, 1 } } };
  const std::vector<std::pair<double, std::vector<double>>> op = { { 0.0, { fl(0.1) } }, { 0.25, { fl(0.9) } },
    { 0.625, { fl(0.2) } }, { 1.0, { fl(0.7) } } };
  const double invUnit = 1.0 / double(0.4f);
  int hit = 0;
  for (int j = 0; j < sc.camera.height; ++j)
    for (int i = 0; i < sc.camera.width; ++i)
    {
      glm::dvec3 o, d;
      testRay(sc.camera, i, j, o, d);
      double t0, t1;
      if (!slab(o, d, 0.0, 1.0, t0, t1))
      {
        expectPixel(img, i, j, { 0, 0, 0 }, 0.0, 0.0);
        continue;
      }
      ++hit;
      auto sAt = [&](double t) {
        const glm::dvec3 x = o + t * d;
        return g[0] * x.x + g[1] * x.y + g[2] * x.z + g[3];
      };
      std::vector<double> cuts{ t0, t1 };
      const double ds = sAt(1.0) - sAt(0.0);
      for (double b : { 0.25, 0.5, 0.625 })
      {
        const double t = (b - sAt(0.0)) / ds;
        if (t > t0 && t < t1)
          cuts.push_back(t);
      }
      const auto ref = integrateODE([&](double t) { return lerp(op, sAt(t), 0) * invUnit; },
        [&](double t) {
          const double s = sAt(t);
          return V3{ lerp(col, s, 0), lerp(col, s, 1), lerp(col, s, 2) };
        },
        cuts, 400);
      expectPixel(img, i, j, { ref[0], ref[1], ref[2] }, ref[3], 1e-9);
    }
  EXPECT_GT(hit, 30);
}

// 3. Inverted tets give the same image; zero-volume tets change nothing.
TEST(Reference, InvertedAndZeroVolumeTets)
{
  vfray::Scene sc;
  sc.mesh = cube(2, [](const V3& p) { return 0.2 + 0.6 * p[0] * 0.5 + 0.3 * p[1]; });
  sc.tf.color = { { 0.0f, 1, 0, 0 }, { 1.0f, 0, 0, 1 } };
  sc.tf.opacity = { { 0.0f, 0.2f }, { 1.0f, 0.9f } };
  const vfray::CameraDesc cams[2] = {
    perspectiveCam({ 1.9, -0.7, 2.4 }, { 0.5, 0.5, 0.5 }, { 0, 0, 1 }, 45.0, 15, 13),
    // The centre row lies in the plane z = 0.5 of the flat tets below.
    parallelCam({ 5, 0.5, 0.5 }, { 0, 0.5, 0.5 }, { 0, 0, 1 }, 0.6, 5, 5),
  };
  for (const auto& cam : cams)
  {
    sc.camera = cam;
    const vfref::Image base = vfref::render(sc);

    vfray::Scene inv = sc;
    for (std::size_t t = 0; t < inv.mesh.numTets(); t += 1 + t % 2) // most tets
      std::swap(inv.mesh.tets[4 * t], inv.mesh.tets[4 * t + 1]);
    const vfref::Image a = vfref::render(inv);

    vfray::Scene zero = sc;
    const int64_t p0 = int64_t(zero.mesh.numPoints());
    for (auto q : { V3{ 0.1, 0.1, 0.5 }, V3{ 0.9, 0.1, 0.5 }, V3{ 0.1, 0.9, 0.5 }, V3{ 0.9, 0.9, 0.5 } })
    {
      zero.mesh.points.insert(zero.mesh.points.end(), { float(q[0]), float(q[1]), float(q[2]) });
      zero.mesh.scalars.push_back(0.95f);
    }
    zero.mesh.tets.insert(zero.mesh.tets.end(), { p0, p0 + 1, p0 + 2, p0 + 3 }); // coplanar
    zero.mesh.tets.insert(zero.mesh.tets.end(), { p0, p0 + 1, p0 + 1, p0 + 2 }); // repeated point
    zero.mesh.tets.insert(zero.mesh.tets.end(), { 0, 1, 2, p0 });                // collinear base
    const vfref::Image b = vfref::render(zero);

    for (std::size_t k = 0; k < base.rgba.size(); ++k)
    {
      EXPECT_NEAR(a.rgba[k], base.rgba[k], 1e-14);
      EXPECT_EQ(b.rgba[k], base.rgba[k]);
    }
    EXPECT_EQ(a.segments, base.segments);
    EXPECT_EQ(b.segments, base.segments);
    double sum = 0.0;
    for (double v : base.rgba)
      sum += v;
    EXPECT_GT(sum, 1.0);
  }
}

// 4. farT at the middle of the cube halves the path; before it, nothing.
TEST(Reference, FarLimit)
{
  vfray::Scene sc;
  sc.mesh = cube(2, constant(0.5));
  sc.tf = constantTF(kColor, 0.7, 0.5);
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 0.5, 4, 4);
  std::vector<double> farT(16, 4.5); // entry at t = 4, exit at 5
  farT[5] = 3.0;
  const vfref::Image img = vfref::render(sc, {}, &farT);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
    {
      const std::size_t p = std::size_t(j) * 4 + i;
      if (p == 5)
      {
        expectPixel(img, i, j, { 0, 0, 0 }, 0.0, 0.0);
        EXPECT_EQ(img.segments[p], 0);
        EXPECT_TRUE(std::isinf(img.depth[p]));
      }
      else
        expectConstant(img, i, j, kColor, fl(0.7) / fl(0.5), 0.5, 1e-9);
    }
  std::vector<double> wrong(3, 1.0);
  EXPECT_THROW(vfref::render(sc, {}, &wrong), std::invalid_argument);
}

// 5. Two separate cubes one behind the other: front + T_front * back.
TEST(Reference, TwoPiecesFrontToBack)
{
  vfray::Scene sc;
  addGrid(sc.mesh, 1, { 0, 0, 0 }, 1.0, constant(0.2));
  addGrid(sc.mesh, 2, { 0, 0, -3 }, 1.0, constant(0.8));
  sc.tf.color = { { 0.0f, 0.0f, 1.0f, 0.3f }, { 1.0f, 1.0f, 0.0f, 0.3f } }; // (s, 1 - s, 0.3)
  sc.tf.opacity = { { 0.0f, 0.0f }, { 1.0f, 1.0f } };                       // tau = s
  sc.tf.unitDistance = 1.0f;
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 0.5, 4, 4);
  const vfref::Image img = vfref::render(sc);
  const double sA = double(0.2f), sB = double(0.8f);
  const double aA = -std::expm1(-sA), aB = -std::expm1(-sB), TA = std::exp(-sA);
  const V3 c{ sA * aA + TA * sB * aB, (1 - sA) * aA + TA * (1 - sB) * aB, fl(0.3) * (aA + TA * aB) };
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
    {
      expectPixel(img, i, j, c, -std::expm1(-(sA + sB)), 1e-9);
      EXPECT_GE(img.segments[std::size_t(j) * 4 + i], 3);
      EXPECT_NEAR(img.depth[std::size_t(j) * 4 + i], 4.0, 1e-12);
    }
}

// The parallel start plane clips away what lies behind it.
TEST(Reference, ParallelStartPlaneClips)
{
  vfray::Scene sc;
  sc.mesh = cube(2, constant(0.5));
  sc.tf = constantTF(kColor, 0.7, 0.5);
  sc.camera = parallelCam({ 0.5, 0.5, 0.25 }, { 0.5, 0.5, -1 }, { 0, 1, 0 }, 0.5, 4, 4);
  const vfref::Image img = vfref::render(sc);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
    {
      expectConstant(img, i, j, kColor, fl(0.7) / fl(0.5), 0.25, 1e-9);
      EXPECT_EQ(img.depth[std::size_t(j) * 4 + i], 0.0);
    }
}

TEST(Reference, DeterministicForAnyThreadCount)
{
  vfray::Scene sc;
  sc.mesh = cube(4, [](const V3& p) { return p[0] * p[1] + 0.5 * p[2]; });
  sc.tf.color = { { 0.0f, 1, 0, 0 }, { 0.7f, 0, 1, 0 }, { 1.5f, 0, 0, 1 } };
  sc.tf.opacity = { { 0.0f, 0.0f }, { 0.4f, 0.8f }, { 1.5f, 0.3f } };
  sc.camera = perspectiveCam({ 2.1, 1.3, -1.6 }, { 0.5, 0.5, 0.5 }, { 0, 1, 0 }, 35.0, 40, 31);
  vfref::Options one, two;
  one.numThreads = 1;
  two.numThreads = 2;
  const vfref::Image a = vfref::render(sc, one), b = vfref::render(sc, two);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.segments, b.segments);
}

TEST(Reference, InvalidInputThrows)
{
  vfray::Scene sc;
  sc.mesh = cube(1, constant(0.5));
  sc.tf = constantTF(kColor, 0.7, 0.5);
  sc.camera = parallelCam({ 0.5, 0.5, 5 }, { 0.5, 0.5, 0 }, { 0, 1, 0 }, 1.0, 4, 4);
  vfray::Scene bad = sc;
  bad.mesh.tets[3] = 100;
  EXPECT_THROW(vfref::render(bad), std::invalid_argument);
  bad = sc;
  bad.tf.opacity.clear();
  EXPECT_THROW(vfref::render(bad), std::invalid_argument);
  bad = sc;
  bad.camera.viewUp = { 0, 0, 1 };
  EXPECT_THROW(vfref::render(bad), std::invalid_argument);
}

TEST(Reference, CompareMetrics)
{
  const std::vector<double> a{ 0.5, 0.5, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0 };
  const std::vector<float> b{ 0.5f, 0.5f, 0.25f, 0.5f, 0.0f, 0.0f, 0.0f, 0.0f };
  const vfref::ImageError e = vfref::compare(a, b);
  EXPECT_DOUBLE_EQ(e.maxRGB, 0.25);
  EXPECT_DOUBLE_EQ(e.maxRGBA, 0.5);
  EXPECT_DOUBLE_EQ(e.rmseRGB, std::sqrt(0.0625 / 6.0));
  EXPECT_DOUBLE_EQ(e.rmseRGBA, std::sqrt((0.0625 + 0.25) / 8.0));
  std::vector<float> c = b;
  c[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(vfref::compare(a, c).maxRGB));
  EXPECT_THROW(vfref::compare(a, std::vector<float>(4)), std::invalid_argument);
}

} // namespace
