// The stiff and extreme cases 1-4, 7 and 8 of cuda/README.md as scenes: a column of tets seen
// down its axis by a parallel camera, every ray crossing the same scalar ramp, rendered
// through the renderer (OpenMP; the cuda. and cuda-face. variants on the device) in
// every integration mode. Each pixel is checked against the long-double closed form of
// its ray: Exact within float rounding, the other modes within their documented bounds
// on top of that (integration_mode.h, cuda/README.md), and nothing non-finite anywhere.
// Then every mode on the non-convex shell against the reference renderer.
#include "exact_weights.h"
#include "render_test_util.h"

#include "vfray/generate.h"

#include <algorithm>
#include <array>
#include <limits>

namespace
{
using vfray::IntegrationMode;

constexpr auto kModes = vfray::enumValues(vfray::kIntegrationModes);
constexpr int kSize = 8;

/// A column [0, 1]^2 x [0, length] of `layers` hexahedra (6 tets each) whose scalar runs
/// linearly from sFront at the top (z = length) to sBack at the bottom, seen from above
/// by a parallel camera whose 8 x 8 pixel centres all lie inside the column: every ray
/// crosses the whole length.
vfray::Scene slab(int layers, double length, double sFront, double sBack, vfray::TransferFunction tf)
{
  vfray::Scene s;
  s.mesh = vfray::structuredTets(
    1, 1, layers, vfray::HexSplit::Six, [length](const glm::dvec3& p) { return glm::dvec3(p.x, p.y, p.z * length); },
    [=](const glm::dvec3& p) { return sBack + (sFront - sBack) * (p.z / length); });
  s.tf = std::move(tf);
  s.camera.parallel = true;
  s.camera.parallelScale = 0.5;
  s.camera.position = { 0.5, 0.5, length + 1.0 };
  s.camera.focalPoint = { 0.5, 0.5, 0.0 };
  s.camera.viewUp = { 0.0, 1.0, 0.0 };
  s.camera.width = s.camera.height = kSize;
  return s;
}

vfray::TransferFunction ramp(
  vfray::ColorPoint c0, vfray::ColorPoint c1, std::vector<vfray::OpacityPoint> opacity, float unitDistance)
{
  vfray::TransferFunction tf;
  tf.color = { c0, c1 };
  tf.opacity = std::move(opacity);
  tf.unitDistance = unitDistance;
  return tf;
}

/// What the modes' bounds need of a slab's ray: per channel the colour's variation
/// inside transfer-function pieces along it (jumps at nodes excluded: every mode splits
/// there), the largest depth A = tau_max length and the attenuation's spread
/// V = (tau_max - tau_min) length, which bound every segment's h and |b - a|.
struct RayBudget
{
  double colourVariation[3] = { 0.0, 0.0, 0.0 };
  double maxDepth = 0.0, depthSpread = 0.0;
};

RayBudget budgetOf(const vfray::TFTable& table, double s0, double s1, double length)
{
  const std::vector<vfray::TFNode> n = table.nodes();
  const std::vector<double> cuts = vfray_test::stretchCuts(n, s0, s1);
  RayBudget r;
  double tauMin = std::numeric_limits<double>::infinity(), tauMax = 0.0;
  for (std::size_t k = 0; k + 1 < std::max<std::size_t>(cuts.size(), 2); ++k)
  {
    const double x = cuts[k], y = cuts.size() > 1 ? cuts[k + 1] : cuts[k];
    long double cx[3], cy[3], tx, ty;
    vfray_test::pieceAt(n, 0.5 * (x + y), x, cx, tx);
    vfray_test::pieceAt(n, 0.5 * (x + y), y, cy, ty);
    for (int c = 0; c < 3; ++c)
      r.colourVariation[c] += double(std::fabs(cy[c] - cx[c]));
    tauMin = std::min({ tauMin, double(tx), double(ty) });
    tauMax = std::max({ tauMax, double(tx), double(ty) });
  }
  r.maxDepth = tauMax * length;
  r.depthSpread = (tauMax - tauMin) * length;
  return r;
}

/// The mode's bound on a pixel's colour channel beyond Exact's: summed over the ray's
/// segments i, T_i |dc_i| times the per-piece factor, which is at most
/// Averaged: min((1 - zeta_i) / 2, (|b_i - a_i| + h_i^2) / 12), giving
///   dc min(alpha / 2, (V + A^2) / 12);
/// PsiTable: kPsiTableMaxError (1 - zeta_i), giving dc kPsiTableMaxError alpha.
double modeBound(IntegrationMode m, const RayBudget& r, int channel, double alpha)
{
  const double dc = r.colourVariation[channel];
  switch (m)
  {
    case IntegrationMode::Averaged:
      return dc * std::min(0.5 * alpha, (r.depthSpread + r.maxDepth * r.maxDepth) / 12.0);
    case IntegrationMode::PsiTable:
      return dc * vfray::kPsiTableMaxError * alpha;
    case IntegrationMode::Exact:
      break;
  }
  return 0.0;
}

/// Exact's float error at scene level: traversal, several segments, compensated sums.
constexpr double kFloatRelative = 1e-5;

struct SlabResult
{
  std::array<double, kModes.size()> worstExcess{}; ///< per mode: max (error - Exact's tolerance) / mode bound
  std::array<double, kModes.size()> worstError{};  ///< per mode: max RGBA error
};

/// Renders the slab in every mode and checks every pixel; returns the worst errors.
SlabResult expectSlab(const vfray::Scene& s, double sFront, double sBack, double length)
{
  const vfray::TFTable table(s.tf);
  const vfray_test::ExactRGBA ex = vfray_test::exactStretch(table, sFront, sBack, length);
  const RayBudget budget = budgetOf(table, sFront, sBack, length);
  const double alpha = double(ex.alpha);
  SlabResult out;
  for (std::size_t m = 0; m < kModes.size(); ++m)
  {
    const IntegrationMode mode = kModes[m];
    SCOPED_TRACE(vfray::integrationModeName(mode));
    vfray::RenderOptions opt;
    opt.integration = mode;
    opt.earlyTermination = 1.0f; // the whole ray, as the closed form
    vfray::RenderStats stats;
    const vfray::Image img = vfray_test::renderLibrary(s, opt, &stats);
    EXPECT_EQ(stats.raysHit, std::size_t(kSize * kSize));
    std::size_t bad = 0;
    for (std::size_t p = 0; p < img.rgba.size(); ++p)
    {
      const glm::vec4 c = img.rgba[p];
      for (int k = 0; k < 4; ++k)
        bad += std::isfinite(c[k]) ? 0 : 1;
      const double tol = kFloatRelative * alpha;
      EXPECT_NEAR(double(c.w), alpha, tol) << "pixel " << p;
      out.worstError[m] = std::max(out.worstError[m], std::fabs(double(c.w) - alpha));
      for (int k = 0; k < 3; ++k)
      {
        const double err = std::fabs(double(c[k]) - double(ex.rgb[k]));
        const double bound = modeBound(mode, budget, k, alpha);
        EXPECT_LE(err, tol + bound) << "pixel " << p << " channel " << k << ": " << c[k] << " vs " << double(ex.rgb[k]);
        out.worstError[m] = std::max(out.worstError[m], err);
        if (bound > 0.0)
          out.worstExcess[m] = std::max(out.worstExcess[m], (err - tol) / bound);
      }
    }
    EXPECT_EQ(bad, 0u) << "non-finite values";
  }
  return out;
}

void print(const char* what, const SlabResult& r)
{
  std::printf("%s: max error", what);
  for (std::size_t m = 0; m < kModes.size(); ++m)
    std::printf("%s %s %.3g (%.2f of its bound)", m ? "," : "", vfray::integrationModeName(kModes[m]), r.worstError[m],
      r.worstExcess[m]);
  std::printf("\n");
}

const vfray::ColorPoint kRed{ 0.0f, 1.0f, 0.1f, 0.0f };
const vfray::ColorPoint kBlue{ 1.0f, 0.0f, 0.3f, 1.0f };

} // namespace

