// What a frame's per-ray code is compiled for. Every function from the per-pixel stage
// down to a segment's integration takes a FrameSpec: the integration mode and, for each
// optional feature, whether it is compiled in, compiled out, or tested at run time. The
// launchers pick the specialisation of the frame at hand (a scene without a feature runs
// code without it); the Runtime one is the unspecialised path that tests and benchmarks
// compare against.
#pragma once

#include "vfray/camera.h"
#include "vfray/integration_mode.h"
#include "vfray/layout.h"

#include <type_traits>

namespace vfray
{

enum class Use
{
  Off,
  On,
  Runtime
};

template <IntegrationMode M, Use Parallel, Use Depth, Use Stop, Use Cell>
struct FrameSpec
{
  static constexpr IntegrationMode mode = M;

  /// Parallel projection (else perspective).
  VFRAY_HD static bool parallel(const Camera& c) { return Parallel == Use::Runtime ? c.parallel : Parallel == Use::On; }
  /// Opaque geometry: a per-pixel far depth that rays stop at (TraceParams::depth).
  VFRAY_HD static bool depth(bool hasDepth) { return Depth == Use::Runtime ? hasDepth : Depth == Use::On; }
  /// Early ray termination (stopAlpha <= 1; frameParams makes a disabled one +infinity).
  VFRAY_HD static bool stop(float stopAlpha) { return Stop == Use::Runtime ? stopAlpha <= 1.0f : Stop == Use::On; }
  /// One scalar per tet (else per vertex).
  VFRAY_HD static bool cell(const MeshView& m)
  {
    return Cell == Use::Runtime ? m.cellScalars != nullptr : Cell == Use::On;
  }
};

/// Every feature tested at run time, in mode M.
template <IntegrationMode M>
using Unspecialised = FrameSpec<M, Use::Runtime, Use::Runtime, Use::Runtime, Use::Runtime>;

/// A frame's features as the launchers read them.
struct FrameFeatures
{
  bool parallel = false;
  bool depth = false;
  bool stop = false;
  bool cell = false;
};

namespace detail
{
template <bool B>
using BoolTag = std::integral_constant<bool, B>;

template <class F>
decltype(auto) withBool(bool b, F&& f)
{
  if (b)
    return f(BoolTag<true>{});
  return f(BoolTag<false>{});
}

constexpr Use use(bool on)
{
  return on ? Use::On : Use::Off;
}
} // namespace detail

/// Calls f(Spec{}) with the FrameSpec of mode M fixed to these features (all 16
/// combinations are instantiated by whoever calls this), or, unless `specialise`, the
/// Unspecialised one.
template <IntegrationMode M, class F>
void withFrameSpec(const FrameFeatures& x, bool specialise, F&& f)
{
  using detail::use;
  if (!specialise)
  {
    f(Unspecialised<M>{});
    return;
  }
  detail::withBool(x.parallel, [&](auto parallel) {
    detail::withBool(x.depth, [&](auto depth) {
      detail::withBool(x.stop, [&](auto stop) {
        detail::withBool(x.cell, [&](auto cell) {
          f(FrameSpec<M, use(decltype(parallel)::value), use(decltype(depth)::value), use(decltype(stop)::value),
            use(decltype(cell)::value)>{});
        });
      });
    });
  });
}

} // namespace vfray
