// The closed form of one piece against a long-double quadrature of its definition, over
// a grid of optical depths from 0 to inf and of colours (the stress bounds of cuda/README.md),
// each integration mode against its documented bound, and the integrator's stiff cases
// (cuda/README.md, stiff cases 1-5, 7, 8) at segment level.
#include "exact_weights.h"
#include "ref_quadrature.h"

#include "vfray/error.h"
#include "vfray/integrate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace
{
using vfray::IntegrationMode;
using vfray::PieceWeights;
using vfray_test::ExactWeights;
using vfray_test::exactWeights;

/// Every decade from 1e-9 to 1e9, 0, and the series' switch points.
std::vector<double> depths()
{
  std::vector<double> d = { 0.0, 0.049, 0.051, 0.3, 0.5, 2.0, 5.0, 30.0, 50.0 };
  for (int e = -9; e <= 9; ++e)
    d.push_back(std::pow(10.0, e));
  std::sort(d.begin(), d.end());
  return d;
}

/// Error against the exact value: colour weights and opacity relative to the piece's
/// opacity 1 - zeta (the weights' sum), transmittance absolute.
template <typename Real>
double worstError(double& atA, double& atB)
{
  double worst = 0.0;
  std::vector<std::pair<double, double>> pairs;
  for (double a : depths())
    for (double b : depths())
      pairs.push_back({ a, b });
  for (double a : depths()) // a close to b (cuda/README.md, stiff case 2)
    for (double d : { 1e-3, 1e-5, 1e-8 })
      if (a > 0.0)
        pairs.push_back({ a, a * (1.0 + d) });
  for (auto [a, b] : pairs)
  {
    const Real ar = Real(a), br = Real(b);
    const PieceWeights<Real> got = vfray::pieceWeights(ar, br);
    const ExactWeights ex = exactWeights((long double)ar, (long double)br);
    const double opacity = double(ex.opacity);
    double err = 0.0;
    if (opacity > 0.0)
    {
      err = std::max(err, std::fabs(double(got.front) - double(ex.front)) / opacity);
      err = std::max(err, std::fabs(double(got.back) - double(ex.back)) / opacity);
      err = std::max(err, std::fabs(double(got.opacity) - opacity) / opacity);
    }
    // Transmittance multiplies colours <= 1: its absolute error is what shows.
    err = std::max(err, std::fabs(double(got.transmittance) - double(ex.zeta)));
    EXPECT_TRUE(std::isfinite(double(got.front)) && std::isfinite(double(got.back))) << a << " " << b;
    if (err > worst)
    {
      worst = err;
      atA = a;
      atB = b;
    }
  }
  return worst;
}
} // namespace

// Float: a few ulps, amplified at most ~20x where 1 - zeta is small (the series switch
// at (a+b)/2 = 0.05) and by erfcx/Dawson's own error. Over the decade grid from 0 to
// 1e9 and the a ~ b pairs.
TEST(PieceWeights, FloatMatchesQuadratureEverywhere)
{
  double a = 0, b = 0;
  const double worst = worstError<float>(a, b);
  std::printf("float: worst relative error %.3g at a=%g b=%g\n", worst, a, b);
  EXPECT_LT(worst, 2e-6) << "a=" << a << " b=" << b;
}

TEST(PieceWeights, DoubleMatchesQuadratureEverywhere)
{
  double a = 0, b = 0;
  const double worst = worstError<double>(a, b);
  std::printf("double: worst relative error %.3g at a=%g b=%g\n", worst, a, b);
  EXPECT_LT(worst, 1e-12) << "a=" << a << " b=" << b;
}

TEST(PieceWeights, InfiniteAndInvalidDepths)
{
  const float inf = std::numeric_limits<float>::infinity();
  for (auto [a, b] : { std::pair{ inf, 1.0f }, { 1.0f, inf }, { inf, inf }, { 1e30f, 1e30f }, { 0.0f, 1e30f } })
  {
    const auto w = vfray::pieceWeights(a, b);
    EXPECT_TRUE(std::isfinite(w.front) && std::isfinite(w.back));
    EXPECT_EQ(w.transmittance, 0.0f);
    EXPECT_NEAR(w.front + w.back, 1.0f, 1e-6f);
  }
  const auto nan = vfray::pieceWeights(std::numeric_limits<float>::quiet_NaN(), 1.0f);
  EXPECT_EQ(nan.front, 0.0f);
  EXPECT_EQ(nan.transmittance, 1.0f);
}