// Case 1: tau d from 1e-10 to 1e-3 (unit distances 1e9 to 1e3 over a unit ray).
TEST(StiffScene, NearlyTransparent)
{
  for (float unit : { 1e9f, 1e7f, 1e5f, 1e3f })
  {
    SCOPED_TRACE(unit);
    const vfray::Scene s = slab(3, 1.0, 0.0, 1.0, ramp(kRed, kBlue, { { 0.0f, 0.2f }, { 1.0f, 1.0f } }, unit));
    print("nearly transparent", expectSlab(s, 0.0, 1.0, 1.0));
  }
}

// Case 2: attenuation at the ray's ends 1e-3 to 1e-8 apart (depths about 2).
TEST(StiffScene, NearlyEqualDepths)
{
  for (float rel : { 1e-3f, 1e-5f, 1e-8f })
  {
    SCOPED_TRACE(rel);
    const vfray::Scene s =
      slab(4, 1.0, 0.0, 1.0, ramp(kRed, kBlue, { { 0.0f, 0.5f }, { 1.0f, 0.5f * (1.0f + rel) } }, 0.25f));
    print("a ~ b", expectSlab(s, 0.0, 1.0, 1.0));
  }
}

// Case 3: opaque, tau d about 1e30, and attenuation at FLT_MAX (unit distance 1e-45)
// over segments up to 4 long, whose depths are infinite in float: the entry colour.
TEST(StiffScene, Opaque)
{
  for (float unit : { 1e-30f, 1e-45f })
  {
    SCOPED_TRACE(unit);
    const vfray::Scene s = slab(1, 4.0, 0.0, 1.0, ramp(kRed, kBlue, { { 0.0f, 0.7f }, { 1.0f, 1.0f } }, unit));
    const SlabResult r = expectSlab(s, 0.0, 1.0, 4.0);
    print("opaque", r);
    EXPECT_LE(r.worstError[std::size_t(IntegrationMode::Exact)], 1e-6) << "Exact gives the entry colour";
    EXPECT_LE(r.worstError[std::size_t(IntegrationMode::PsiTable)], 1e-6) << "the table's edge g = 1 holds the limit";
  }
}

