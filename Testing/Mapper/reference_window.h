// The reference renderer's image of a regression scene as the window should show it: at
// the window's pixel centres (magnified as the mapper draws a smaller image), with the
// pixels where that comparison is not meaningful marked. Used by the check of the
// baselines and by the test of vtkVFRayMapper/README.md's script.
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
/// where it misses; `closest`, if given, receives the ray's closest distance to the
/// centre over the radius.
inline std::vector<double> sphereHits(
  const vfray::CameraDesc& desc, const Sphere& sp, std::vector<double>* closest = nullptr)
{
  const vfref::RayCamera c = vfref::RayCamera::fromDesc(desc);
  std::vector<double> t(std::size_t(c.width) * c.height, INFINITY);
  if (closest)
    closest->assign(t.size(), INFINITY);
  const vfref::Vec3 centre{ sp.centre.x, sp.centre.y, sp.centre.z };
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i)
    {
      vfref::Vec3 o, d;
      c.ray(i, j, o, d);
      const vfref::Vec3 oc = o - centre;
      const double b = vfref::dot(oc, d), q = vfref::dot(oc, oc) - sp.radius * sp.radius;
      const double disc = b * b - q;
      if (closest && b < 0.0)
        (*closest)[std::size_t(j) * c.width + i] =
          std::sqrt(std::max(q + sp.radius * sp.radius - b * b, 0.0)) / sp.radius;
      if (disc >= 0.0 && -b - std::sqrt(disc) > 0.0)
        t[std::size_t(j) * c.width + i] = -b - std::sqrt(disc);
    }
  return t;
}

/// The w x h premultiplied image as vtkVFRayMapper draws it in a W x H viewport (a
/// smaller image, ImageSampleDistance > 1): square texels of H / h pixels spanning the
/// viewport's height, centred across, linearly filtered at the window's pixel centres
/// (clamped at the edges), over a black background.
inline std::vector<double> magnify(const std::vector<double>& img, int w, int h, int W, int H)
{
  const double pitch = double(H) / h;
  std::vector<double> out(4 * std::size_t(W) * H, 0.0);
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I)
    {
      // Continuous texel coordinates (texel centres at k + 0.5) of the pixel centre.
      const double x = std::min(std::max((I + 0.5 - 0.5 * W) / pitch + 0.5 * w - 0.5, 0.0), w - 1.0);
      const double y = std::min(std::max((J + 0.5) / pitch - 0.5, 0.0), h - 1.0);
      const int i = std::min(int(x), std::max(w - 2, 0)), j = std::min(int(y), std::max(h - 2, 0));
      const int i1 = std::min(i + 1, w - 1), j1 = std::min(j + 1, h - 1);
      const double fx = x - i, fy = y - j;
      auto at = [&](int ii, int jj, int k) { return img[4 * (std::size_t(jj) * w + ii) + k]; };
      for (int k = 0; k < 4; ++k)
        out[4 * (std::size_t(J) * W + I) + k] =
          (1 - fy) * ((1 - fx) * at(i, j, k) + fx * at(i1, j, k)) + fy * ((1 - fx) * at(i, j1, k) + fx * at(i1, j1, k));
    }
  return out;
}

/// The mapper's image size for a viewport (mapper_view.h's imageSize): h rays down, w
/// square texels across that cover the width.
inline void rayGridSize(const int viewport[2], float sampleDistance, int& w, int& h)
{
  h = std::max(1, int(float(viewport[1]) / sampleDistance));
  const double across = double(viewport[0]) * h / viewport[1];
  w = std::max(1, int(std::ceil(across - 1e-9 * across)));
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
  // The reference at the mapper's rays: at sample distance 1 the window's pixel centres,
  // which the window shows as they are. A smaller image is magnified as the mapper draws
  // it (a full-resolution reference would measure the magnification, not the rays).
  int w = 0, h = 0;
  const int viewport[2] = { W, H };
  rayGridSize(viewport, s.sampleDistance, w, h);
  ref.camera = cameraOf(st.renderer, w, h);
  std::vector<double> far = planeDistance(st.renderer, ref.camera, s.plane);
  if (s.sphere)
  {
    const std::vector<double> hit = sphereHits(ref.camera, *s.sphere);
    for (std::size_t p = 0; p < far.size(); ++p)
      far[p] = std::min(far[p], hit[p]);
  }
  std::vector<double> expected = vfref::render(ref, {}, &far).rgba;
  if (w != W || h != H)
    expected = magnify(expected, w, h, W, H);
  compared.assign(std::size_t(W) * H, 1);
  if (s.sphere)
  {
    // The volume in front of the sphere over the sphere's colour at each window pixel.
    // The window's sphere is a polygon inscribed in the reference's (within 0.1% of its
    // radius), so the two differ at pixel centres near the silhouette: in whether they
    // hit, and in depth (the polygon's lags by up to a quarter of a world unit there).
    // Pixels whose ray passes within 1% of the radius of the silhouette are not compared.
    std::vector<double> closest;
    const std::vector<double> hit = sphereHits(cameraOf(st.renderer, W, H), *s.sphere, &closest);
    for (std::size_t p = 0; p < hit.size(); ++p)
    {
      if (std::isfinite(hit[p]))
        for (int k = 0; k < 3; ++k)
          expected[4 * p + k] += (1.0 - expected[4 * p + 3]) * s.sphere->color[k];
      compared[p] = std::fabs(closest[p] - 1.0) >= 0.01;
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
inline WindowError compareWindow(
  const std::vector<double>& expected, const std::vector<char>& compared, const std::vector<float>& base)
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