TEST(PieceWeights, ZeroOnOneSide) // case 4: a = 0, b = 50
{
  const auto w = vfray::pieceWeights(0.0f, 50.0f);
  // Psi = int exp(-25 u^2) = sqrt(pi) / 10 * erf(5).
  const double psi = std::sqrt(M_PI) / 10.0 * std::erf(5.0);
  EXPECT_NEAR(w.front, 1.0 - psi, 1e-6);
  EXPECT_NEAR(w.back, psi - std::exp(-25.0), 1e-6);
}

namespace
{
/// Colours (front, back) of the stress grid: equal, different both ways, one zero.
const std::pair<float, float> kColours[] = { { 0.6f, 0.6f }, { 0.9f, 0.1f }, { 0.2f, 0.8f }, { 0.0f, 1.0f },
  { 1.0f, 0.0f } };

/// 0, every decade from 1e-9 to 1e9, and infinity.
std::vector<double> stressDepths()
{
  std::vector<double> d = { 0.0 };
  for (int e = -9; e <= 9; ++e)
    d.push_back(std::pow(10.0, e));
  d.push_back(std::numeric_limits<double>::infinity());
  return d;
}

/// Errors of one piece's result against a long-double one: colour relative to
/// (1 - zeta) max(c_f, c_b), the most this piece can add; opacity relative to itself;
/// transmittance absolute (it multiplies colours <= 1). Where 1 - zeta is 0 the result
/// must be exactly 0.
struct PieceError
{
  double colour = 0.0, opacity = 0.0, transmittance = 0.0;
  double colourA = 0.0, colourB = 0.0, opacityA = 0.0, opacityB = 0.0;

  void add(
    double a, double b, const PieceWeights<float>& got, double gotColour, const ExactWeights& ex, double cf, double cb)
  {
    const double op = double(ex.opacity);
    const double exColour = double(ex.front) * cf + double(ex.back) * cb;
    const double scale = op * std::max(cf, cb);
    const double ec = scale > 0.0 ? std::fabs(gotColour - exColour) / scale : (gotColour == 0.0 ? 0.0 : 1.0);
    const double eo = op > 0.0 ? std::fabs(double(got.opacity) - op) / op : (got.opacity == 0.0f ? 0.0 : 1.0);
    if (!std::isfinite(gotColour) || !std::isfinite(got.opacity) || !std::isfinite(got.transmittance))
      colour = opacity = 1e30;
    if (ec > colour)
    {
      colour = ec;
      colourA = a;
      colourB = b;
    }
    if (eo > opacity)
    {
      opacity = eo;
      opacityA = a;
      opacityB = b;
    }
    transmittance = std::max(transmittance, std::fabs(double(got.transmittance) - double(ex.zeta)));
  }
};

template <typename Real>
PieceWeights<float> toFloat(const PieceWeights<Real>& w)
{
  return { float(w.front), float(w.back), float(w.transmittance), float(w.opacity) };
}

/// The stress grid (depths x depths x colours) in precision Real, colours formed as
/// the integrator forms them, against the long-double quadrature.
template <typename Real>
PieceError stressGrid(double& colourDouble)
{
  PieceError e;
  colourDouble = 0.0;
  for (double a : stressDepths())
    for (double b : stressDepths())
    {
      const Real ar = Real(a), br = Real(b);
      const PieceWeights<Real> w = vfray::pieceWeights(ar, br);
      const ExactWeights ex = exactWeights((long double)ar, (long double)br);
      for (auto [cf, cb] : kColours)
      {
        const Real colour = w.front * Real(cf) + w.back * Real(cb);
        PieceWeights<float> wf = toFloat(w);
        if (sizeof(Real) == sizeof(double))
        {
          // Doubles' own errors, kept apart from the float conversion.
          const double op = double(ex.opacity), scale = op * std::max(cf, cb);
          if (scale > 0.0)
            colourDouble =
              std::max(colourDouble, std::fabs(double(colour) - double(ex.front * cf + ex.back * cb)) / scale);
          wf.opacity = float(ex.opacity); // checked apart below
        }
        e.add(a, b, wf, double(colour), ex, cf, cb);
      }
    }
  return e;
}
} // namespace

// cuda/README.md's stress bounds for Exact in float, on the grid {0, 1e-9, ..., 1e9, inf}^2
// and five colour pairs (equal, different, one zero): colour within 5e-7 of the most
// the piece can add, opacity within 2e-7 of itself, transmittance within 5e-8
// (measured 4.2e-7, 1.2e-7, 4.2e-8).
TEST(StressGrid, FloatColourAndOpacity)
{
  double unused = 0.0;
  const PieceError e = stressGrid<float>(unused);
  std::printf("float: colour %.3g (a=%g b=%g), opacity %.3g (a=%g b=%g), transmittance %.3g\n", e.colour, e.colourA,
    e.colourB, e.opacity, e.opacityA, e.opacityB, e.transmittance);
  EXPECT_LE(e.colour, 5e-7) << "a=" << e.colourA << " b=" << e.colourB;
  EXPECT_LE(e.opacity, 2e-7) << "a=" << e.opacityA << " b=" << e.opacityB;
  EXPECT_LE(e.transmittance, 5e-8);
}

