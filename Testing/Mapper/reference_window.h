// The reference renderer's image of a regression scene as the window shows it: rendered
// at the mapper's rays and drawn as vtkRayCastImageDisplayHelper draws them, with the
// pixels where that comparison is not meaningful marked. Used by the check of the
// baselines and by the README's script test.
#pragma once

#include "regression_scenes.h"

#include "ref_camera.h"

#include <vtkPNGReader.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace mapper_test
{

/// A PNG's RGB as flat RGBA floats (alpha 0), row 0 at the bottom.
inline std::vector<float> readPNG(const std::string& path, int& w, int& h)
{
  vtkNew<vtkPNGReader> png;
  png->SetFileName(path.c_str());
  png->Update();
  vtkImageData* im = png->GetOutput();
  w = im->GetDimensions()[0];
  h = im->GetDimensions()[1];
  return rgbFloats(im);
}

/// Per pixel, t along the reference's (unit) ray of the first hit of the sphere, +inf
/// where it misses.
inline std::vector<double> sphereHits(const vfray::CameraDesc& desc, const Sphere& sp)
{
  const vfref::RayCamera c = vfref::RayCamera::fromDesc(desc);
  std::vector<double> t(std::size_t(c.width) * c.height, INFINITY);
  const vfref::Vec3 centre{ sp.centre.x, sp.centre.y, sp.centre.z };
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i)
    {
      vfref::Vec3 o, d;
      c.ray(i, j, o, d);
      const vfref::Vec3 oc = o - centre;
      const double b = vfref::dot(oc, d), q = vfref::dot(oc, oc) - sp.radius * sp.radius;
      const double disc = b * b - q;
      if (disc >= 0.0 && -b - std::sqrt(disc) > 0.0)
        t[std::size_t(j) * c.width + i] = -b - std::sqrt(disc);
    }
  return t;
}

/// The w x h premultiplied image as vtkRayCastImageDisplayHelper shows it in a W x H
/// viewport: a 16-bit texture whose corner texel centres lie on the viewport's edges,
/// linearly filtered at the window's pixel centres, over a black background.
inline std::vector<double> magnify(const std::vector<double>& img, int w, int h, int W, int H)
{
  auto texel = [&](int i, int j, int k) {
    const double c = std::min(std::max(img[4 * (std::size_t(j) * w + i) + k], 0.0), 1.0);
    return std::floor(c * 65535.0 + 0.5) / 65535.0;
  };
  std::vector<double> out(4 * std::size_t(W) * H, 0.0);
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I)
    {
      const double x = (I + 0.5) / W * (w - 1), y = (J + 0.5) / H * (h - 1);
      const int i = std::min(int(x), w - 2), j = std::min(int(y), h - 2);
      const double fx = x - i, fy = y - j;
      for (int k = 0; k < 4; ++k)
        out[4 * (std::size_t(J) * W + I) + k] = (1 - fy) * ((1 - fx) * texel(i, j, k) + fx * texel(i + 1, j, k)) +
          fy * ((1 - fx) * texel(i, j + 1, k) + fx * texel(i + 1, j + 1, k));
    }
  return out;
}

/// The mapper's image size for a viewport (vtkVFRayView's imageSize): h rays down,
/// w across as square as whole numbers allow.
inline void rayGridSize(const int viewport[2], float sampleDistance, int& w, int& h)
{
  h = std::max(2, int(float(viewport[1]) / sampleDistance));
  w = std::max(2, 1 + int(std::lround(double(h - 1) * viewport[0] / viewport[1])));
}