// Case 4: no attenuation at the front, tau d = 50 at the back.
TEST(StiffScene, ZeroAttenuationOnOneSide)
{
  for (auto [s0, s1] : { std::pair{ 0.0, 1.0 }, { 1.0, 0.0 } })
  {
    const vfray::Scene s = slab(2, 1.0, s0, s1, ramp(kRed, kBlue, { { 0.0f, 0.0f }, { 1.0f, 1.0f } }, 0.02f));
    print(s0 == 0.0 ? "a = 0, b = 50" : "a = 50, b = 0", expectSlab(s, s0, s1, 1.0));
  }
}

// Case 7: equal entry and exit scalar in every cell (a constant field), at a generic
// value and exactly at a step of the transfer function (the right limit holds).
TEST(StiffScene, EqualEntryAndExitScalar)
{
  for (double value : { 0.3, 0.5 })
  {
    SCOPED_TRACE(value);
    const vfray::TransferFunction tf =
      ramp(kRed, kBlue, { { 0.0f, 0.1f }, { 0.5f, 0.2f }, { 0.5f, 0.9f }, { 1.0f, 1.0f } }, 0.5f);
    const vfray::Scene s = slab(3, 1.5, value, value, tf);
    const SlabResult r = expectSlab(s, value, value, 1.5);
    print("equal scalars", r);
    for (double e : r.worstError)
      EXPECT_LE(e, 1e-6) << "constant colour and attenuation: every mode is exact";
  }
}

// Case 8: a step transfer function (opacity 0 below 0.5, 1 above, two points at 0.5),
// crossed in both directions.
TEST(StiffScene, StepTransferFunction)
{
  for (auto [s0, s1] : { std::pair{ 0.0, 1.0 }, { 1.0, 0.0 }, { 0.2, 0.9 } })
  {
    const vfray::TransferFunction tf =
      ramp(kRed, kBlue, { { 0.0f, 0.0f }, { 0.5f, 0.0f }, { 0.5f, 1.0f }, { 1.0f, 1.0f } }, 0.5f);
    const vfray::Scene s = slab(3, 1.0, s0, s1, tf);
    print("step", expectSlab(s, s0, s1, 1.0));
  }
}

// Every mode on the non-convex shell (case 12) against the reference renderer: per pixel,
// |mode - reference| <= |Exact - reference| + K dc alpha, K = 1/2 (Averaged) or
// kPsiTableMaxError (PsiTable), dc the largest colour change of one segment.
TEST(StiffScene, ModesAgainstReference)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
  s.tf = vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
  s.camera = vfray::orbitCamera(s.mesh, 75.0, 15.0, 30.0, 64, 64);
  const double dc = vfray_test::maxSegmentColourChange(s);
  const vfref::Image ref = vfref::render(s);
  vfray::RenderOptions opt;
  opt.earlyTermination = 1.0f;
  const vfray::Image exact = vfray_test::renderLibrary(s, opt);
  vfray_test::expectSaneAgainst(ref.rgba, exact);
  const vfref::ImageError e0 = vfref::compare(ref.rgba, vfray_test::flat(exact));
  std::printf(
    "exact vs reference: RMSE %.3g max %.3g; largest colour change of a segment %.3g\n", e0.rmseRGBA, e0.maxRGBA, dc);
  for (IntegrationMode mode : kModes)
  {
    if (mode == IntegrationMode::Exact)
      continue; // the tolerance's own term
    SCOPED_TRACE(vfray::integrationModeName(mode));
    opt.integration = mode;
    const vfray::Image img = vfray_test::renderLibrary(s, opt);
    vfray_test::expectSaneAgainst(ref.rgba, img);
    const double K = vfray_test::modeFactor(mode);
    double excess = 0.0;
    for (std::size_t p = 0; p < img.rgba.size(); ++p)
    {
      const double alpha = ref.rgba[4 * p + 3];
      EXPECT_NEAR(img.rgba[p].w, exact.rgba[p].w, 1e-6) << "opacity is Exact's, pixel " << p;
      for (int k = 0; k < 3; ++k)
      {
        const double own = std::fabs(double(exact.rgba[p][k]) - ref.rgba[4 * p + k]);
        const double err = std::fabs(double(img.rgba[p][k]) - ref.rgba[4 * p + k]);
        const double bound = own + K * dc * alpha + 1e-6;
        EXPECT_LE(err, bound) << "pixel " << p << " channel " << k;
        if (alpha > 1e-3)
          excess = std::max(excess, (err - own) / (K * dc * alpha));
      }
    }
    const vfref::ImageError e = vfref::compare(ref.rgba, vfray_test::flat(img));
    std::printf("%s vs reference: RMSE %.3g max %.3g (%.2f of its bound)\n", vfray::integrationModeName(mode),
      e.rmseRGBA, e.maxRGBA, excess);
    // Far inside the bound on this smooth scene; as measured (8.4e-5 and 1.7e-7), so a
    // regression shows.
    EXPECT_LT(e.rmseRGBA, mode == IntegrationMode::Averaged ? 2e-4 : 5e-7);
  }
}