// The same closed form in double (the Psi table's source) on the same grid (measured
// 2.3e-14, 4.5e-15, 1.1e-16).
TEST(StressGrid, DoubleColourAndOpacity)
{
  double colour = 0.0;
  stressGrid<double>(colour);
  double opacity = 0.0, transmittance = 0.0;
  for (double a : stressDepths())
    for (double b : stressDepths())
    {
      const PieceWeights<double> w = vfray::pieceWeights(a, b);
      const ExactWeights ex = exactWeights((long double)a, (long double)b);
      if (ex.opacity > 0.0L)
        opacity = std::max(opacity, std::fabs(w.opacity - double(ex.opacity)) / double(ex.opacity));
      else
        EXPECT_EQ(w.opacity, 0.0);
      transmittance = std::max(transmittance, std::fabs(w.transmittance - double(ex.zeta)));
    }
  std::printf("double: colour %.3g, opacity %.3g, transmittance %.3g\n", colour, opacity, transmittance);
  EXPECT_LE(colour, 5e-14);
  EXPECT_LE(opacity, 1e-14);
  EXPECT_LE(transmittance, 2.3e-16);
}

namespace
{
/// The documented bound of mode M on one piece's colour, beyond Exact's float error:
/// a multiple of |c_b - c_f| (integration_mode.h).
double modeColourBound(IntegrationMode m, double a, double b, double dc)
{
  const double h = 0.5 * (a + b);
  const double opacity = std::isinf(h) ? 1.0 : -std::expm1(-h);
  switch (m)
  {
    case IntegrationMode::Averaged:
      return dc * std::min(0.5 * opacity, (std::fabs(b - a) + h * h) / 12.0);
    case IntegrationMode::PsiTable:
      return dc * vfray::kPsiTableMaxError * opacity;
    case IntegrationMode::Exact:
      break;
  }
  return 0.0;
}

template <IntegrationMode M>
PieceWeights<float> weightsOf(float a, float b)
{
  return vfray::modeWeights<M>(M == IntegrationMode::PsiTable ? vfray::psiTableView() : vfray::PsiTableView{}, a, b);
}

/// Worst colour error of mode M over the bound (plus Exact's float error) on the stress
/// grid (long-double reference) and on log-uniform depths 1e-10 to 1e10, a ~ b pairs
/// and table cell centres (double closed-form reference, which the tests above hold to
/// 1e-12). Opacity must be Exact's.
/// frontError, frontRelative: the worst error in the front weight (the colour error per
/// unit |c_b - c_f|), absolute and over the opacity.
template <IntegrationMode M>
void expectWithinBound(double& worstRatio, double& worstError, double& frontError, double& frontRelative)
{
  worstRatio = worstError = frontError = frontRelative = 0.0;
  double worstOpacity = 0.0;
  auto check = [&](double a, double b, long double front, long double back, long double opacity) {
    const PieceWeights<float> w = weightsOf<M>(float(a), float(b));
    ASSERT_TRUE(std::isfinite(w.front) && std::isfinite(w.back) && std::isfinite(w.opacity)) << a << " " << b;
    const double df = std::fabs(double(w.front) - double(front));
    frontError = std::max(frontError, df);
    if (opacity > 0.0L)
      frontRelative = std::max(frontRelative, df / double(opacity));
    const double af = double(float(a)), bf = double(float(b));
    for (auto [cf, cb] : kColours)
    {
      const double got = double(w.front * cf + w.back * cb);
      const double exact = double(front * cf + back * cb);
      const double err = std::fabs(got - exact);
      const double floatTol = 2e-6 * double(opacity) * std::max(cf, cb);
      const double bound = modeColourBound(M, af, bf, std::fabs(double(cb) - double(cf)));
      EXPECT_LE(err, bound + floatTol) << "a=" << a << " b=" << b << " c=" << cf << "," << cb;
      worstError = std::max(worstError, err);
      if (bound > 0.0)
        worstRatio = std::max(worstRatio, (err - floatTol) / bound);
    }
    if (opacity > 0.0L)
      worstOpacity = std::max(worstOpacity, std::fabs(double(w.opacity) - double(opacity)) / double(opacity));
    else
      EXPECT_EQ(w.opacity, 0.0f);
  };
  for (double a : stressDepths())
    for (double b : stressDepths())
    {
      const ExactWeights ex = exactWeights((long double)float(a), (long double)float(b));
      check(a, b, ex.front, ex.back, ex.opacity);
    }
  std::vector<std::pair<double, double>> pairs;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> decade(-10.0, 10.0);
  for (int k = 0; k < 20000; ++k)
    pairs.push_back({ std::pow(10.0, decade(rng)), std::pow(10.0, decade(rng)) });
  for (int k = 0; k < 2000; ++k)
  {
    const double a = std::pow(10.0, decade(rng));
    pairs.push_back({ a, a * (1.0 + std::pow(10.0, -3.0 - 5.0 * k / 2000.0)) });
    pairs.push_back({ 0.0, a });
    pairs.push_back({ a, 0.0 });
  }
  auto depthAt = [](double g) { return g / ((1.0 - g) * (1.0 - g)); };
  for (int i = 0; i < vfray::kPsiTableCells; i += 3)
    for (int j = 0; j < vfray::kPsiTableCells; j += 3)
      pairs.push_back({ depthAt((i + 0.5) / vfray::kPsiTableCells), depthAt((j + 0.5) / vfray::kPsiTableCells) });
  for (auto [a, b] : pairs)
  {
    const PieceWeights<double> ex = vfray::pieceWeights(double(float(a)), double(float(b)));
    check(a, b, ex.front, ex.back, ex.opacity);
  }
  EXPECT_LE(worstOpacity, 1e-6);
}
} // namespace

