// Shared pieces of the image tests: render a scene with the library, render it with the
// reference, compare.
#pragma once

#include "ref_analytic.h"
#include "ref_camera.h"
#include "ref_quadrature.h"
#include "reference_renderer.h"

#include "vfray/generate.h"
#include "vfray/backend_cuda.h"
#include "vfray/backend_openmp.h"
#include "vfray/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace vfray_test
{

/// The unit cube as a 4 x 4 x 4 grid of tets with a linear field, seen from `eye` down
/// the z axis (onto eye.x, eye.y, 0) in 33 x 33 pixels. The angle puts the vertices of
/// the plane at distance 1 in front of the eye on pixel centres: vertex x = k / 4 at
/// (x - eye.x) * 32 + 16.5, centre 8k + 0.5 for the eye shifted by vertexGridShifts().
inline vfray::Scene vertexGridScene(const glm::dvec3& eye)
{
  vfray::Scene s;
  s.mesh = vfray::structuredTets(
    4, 4, 4, vfray::HexSplit::Six, vfray::unitCube, [](const glm::dvec3& p) { return p.x + 2.0 * p.y + 3.0 * p.z; });
  s.tf = vfray::rainbowTF(0.0f, 6.0f, 0.9f, 0.7f);
  s.camera.position = eye;
  s.camera.focalPoint = glm::dvec3(eye.x, eye.y, 0.0);
  s.camera.width = s.camera.height = 33;
  s.camera.viewAngle = 2.0 * std::atan(33.0 / 64.0) * 180.0 / 3.14159265358979323846;
  return s;
}

/// Shifts of vertexGridScene's eye from above the cube's centre by whole pixels: none,
/// onto the plane y = 0, and beside the cube.
inline std::array<glm::dvec3, 3> vertexGridShifts()
{
  return { glm::dvec3(0.0), glm::dvec3(0.25, -0.5, 0.0), glm::dvec3(-0.75, 0.0, 0.0) };
}

/// The backend and schedule image tests run on: VFRAY_TEST_BACKEND (openmp, the
/// default, or cuda) and VFRAY_TEST_SCHEDULE (pixel, the default, or face).
inline vfray::Backend testBackend()
{
  const char* b = std::getenv("VFRAY_TEST_BACKEND");
  return b && *b ? vfray::parseBackend(b) : vfray::Backend::OpenMP;
}
inline vfray::Schedule testSchedule()
{
  const char* s = std::getenv("VFRAY_TEST_SCHEDULE");
  return s && *s ? vfray::parseSchedule(s) : vfray::Schedule::Pixel;
}

inline std::vector<float> flat(const vfray::Image& img)
{
  std::vector<float> v(4 * img.rgba.size());
  std::memcpy(v.data(), img.rgba.data(), v.size() * sizeof(float));
  return v;
}

/// Pixels a comparison leaves out: those where `overlaps` (the reference's count of
/// cells overlapping along each ray, or null: none) is positive.
inline bool leftOut(const std::vector<int>* overlaps, std::size_t p)
{
  return overlaps && (*overlaps)[p] > 0;
}

/// RMSE over RGBA of two images of one size, over the pixels not left out.
inline double rmse(const vfray::Image& a, const vfray::Image& b, const std::vector<int>* overlaps = nullptr)
{
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t p = 0; p < a.rgba.size(); ++p)
  {
    if (leftOut(overlaps, p))
      continue;
    ++n;
    for (int k = 0; k < 4; ++k)
    {
      const double d = double(a.rgba[p][k]) - double(b.rgba[p][k]);
      sum += d * d;
    }
  }
  return n ? std::sqrt(sum / (4.0 * double(n))) : 0.0;
}

/// Largest RGBA difference of two images of one size, over the pixels not left out.
inline double maxDifference(const vfray::Image& a, const vfray::Image& b, const std::vector<int>* overlaps = nullptr)
{
  double worst = 0.0;
  for (std::size_t p = 0; p < a.rgba.size(); ++p)
    if (!leftOut(overlaps, p))
      for (int k = 0; k < 4; ++k)
        worst = std::max(worst, std::abs(double(a.rgba[p][k]) - double(b.rgba[p][k])));
  return worst;
}

