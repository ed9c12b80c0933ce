// Transfer function of the reference renderer: colour (r, g, b) and opacity, each
// piecewise linear in the scalar between its own control points (stably sorted, so two
// points at one scalar make a step), clamped to the end values outside them.
// Attenuation per unit length tau = max(opacity, 0) / unitDistance.
#pragma once

#include "vfray/transfer_function.h"

#include <array>
#include <vector>

namespace vfref
{

/// A piecewise-linear function with K channels.
template <int K>
struct PiecewiseLinear
{
  using Value = std::array<double, K>;

  /// The function on one interval between control points (or a clamped end):
  /// value(x) = a + b (x - s0).
  struct Linear
  {
    Value a{};
    Value b{};
    double s0 = 0.0;
    Value operator()(double x) const
    {
      Value v;
      for (int k = 0; k < K; ++k)
        v[k] = a[k] + b[k] * (x - s0);
      return v;
    }
  };

  std::vector<double> s; ///< sorted
  std::vector<Value> v;

  /// The linear piece that holds x: that of the last control point with s <= x, so at a
  /// step the right limit is taken; below the first point, the first value.
  Linear pieceAt(double x) const;
  Value operator()(double x) const { return pieceAt(x)(x); }
};

class TransferEval
{
public:
  /// Throws std::invalid_argument for an empty function, a NaN or infinite value, or a
  /// unit distance that is not positive and finite.
  explicit TransferEval(const vfray::TransferFunction& tf);

  const PiecewiseLinear<3>& color() const { return Color; }
  const PiecewiseLinear<1>& opacity() const { return Opacity; }
  double invUnitDistance() const { return InvUnit; }
  /// Sorted, distinct scalars of every control point of either function, and where the
  /// opacity crosses zero: tau is linear between two consecutive ones.
  const std::vector<double>& breakpoints() const { return Breaks; }

  std::array<double, 3> colorAt(double s) const { return Color(s); }
  double tauAt(double s) const;

private:
  PiecewiseLinear<3> Color;
  PiecewiseLinear<1> Opacity;
  double InvUnit = 1.0;
  std::vector<double> Breaks;
};

} // namespace vfref
