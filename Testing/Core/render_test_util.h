// Shared pieces of the image tests: render a scene with the library, render it with the
// reference, compare.
#pragma once

#include "reference_renderer.h"

#include "vfray/render.h"
#include "vfray/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace vfray_test
{

inline vfray::Image renderLibrary(const vfray::Scene& s, vfray::RenderOptions opt = {}, vfray::RenderStats* stats = nullptr)
{
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  const vfray::TFTable tf(s.tf);
  vfray::OpenMPRenderer r;
  vfray::Image img;
  r.render(layout, tf, vfray::Camera::fromDesc(s.camera), opt, img, stats);
  return img;
}

inline std::vector<float> flat(const vfray::Image& img)
{
  std::vector<float> v(4 * img.rgba.size());
  std::memcpy(v.data(), img.rgba.data(), v.size() * sizeof(float));
  return v;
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
inline vfref::ImageError compareWithReference(const vfray::Scene& s, vfray::RenderOptions opt = {},
  const std::vector<double>* farT = nullptr)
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

} // namespace vfray_test