// Averaged: the colour error is |c_b - c_f| |(1 + zeta) / 2 - Psi|, at most
// |c_b - c_f| min((1 - zeta) / 2, (|b - a| + h^2) / 12); both limits are reached (the
// opaque piece, and a = b -> 0), so the bound is the error's own size.
TEST(IntegrationModes, AveragedWithinItsBound)
{
  double ratio = 0.0, worst = 0.0, front = 0.0, relative = 0.0;
  expectWithinBound<IntegrationMode::Averaged>(ratio, worst, front, relative);
  std::printf("averaged: worst colour error %.3g, %.3f of the bound\n", worst, ratio);
  EXPECT_GT(ratio, 0.9) << "the bound should be tight";
  EXPECT_NEAR(worst, 0.5, 1e-6) << "an opaque piece between colours 0 and 1 is off by 1 / 2";
}

// PsiTable: the colour error is |c_b - c_f| times the table's interpolation error in
// 1 - Psi, measured at most kPsiTableMaxError (1 - zeta); below (a + b) / 2 = 0.05,
// where the table is not read, Exact's.
TEST(IntegrationModes, PsiTableWithinItsBound)
{
  double ratio = 0.0, worst = 0.0, front = 0.0, relative = 0.0;
  expectWithinBound<IntegrationMode::PsiTable>(ratio, worst, front, relative);
  std::printf("psitable: worst colour error %.3g, %.3f of the bound; 1 - Psi off by %.3g, %.3g of the opacity\n", worst,
    ratio, front, relative);
  EXPECT_GT(ratio, 0.5) << "the bound should be tight";
}

// Exact through modeWeights is pieceWeights itself.
TEST(IntegrationModes, ExactIsTheClosedForm)
{
  for (double a : stressDepths())
    for (double b : stressDepths())
    {
      const PieceWeights<float> w = weightsOf<IntegrationMode::Exact>(float(a), float(b));
      const PieceWeights<float> p = vfray::pieceWeights(float(a), float(b));
      EXPECT_EQ(w.front, p.front);
      EXPECT_EQ(w.back, p.back);
      EXPECT_EQ(w.opacity, p.opacity);
    }
}

// The table's indices stay inside it for every depth a float can hold, and invalid
// depths add nothing, as in Exact.
TEST(IntegrationModes, PsiTableExtremeDepths)
{
  const float inf = std::numeric_limits<float>::infinity();
  const float depths[] = { 0.0f, -0.0f, 1e-45f, 1e-38f, 1e-9f, 1.0f, 9.99e11f, 1e12f, 1e13f, 1e30f, 3e38f,
    std::numeric_limits<float>::max(), inf };
  for (float t : depths)
  {
    const float g = vfray::psiTableCoordinate(t);
    EXPECT_TRUE(g >= 0.0f && g <= 1.0f) << t;
  }
  EXPECT_EQ(vfray::psiTableCoordinate(inf), 1.0f);
  for (float a : depths)
    for (float b : depths)
    {
      const PieceWeights<float> w = weightsOf<IntegrationMode::PsiTable>(a, b);
      const PieceWeights<float> e = vfray::pieceWeights(a, b);
      ASSERT_TRUE(std::isfinite(w.front) && std::isfinite(w.back) && std::isfinite(w.transmittance)) << a << " " << b;
      EXPECT_GE(w.front, 0.0f);
      EXPECT_GE(w.back, 0.0f);
      EXPECT_NEAR(w.opacity, e.opacity, 1e-6f * e.opacity) << a << " " << b;
      EXPECT_NEAR(w.front, e.front, vfray::kPsiTableMaxError * e.opacity) << a << " " << b;
    }
  for (auto [a, b] : { std::pair{ std::nanf(""), 1.0f }, { 1.0f, std::nanf("") }, { -1.0f, 1.0f } })
  {
    const PieceWeights<float> w = weightsOf<IntegrationMode::PsiTable>(a, b);
    EXPECT_EQ(w.opacity, 0.0f);
    EXPECT_EQ(w.transmittance, 1.0f);
    const PieceWeights<float> v = weightsOf<IntegrationMode::Averaged>(a, b);
    EXPECT_EQ(v.opacity, 0.0f);
    EXPECT_EQ(v.transmittance, 1.0f);
  }
}

