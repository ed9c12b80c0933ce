// The closed form of one piece against a long-double quadrature of its definition, over
// a grid of optical depths from 0 to inf, and the integrator's stiff cases (DESIGN.md
// cases 1-5, 7, 8) at segment level.
#include "ref_quadrature.h"

#include "vfray/error.h"
#include "vfray/integrate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace
{
using vfray::PieceWeights;

/// front = int (1 - T), back = int (T - T(1)), T(u) = exp(-a u - (b - a) u^2 / 2), by
/// 16-point Gauss-Legendre on the geometric intervals [2^-(k+1), 2^-k] (and [0, 2^-80]),
/// which resolve the boundary layer of width 1/a at u = 0.
struct Exact
{
  long double front, back, zeta, opacity;
};

Exact exactWeights(long double a, long double b)
{
  static const long double x[8] = { 0.0950125098376374401853193354249581L, 0.281603550779258913230460501460496L,
    0.458016777657227386342419442983578L, 0.617876244402643748446671764048791L,
    0.755404408355003033895101194847442L, 0.865631202387831743880467897712393L,
    0.944575023073232576077988415534608L, 0.989400934991649932596154173450333L };
  static const long double w[8] = { 0.189450610455068496285396723208283L, 0.182603415044923588866763667969220L,
    0.169156519395002538189312079030360L, 0.149595988816576732081501730547479L,
    0.124628971255533872052476282192016L, 0.0951585116824927848099251076022463L,
    0.0622535239386478928628438369943776L, 0.0271524594117540948517805724560181L };
  const long double k = 0.5L * (b - a);
  auto phi = [&](long double u) { return a * u + k * u * u; };
  const long double phi1 = phi(1.0L);
  Exact e{ 0.0L, 0.0L, std::exp(-phi1), -std::expm1(-phi1) };
  auto add = [&](long double lo, long double hi) {
    const long double c = 0.5L * (lo + hi), r = 0.5L * (hi - lo);
    for (int i = 0; i < 8; ++i)
      for (int sgn = -1; sgn <= 1; sgn += 2)
      {
        const long double u = c + sgn * r * x[i];
        const long double p = phi(u);
        e.front += r * w[i] * -std::expm1(-p);
        e.back += r * w[i] * std::exp(-p) * -std::expm1(-(phi1 - p));
      }
  };
  add(0.0L, std::ldexp(1.0L, -80));
  for (int j = 80; j >= 1; --j)
  {
    // Subdivide each dyadic interval further so the quadrature converges for large a.
    const long double lo = std::ldexp(1.0L, -j), hi = std::ldexp(1.0L, -j + 1);
    for (int m = 0; m < 8; ++m)
      add(lo + (hi - lo) * m / 8, lo + (hi - lo) * (m + 1) / 8);
  }
  return e;
}

std::vector<double> depths()
{
  return { 0.0, 1e-9, 1e-7, 1e-5, 1e-3, 1e-2, 0.049, 0.051, 0.1, 0.3, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 50.0,
    100.0, 1e3, 1e5, 1e7, 1e9 };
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
  for (double a : depths()) // a close to b (DESIGN.md case 2)
    for (double d : { 1e-3, 1e-5, 1e-8 })
      if (a > 0.0)
        pairs.push_back({ a, a * (1.0 + d) });
  for (auto [a, b] : pairs)
  {
    const Real ar = Real(a), br = Real(b);
    const PieceWeights<Real> got = vfray::pieceWeights(ar, br);
    const Exact ex = exactWeights((long double)ar, (long double)br);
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
// at (a+b)/2 = 0.05) and by erfcx/Dawson's own error.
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
  tf.opacity = { { 0.5f, 0.0f }, { 0.5f, 1.0f } };       // a step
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