/// Renders with the test backend. On CUDA the frame is also rendered on OpenMP and
/// the two must agree (RGBA RMSE 1e-5, depth of the same pixels hit), so every image
/// test checks the backends against each other as well as against its own reference.
/// `camera`: a vfray::Camera or a vfray::CameraDesc. `overlaps` (the reference's, or
/// null) leaves out of that check the pixels whose rays meet overlapping cells (a soup, a
/// tangled mesh): there which cell counts is a convention, and the order in which the
/// two backends sort tied entries need not be the same.
template <class Cam>
vfray::Image renderLayout(const vfray::Layout& layout, const vfray::TFTable& tf, const Cam& camera,
  vfray::RenderOptions opt = {}, vfray::RenderStats* stats = nullptr, const std::vector<int>* overlaps = nullptr)
{
  vfray::Image img;
  if (testBackend() != vfray::Backend::CUDA)
  {
    if (std::getenv("VFRAY_TEST_SCHEDULE"))
      opt.schedule = testSchedule();
    vfray::OpenMPRenderer r;
    r.render(layout, tf, camera, opt, img, stats);
    return img;
  }
  opt.schedule = testSchedule();
  vfray::CudaRenderer cuda;
  cuda.render(layout, tf, camera, opt, img, stats);
  vfray::Image cpu;
  vfray::RenderStats cpuStats;
  vfray::OpenMPRenderer().render(layout, tf, camera, opt, cpu, &cpuStats);
  // The face schedule terminates each piece of a ray on its own opacity, which may keep
  // up to 1 - earlyTermination more of a pixel (test_face_schedule); the images are
  // otherwise the same up to float rounding.
  const bool exact = opt.schedule == vfray::Schedule::Pixel || opt.earlyTermination == 1.0f;
  if (exact)
  {
    EXPECT_LE(rmse(img, cpu, overlaps), 1e-5)
      << "CUDA (" << vfray::scheduleName(opt.schedule) << ") and OpenMP images differ";
  }
  else
  {
    EXPECT_LE(maxDifference(img, cpu, overlaps), 1.0 - double(opt.earlyTermination) + 1e-5)
      << "CUDA (face) and OpenMP images differ by more than early termination allows";
  }
  std::size_t depthMismatch = 0;
  for (std::size_t p = 0; p < img.depth.size(); ++p)
    depthMismatch += leftOut(overlaps, p) ? 0 : (img.depth[p] < INFINITY) != (cpu.depth[p] < INFINITY) ? 1 : 0;
  EXPECT_EQ(depthMismatch, 0u) << "pixels hit on one backend only";
  if (stats)
  {
    EXPECT_EQ(stats->raysHit, cpuStats.raysHit);
  }
  return img;
}

/// The default scene's shell at `n` (its mesh, a rainbow transfer function, a 64 x 48
/// orbit view) and its layout: the CUDA backend's tests' scene.
struct ShellFixture
{
  vfray::Scene s;
  vfray::Layout layout;
  explicit ShellFixture(int n = 8)
  {
    s.mesh = vfray::defaultSceneMesh(n);
    const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
    s.tf = vfray::rainbowTF(*range.first, *range.second, 0.6f, 0.2f);
    s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 64, 48);
    layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  }
};

/// renderLayout on the scene's own layout, transfer function and camera.
inline vfray::Image renderLibrary(
  const vfray::Scene& s, vfray::RenderOptions opt = {}, vfray::RenderStats* stats = nullptr)
{
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  return renderLayout(layout, vfray::TFTable(s.tf), vfray::Camera::fromDesc(s.camera), opt, stats);
}