namespace
{
vfray::TFTable table(std::vector<vfray::ColorPoint> c, std::vector<vfray::OpacityPoint> o, float unit)
{
  vfray::TransferFunction tf;
  tf.color = std::move(c);
  tf.opacity = std::move(o);
  tf.unitDistance = unit;
  return vfray::TFTable(tf);
}

vfray::RayAccum integrate(const vfray::TFTable& t, float s0, float s1, float length)
{
  vfray::RayAccum acc;
  int piece = -1;
  vfray::integrateSegment<vfray::IntegrationMode::Exact>(t.view(), {}, s0, s1, length, acc, piece);
  return acc;
}
} // namespace

TEST(IntegrateSegment, ConstantClosedForm) // I = C (1 - exp(-tau D)), case 7
{
  const auto t = table({ { 0, 0.3f, 0.6f, 0.9f }, { 1, 0.3f, 0.6f, 0.9f } }, { { 0, 0.4f }, { 1, 0.4f } }, 0.5f);
  for (float D : { 1e-6f, 0.01f, 1.0f, 7.0f, 100.0f })
  {
    const auto acc = integrate(t, 0.5f, 0.5f, D);
    const double alpha = -std::expm1(-0.8 * D);
    EXPECT_NEAR(acc.alpha, alpha, 1e-6 * alpha + 1e-9);
    EXPECT_NEAR(acc.color.y, 0.6 * alpha, 1e-6 * alpha + 1e-9);
  }
}

TEST(IntegrateSegment, NearlyTransparentKeepsRelativePrecision) // case 1
{
  const auto t = table({ { 0, 1, 1, 1 }, { 1, 1, 1, 1 } }, { { 0, 1 }, { 1, 1 } }, 1.0f);
  for (float td : { 1e-9f, 1e-7f, 1e-5f, 1e-3f })
  {
    const auto acc = integrate(t, 0.2f, 0.7f, td);
    const double alpha = -std::expm1(-double(td)); // constant colour 1: colour = alpha
    EXPECT_NEAR(acc.color.x / alpha, 1.0, 1e-6) << td;
    EXPECT_NEAR(acc.alpha / alpha, 1.0, 1e-6) << td;
  }
}

TEST(IntegrateSegment, OpaqueGivesFrontColour) // case 3
{
  const auto t = table({ { 0, 1, 0, 0 }, { 1, 0, 0, 1 } }, { { 0, 1 }, { 1, 1 } }, 1e-20f);
  const auto acc = integrate(t, 0.0f, 1.0f, 1e10f); // tau d = 1e30
  EXPECT_EQ(acc.alpha, 1.0f);
  EXPECT_NEAR(acc.color.x, 1.0f, 1e-6f);
  EXPECT_NEAR(acc.color.z, 0.0f, 1e-6f);
}

TEST(IntegrateSegment, MillionThinCells) // case 5: total opacity 1 - e^-1
{
  const auto t = table({ { 0, 1, 1, 1 }, { 1, 1, 1, 1 } }, { { 0, 1 }, { 1, 1 } }, 1.0f);
  vfray::RayAccum acc;
  int piece = -1;
  for (int i = 0; i < 1000000; ++i)
    vfray::integrateSegment<vfray::IntegrationMode::Exact>(t.view(), {}, 0.3f, 0.6f, 1e-6f, acc, piece);
  const double alpha = 1.0 - std::exp(-1.0);
  EXPECT_NEAR(acc.alpha, alpha, 2e-6);
  EXPECT_NEAR(acc.color.x, alpha, 2e-6);
}