/// The window of scene `s` (s.size x s.size) as the reference renders it, RGBA
/// premultiplied, row 0 at the bottom; `compared` marks the pixels to compare.
inline std::vector<double> referenceWindow(const RegressionScene& s, std::vector<char>& compared)
{
  const int W = s.size, H = s.size;
  // The scene's camera, as the regression test sets it (nothing is rendered here).
  auto property = propertyOf(s.tf);
  Stage st(s.grid, property, s.size, s.size);
  setUp(st, s);
  vfray::Scene ref;
  ref.mesh = s.referenceMesh ? *s.referenceMesh : hostMesh(s.grid);
  ref.tf = s.tf;
  // The reference at the mapper's rays, shown as the display helper shows them. The
  // helper puts the corner texel centres on the viewport's edges, so even at sample
  // distance 1 the rays are not at the window's pixel centres (up to half a pixel off)
  // and each window pixel mixes two rays per axis: against a reference at the pixel
  // centres, that shift is an error at every silhouette (RMSE 2.7e-3 on the C shell) that
  // says nothing about the rays. At sample distance 2 a full-resolution reference would
  // measure the magnification, not the rays.
  int w = 0, h = 0;
  const int viewport[2] = { W, H };
  rayGridSize(viewport, s.sampleDistance, w, h);
  ref.camera = cameraOf(st.renderer, w, h, true);
  std::vector<double> far = planeDistance(st.renderer, ref.camera, s.plane);
  if (s.sphere)
  {
    const std::vector<double> hit = sphereHits(ref.camera, *s.sphere);
    for (std::size_t p = 0; p < far.size(); ++p)
      far[p] = std::min(far[p], hit[p]);
  }
  std::vector<double> expected = magnify(vfref::render(ref, {}, &far).rgba, w, h, W, H);
  compared.assign(std::size_t(W) * H, 1);
  if (s.sphere)
  {
    // The volume in front of the sphere over the sphere's colour at each window pixel.
    // At the silhouette a window pixel mixes rays on both sides, whose Z-buffer depth the
    // mapper reads at the pixel under each ray (up to half a pixel away): the image there
    // depends on where the sphere's edge crosses the pixels, not on the volume, so pixels
    // next to a pixel on the other side of the silhouette are not compared.
    const std::vector<double> hit = sphereHits(cameraOf(st.renderer, W, H, false), *s.sphere);
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
      {
        const std::size_t p = std::size_t(j) * W + i;
        if (std::isfinite(hit[p]))
          for (int k = 0; k < 3; ++k)
            expected[4 * p + k] += (1.0 - expected[4 * p + 3]) * s.sphere->color[k];
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
          {
            const int ii = std::min(std::max(i + di, 0), W - 1), jj = std::min(std::max(j + dj, 0), H - 1);
            if (std::isfinite(hit[std::size_t(jj) * W + ii]) != std::isfinite(hit[p]))
              compared[p] = 0;
          }
      }
  }
  return expected;
}

struct WindowError
{
  double rmse = INFINITY, max = INFINITY;
  std::size_t compared = 0;
  double covered = 0.0; ///< fraction of the image's pixels that are not black
};

/// RMSE and max over RGB of an 8-bit image (as floats) against the reference window
/// quantised to 8 bits, over the compared pixels.
inline WindowError compareWindow(const std::vector<double>& expected, const std::vector<char>& compared,
  const std::vector<float>& base)
{
  WindowError e;
  if (base.size() != expected.size() || base.size() != 4 * compared.size())
    return e;
  double sum = 0.0, max = 0.0, covered = 0.0;
  std::size_t n = 0;
  for (std::size_t p = 0; p < compared.size(); ++p)
  {
    covered += base[4 * p] + base[4 * p + 1] + base[4 * p + 2] > 0.0f;
    if (!compared[p])
      continue;
    ++n;
    for (int k = 0; k < 3; ++k)
    {
      const double q = std::round(std::min(std::max(expected[4 * p + k], 0.0), 1.0) * 255.0) / 255.0;
      const double d = q - double(base[4 * p + k]);
      sum += d * d;
      max = std::max(max, std::fabs(d));
    }
  }
  e.rmse = std::sqrt(sum / (3.0 * double(n)));
  e.max = max;
  e.compared = n;
  e.covered = covered / double(compared.size());
  return e;
}

} // namespace mapper_test