/// Every value finite, and every pixel the reference covers covered here too.
inline void expectSaneAgainst(const std::vector<double>& ref, const vfray::Image& img)
{
  std::size_t nonFinite = 0, lost = 0;
  for (std::size_t p = 0; p < img.rgba.size(); ++p)
  {
    for (int k = 0; k < 4; ++k)
      nonFinite += std::isfinite(img.rgba[p][k]) ? 0 : 1;
    if (ref[4 * p + 3] > 1e-6 && !(img.rgba[p].w > 0.0f))
      ++lost;
  }
  EXPECT_EQ(nonFinite, 0u);
  EXPECT_EQ(lost, 0u) << "pixels the reference covers left empty";
}

/// Renders with both, checks sanity, returns the error.
inline vfref::ImageError compareWithReference(
  const vfray::Scene& s, vfray::RenderOptions opt = {}, const std::vector<double>* farT = nullptr)
{
  std::vector<float> far;
  if (farT)
  {
    far.assign(farT->begin(), farT->end());
    opt.farDepth = far.data();
  }
  const vfray::Image img = renderLibrary(s, opt);
  const vfref::Image ref = vfref::render(s, {}, farT);
  expectSaneAgainst(ref.rgba, img);
  return vfref::compare(ref.rgba, flat(img));
}

/// The largest colour change inside one transfer-function piece over one tet's scalar
/// range: what any segment's |c_b - c_f| can be.
inline double maxSegmentColourChange(const vfray::Scene& s)
{
  const std::vector<vfray::TFNode> n = vfray::TFTable(s.tf).nodes();
  double slope = 0.0; // colour per unit scalar, the steepest piece
  for (std::size_t k = 0; k + 1 < n.size(); ++k)
    if (n[k + 1].s > n[k].s)
      for (int c = 0; c < 3; ++c)
        slope = std::max(slope, double(std::fabs(n[k + 1].color[c] - n[k].color[c])) / double(n[k + 1].s - n[k].s));
  double range = 0.0;
  for (std::size_t t = 0; t < s.mesh.numTets(); ++t)
  {
    double lo = 1e300, hi = -1e300;
    for (int v = 0; v < 4; ++v)
    {
      const double x = s.mesh.scalars[std::size_t(s.mesh.tets[4 * t + v])];
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    range = std::max(range, hi - lo);
  }
  return std::min(1.0, slope * range);
}

/// K of a mode's scene bound: a pixel's colour is within K dc alpha of Exact's, dc the
/// largest colour change of one segment (maxSegmentColourChange), alpha its opacity.
/// No default: a new mode must state its bound here (-Wswitch).
inline double modeFactor(vfray::IntegrationMode m)
{
  switch (m)
  {
    case vfray::IntegrationMode::Exact:
      return 0.0;
    case vfray::IntegrationMode::Averaged:
      return 0.5;
    case vfray::IntegrationMode::PsiTable:
      return vfray::kPsiTableMaxError;
  }
  return 0.0;
}

/// Every pixel's colour within tol + K dc alpha of the exact image (and its opacity
/// within tol); returns the largest colour error.
inline double expectWithinModeBound(
  const std::vector<double>& exact, const vfray::Image& img, vfray::IntegrationMode mode, double dc, double tol)
{
  double worst = 0.0;
  std::size_t outside = 0;
  for (std::size_t p = 0; p < img.rgba.size(); ++p)
  {
    const double alpha = exact[4 * p + 3];
    outside += std::fabs(double(img.rgba[p].w) - alpha) <= tol ? 0 : 1;
    for (int k = 0; k < 3; ++k)
    {
      const double err = std::fabs(double(img.rgba[p][k]) - exact[4 * p + k]);
      worst = std::max(worst, err);
      outside += err <= tol + modeFactor(mode) * dc * alpha ? 0 : 1;
    }
  }
  EXPECT_EQ(outside, 0u) << vfray::integrationModeName(mode) << ": values outside the mode's bound";
  return worst;
}

/// The analytic image of a field that is linear on the unit cube: every ray's chord of
/// the cube carries a linear scalar, integrated by the reference's quadrature.
using vfref::analyticCube;
} // namespace vfray_test