TEST(IntegrateSegment, StepTransferFunction) // case 8: opacity jumps at s = 0.5
{
  const auto t = table({ { 0, 1, 1, 1 }, { 1, 1, 1, 1 } }, { { 0, 0 }, { 0.5f, 0 }, { 0.5f, 1 }, { 1, 1 } }, 1.0f);
  for (auto [s0, s1] : { std::pair{ 0.0f, 1.0f }, { 1.0f, 0.0f }, { 0.25f, 0.75f } })
  {
    const float L = 2.0f;
    const double inside = L * (std::max(s0, s1) - 0.5) / std::fabs(s1 - s0);
    const auto acc = integrate(t, s0, s1, L);
    EXPECT_NEAR(acc.alpha, -std::expm1(-inside), 1e-6) << s0 << " " << s1;
  }
}

TEST(IntegrateSegment, MatchesReferenceQuadrature)
{
  // Linear colour and opacity with several nodes, segments in both directions and across
  // and beyond the nodes, against the reference renderer's converged quadrature.
  vfray::TransferFunction tf;
  tf.color = { { 0.0f, 0.1f, 0.2f, 1.0f }, { 0.4f, 0.9f, 0.3f, 0.1f }, { 1.0f, 0.2f, 1.0f, 0.4f } };
  tf.opacity = { { 0.1f, 0.0f }, { 0.6f, 0.8f }, { 0.6f, 0.2f }, { 0.9f, 1.0f } };
  tf.unitDistance = 0.3f;
  const vfray::TFTable t(tf);
  const vfref::TransferEval ref(tf);
  double worst = 0.0;
  for (float s0 : { -0.2f, 0.0f, 0.1f, 0.35f, 0.6f, 0.75f, 1.2f })
    for (float s1 : { -0.1f, 0.05f, 0.4f, 0.6f, 0.8f, 1.0f, 1.5f })
      for (float L : { 1e-4f, 0.05f, 0.7f, 4.0f })
      {
        const auto acc = integrate(t, s0, s1, L);
        vfref::RayAccum r;
        vfref::integrateStretch(ref, s0, s1, L, 1e-13, r);
        const double T = std::exp(-r.depth);
        worst = std::max(worst, std::fabs(double(acc.transmittance()) - T));
        for (int k = 0; k < 3; ++k)
          worst = std::max(worst, std::fabs(double(acc.color[k]) - r.rgb[k]));
      }
  EXPECT_LT(worst, 2e-6);
}

TEST(TFTable, MergesStepsAndClamps)
{
  vfray::TransferFunction tf;
  tf.color = { { 1.0f, 1, 0, 0 }, { 0.0f, 0, 0, 1 } }; // unsorted on purpose
  tf.opacity = { { 0.5f, 0.0f }, { 0.5f, 1.0f } };     // a step
  tf.unitDistance = 2.0f;
  const vfray::TFTable t(tf);
  const auto& n = t.nodes();
  ASSERT_EQ(n.size(), 4u); // 0, 0.5 (left), 0.5 (right), 1
  EXPECT_EQ(n[1].s, 0.5f);
  EXPECT_EQ(n[2].s, 0.5f);
  EXPECT_EQ(n[1].tau, 0.0f);
  EXPECT_EQ(n[2].tau, 0.5f);
  EXPECT_FLOAT_EQ(n[1].color.x, 0.5f);
  EXPECT_EQ(t.view().pieceOf(-3.0f), -1);
  EXPECT_EQ(t.view().pieceOf(0.5f), 2);
  EXPECT_EQ(t.view().pieceOf(7.0f), 3);
}

// Attenuation past the float range stays finite (FLT_MAX), zero opacity stays zero, and
// a piece between two such nodes is opaque, not NaN (case 3 at unit distance 1e-45).
TEST(TFTable, HugeAttenuationStaysFinite)
{
  const auto t = table({ { 0, 1, 0, 0 }, { 1, 0, 0, 1 } }, { { 0, 0 }, { 0.5f, 0.7f }, { 1, 1 } }, 1e-45f);
  const auto n = t.nodes();
  EXPECT_EQ(n[0].tau, 0.0f);
  EXPECT_EQ(n[1].tau, std::numeric_limits<float>::max());
  EXPECT_EQ(n[2].tau, std::numeric_limits<float>::max());
  const auto acc = integrate(t, 0.6f, 0.9f, 2.0f);
  EXPECT_EQ(acc.alpha, 1.0f);
  EXPECT_NEAR(acc.color.x, 0.4f, 1e-6f); // the entry colour
}

// Scalars at the ends of the float range are finite, so the layout accepts them: the
// first piece of a segment there is the constant extension, within the table, and the
// segment integrates to the end colour and opacity.
TEST(TFTable, ScalarsAtTheFloatRange)
{
  const float big = std::numeric_limits<float>::max();
  const auto t = table({ { 0, 1, 0, 0 }, { 1, 0, 0, 1 } }, { { 0, 0.2f }, { 1, 0.8f } }, 1.0f);
  const vfray::TFView v = t.view();
  EXPECT_EQ(v.firstPiece(big, -1), v.numNodes - 1);
  EXPECT_EQ(v.firstPiece(-big, -1), -1);
  const auto hi = integrate(t, big, big, 1.0f);
  EXPECT_NEAR(hi.alpha, 1.0f - std::exp(-0.8f), 1e-6f);
  EXPECT_NEAR(hi.color.z, 1.0f - std::exp(-0.8f), 1e-6f);
  const auto lo = integrate(t, -big, -big, 1.0f);
  EXPECT_NEAR(lo.alpha, 1.0f - std::exp(-0.2f), 1e-6f);
}

TEST(TFTable, RejectsBadFunctions)
{
  vfray::TransferFunction tf;
  tf.color = { { 0, 1, 1, 1 } };
  EXPECT_THROW(vfray::TFTable{ tf }, vfray::Error); // no opacity points
  tf.opacity = { { 0, std::numeric_limits<float>::quiet_NaN() } };
  EXPECT_THROW(vfray::TFTable{ tf }, vfray::Error);
  tf.opacity = { { 0, 1 } };
  tf.unitDistance = 0.0f;
  EXPECT_THROW(vfray::TFTable{ tf }, vfray::Error);
}

namespace
{
float below(float x)
{
  return std::nextafter(x, -std::numeric_limits<float>::infinity());
}
float above(float x)
{
  return std::nextafter(x, std::numeric_limits<float>::infinity());
}
} // namespace

// clear(lo, hi): the integration of [lo, hi] meets only zero attenuation. A piece that
// starts exactly at hi is not integrated; one that starts at lo is.
TEST(TFTable, ClearRangeStepsAndNodes)
{
  // Opacity 0 to 0.4, a step up to 1, 1 to 0.6, a step down to 0, 0 after; colour
  // nodes inside the zero stretches add pieces there.
  const auto t = table({ { 0, 1, 0, 0 }, { 0.1f, 0, 1, 0 }, { 0.3f, 0, 0, 1 }, { 0.7f, 1, 1, 0 }, { 0.9f, 0, 1, 1 } },
    { { 0.4f, 0 }, { 0.4f, 1 }, { 0.6f, 1 }, { 0.6f, 0 } }, 1.0f);
  const vfray::TFView v = t.view();
  const float big = std::numeric_limits<float>::max();
  EXPECT_TRUE(v.clear(0.0f, 0.4f)); // touches the step from below
  EXPECT_FALSE(v.clear(0.0f, above(0.4f)));
  EXPECT_TRUE(v.clear(0.05f, 0.35f)); // three zero pieces
  EXPECT_FALSE(v.clear(0.4f, 0.4f));  // the right limit at the step is opaque
  EXPECT_TRUE(v.clear(below(0.4f), 0.4f));
  EXPECT_FALSE(v.clear(0.5f, 0.55f));
  EXPECT_FALSE(v.clear(below(0.6f), 0.9f));
  EXPECT_TRUE(v.clear(0.6f, 0.6f)); // the right limit at the step down is zero
  EXPECT_TRUE(v.clear(0.6f, 0.95f));
  // Below the first node and above the last: the sentinels' constant extensions.
  EXPECT_TRUE(v.clear(-big, -1e30f));
  EXPECT_TRUE(v.clear(-big, 0.4f));
  EXPECT_TRUE(v.clear(0.6f, big));
  EXPECT_TRUE(v.clear(5.0f, big));
  EXPECT_FALSE(v.clear(-big, big));
}

TEST(TFTable, ClearRangeRampsAndClampedEnds)
{
  // A tent 0.2 -> 0.5 -> 0.8: a linear piece is nonzero as a whole even where one end is 0.
  const auto tent = table({ { 0, 1, 1, 1 } }, { { 0.2f, 0 }, { 0.5f, 1 }, { 0.8f, 0 } }, 0.5f);
  const vfray::TFView v = tent.view();
  EXPECT_TRUE(v.clear(-3.0f, 0.2f));
  EXPECT_FALSE(v.clear(-3.0f, above(0.2f)));
  EXPECT_FALSE(v.clear(0.2f, 0.21f));
  EXPECT_FALSE(v.clear(below(0.8f), 0.9f));
  EXPECT_TRUE(v.clear(0.8f, 2.0f));
  // Nonzero at both ends: clamping extends it below the first node and above the last.
  const auto ends = table({ { 0, 1, 1, 1 } }, { { 0, 1 }, { 0.1f, 0 }, { 0.9f, 0 }, { 1, 1 } }, 1.0f);
  const vfray::TFView e = ends.view();
  EXPECT_FALSE(e.clear(-5.0f, -4.0f));
  EXPECT_FALSE(e.clear(2.0f, 3.0f));
  EXPECT_TRUE(e.clear(0.1f, 0.9f));
  EXPECT_FALSE(e.clear(below(0.1f), 0.5f));
  EXPECT_FALSE(e.clear(0.5f, above(0.9f)));
  // All zero: everything is clear.
  const auto none = table({ { 0, 1, 1, 1 } }, { { 0, 0 }, { 1, 0 } }, 1.0f);
  EXPECT_TRUE(none.view().clear(-std::numeric_limits<float>::max(), std::numeric_limits<float>::max()));
  // The sentinels carry it too (what a backend uploads).
  const auto& n = tent.storage();
  EXPECT_EQ(n.front().clearTo, 0.2f);
  EXPECT_EQ(n.back().clearTo, std::numeric_limits<float>::infinity());
}

// Against the integration itself, on intervals between nodes, on them and one ulp to
// either side: clear exactly when the unskipped integration adds nothing (lo < hi; at
// lo = hi a linear piece may vanish at its zero end, and clear need only imply it), and
// the skipping integration gives the same result bit for bit, in every mode.
TEST(TFTable, ClearRangeMatchesIntegration)
{
  const std::vector<vfray::TFTable> tables = [] {
    std::vector<vfray::TFTable> v;
    v.push_back(table({ { 0, 1, 0, 0 }, { 0.3f, 0, 1, 0 }, { 1, 0, 0, 1 } },
      { { 0.4f, 0 }, { 0.4f, 1 }, { 0.6f, 1 }, { 0.6f, 0 } }, 1.0f));
    v.push_back(table({ { 0, 1, 1, 1 }, { 0.7f, 0, 1, 1 } }, { { 0.2f, 0 }, { 0.5f, 1 }, { 0.8f, 0 } }, 0.5f));
    v.push_back(table({ { 0, 1, 1, 1 } }, { { 0, 1 }, { 0.1f, 0 }, { 0.9f, 0 }, { 1, 1 } }, 1.0f));
    v.push_back(table(
      { { 0, 1, 1, 1 }, { 1, 0, 0, 0 } }, { { 0.475f, 0 }, { 0.4875f, 1 }, { 0.5125f, 1 }, { 0.525f, 0 } }, 0.2f));
    return v;
  }();
  std::size_t clearCount = 0, opaqueCount = 0;
  for (const vfray::TFTable& t : tables)
  {
    std::vector<float> s = { -1.0f, 0.05f, 0.25f, 0.45f, 0.55f, 0.65f, 0.95f, 2.0f };
    for (const vfray::TFNode& node : t.nodes())
      for (float x : { below(node.s), node.s, above(node.s) })
        s.push_back(x);
    for (float lo : s)
      for (float hi : s)
      {
        if (hi < lo)
          continue;
        const bool clear = t.view().clear(lo, hi);
        for (auto [s0, s1] : { std::pair{ lo, hi }, { hi, lo } })
          for (float L : { 1e-3f, 1.0f, 1e6f })
          {
            vfray::RayAccum plain, skipped;
            int p0 = -1, p1 = -1;
            vfray::integrateSegment<vfray::IntegrationMode::Exact>(t.view(), {}, s0, s1, L, plain, p0, false);
            vfray::integrateSegment<vfray::IntegrationMode::Exact>(t.view(), {}, s0, s1, L, skipped, p1, true);
            if (lo < hi)
            {
              EXPECT_EQ(clear, plain.alpha == 0.0f) << lo << " " << hi << " " << L;
            }
            else if (clear)
            {
              EXPECT_EQ(plain.alpha, 0.0f) << lo << " " << L;
            }
            EXPECT_EQ(plain.alpha, skipped.alpha);
            EXPECT_EQ(plain.color, skipped.color);
            EXPECT_EQ(p0, p1); // the same search hint for the next segment
            for (vfray::IntegrationMode m : vfray::enumValues(vfray::kIntegrationModes))
            {
              if (m == vfray::IntegrationMode::Exact)
                continue; // above
              vfray::RayAccum a, b;
              int q0 = -1, q1 = -1;
              vfray::withIntegrationMode(m, [&](auto mode) {
                constexpr vfray::IntegrationMode M = decltype(mode)::value;
                vfray::integrateSegment<M>(t.view(), vfray::psiTableView(), s0, s1, L, a, q0, false);
                vfray::integrateSegment<M>(t.view(), vfray::psiTableView(), s0, s1, L, b, q1, true);
              });
              EXPECT_EQ(a.alpha, b.alpha);
              EXPECT_EQ(a.color, b.color);
            }
          }
        (clear ? clearCount : opaqueCount) += 1;
      }
  }
  // Both answers occur often.
  EXPECT_GT(clearCount, 100u);
  EXPECT_GT(opaqueCount, 100u);
}
