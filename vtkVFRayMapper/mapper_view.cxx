#include "mapper_view.h"

#include "camera_from_vtk.h"

#include "vfray/error.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkvfray
{
namespace
{
constexpr int kSamples = 1024; // pieces of a sampled (non-linear) function
} // namespace

void imageSize(const int viewport[2], float sampleDistance, int& w, int& h)
{
  h = std::max(1, int(float(viewport[1]) / sampleDistance));
  // W h / H texels of H / h pixels span W; the tolerance keeps a whole number whole.
  const double across = double(viewport[0]) * h / viewport[1];
  w = std::max(1, int(std::ceil(across - 1e-9 * across)));
}

bool isSimilarity(vtkMatrix4x4* m, double& scale)
{
  double a[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      a[r][c] = m->GetElement(r, c);
  const double det = vtkMath::Determinant3x3(a);
  const double s = std::cbrt(det);
  bool similarity = det > 0.0 && std::isfinite(det) && m->GetElement(3, 0) == 0.0 && m->GetElement(3, 1) == 0.0 &&
    m->GetElement(3, 2) == 0.0 && m->GetElement(3, 3) == 1.0;
  for (int i = 0; similarity && i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      double dot = 0.0; // (A^T A)_ij = s^2 delta_ij for a similarity
      for (int k = 0; k < 3; ++k)
        dot += a[k][i] * a[k][j];
      if (std::fabs(dot - (i == j ? s * s : 0.0)) > 1e-6 * s * s)
        similarity = false;
    }
  scale = s;
  return similarity;
}

View makeView(vtkRenderer* ren, vtkVolume* vol, int w, int h)
{
  View v;
  int x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&v.viewport[0], &v.viewport[1], &x0, &y0);
  if (v.viewport[0] <= 0 || v.viewport[1] <= 0)
    throw vfray::Error("the viewport is empty");
  vtkCamera* cam = ren->GetActiveCamera();
  const double aspect = double(v.viewport[0]) / double(v.viewport[1]);

  // A similarity moves the camera into data coordinates, lengths scaling by one factor;
  // for any other matrix the points are in world coordinates already.
  double s = 1.0;
  vtkNew<vtkMatrix4x4> inv;
  if (isSimilarity(vol->GetMatrix(), s))
    vtkMatrix4x4::Invert(vol->GetMatrix(), inv);
  else
    s = 1.0;
  v.scale = s;

  v.camera = cameraFromVTK(cam, w, h, aspect, inv, s);
  // h texels span the view height, as the library's camera has it (pitch = view height
  // / h), centred on the view as the viewport is.
  v.pitch = double(v.viewport[1]) / double(h);

  const double* wc = cam->GetWindowCenter();
  if (wc[0] != 0.0 || wc[1] != 0.0)
    v.warnings.push_back("camera window centre (ignored)");
  if (cam->GetUseOffAxisProjection())
    v.warnings.push_back("off-axis projection (ignored)");
  if (cam->GetUseExplicitProjectionTransformMatrix())
    v.warnings.push_back("explicit projection matrix (ignored)");
  const double* shear = cam->GetViewShear();
  if (shear[0] != 0.0 || shear[1] != 0.0)
    v.warnings.push_back("camera view shear (ignored)");

  vtkMatrix4x4* p = cam->GetProjectionTransformMatrix(aspect, -1.0, 1.0);
  v.p22 = p->GetElement(2, 2);
  v.p23 = p->GetElement(2, 3);
  v.p32 = p->GetElement(3, 2);
  v.p33 = p->GetElement(3, 3);
  return v;
}

bool zbufferToDepth(const View& v, const float* zbuf, std::vector<float>& depth)
{
  bool any = false;
  const vfray::Camera c = vfray::Camera::fromDesc(v.camera);
  const int w = c.width, h = c.height, W = v.viewport[0], H = v.viewport[1];
  depth.assign(std::size_t(w) * std::size_t(h), std::numeric_limits<float>::infinity());
  // The pixel under each ray (see View); at sample distance 1, pixel (i, j) itself.
  auto under = [](double x, int n) { return std::min(n - 1, std::max(0, int(std::floor(x)))); };
  for (int j = 0; j < h; ++j)
  {
    const int py = under((j + 0.5) * v.pitch, H);
    for (int i = 0; i < w; ++i)
    {
      const int px = under(0.5 * W + (i + 0.5 - 0.5 * w) * v.pitch, W);
      const float z = zbuf[std::size_t(py) * W + px];
      if (!(z < 1.0f))
        continue;
      // View depth d (world units, along the view direction) from normalized depth zn:
      // zn (-p32 d + p33) = -p22 d + p23.
      const double zn = 2.0 * double(z) - 1.0;
      const double den = zn * v.p32 - v.p22;
      if (den == 0.0)
        continue;
      const double dWorld = (zn * v.p33 - v.p23) / den;
      double t = dWorld / v.scale;
      if (!c.parallel)
        t /= double(glm::dot(c.ray(i, j).dir, c.forward));
      depth[std::size_t(j) * w + i] = float(std::max(t, 0.0));
      any = true;
    }
  }
  return any;
}

namespace
{

/// Piecewise-linear colour nodes of a colour transfer function: its nodes where it is
/// linear between them (RGB space, midpoint 0.5, sharpness 0), else samples.
void colorNodes(vtkColorTransferFunction* f, std::vector<vfray::ColorPoint>& out, std::vector<std::string>& warnings)
{
  const int n = f->GetSize();
  // Midpoints, sharpness and log scale reshape the function between its nodes, possibly
  // into near-steps, which the user should hear of; another colour space (ParaView's
  // default Diverging, Lab) only bends a smooth curve, which the samples follow closely.
  bool shaped = f->GetScale() != VTK_CTF_LINEAR;
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < n; ++i)
  {
    double node[6];
    f->GetNodeValue(i, node);
    shaped = shaped || node[4] != 0.5 || node[5] != 0.0;
    lo = i == 0 ? node[0] : std::min(lo, node[0]);
    hi = i == 0 ? node[0] : std::max(hi, node[0]);
  }
  const bool linear = !shaped && f->GetColorSpace() == VTK_CTF_RGB;
  if (linear || n < 2)
    for (int i = 0; i < n; ++i)
    {
      double node[6];
      f->GetNodeValue(i, node);
      out.push_back({ float(node[0]), float(node[1]), float(node[2]), float(node[3]) });
    }
  else
  {
    if (shaped)
      warnings.push_back("colour transfer function is not linear between its nodes (midpoint, "
                         "sharpness or log scale): sampled in " +
        std::to_string(kSamples) + " pieces");
    for (int k = 0; k <= kSamples; ++k)
    {
      const double x = lo + (hi - lo) * k / kSamples;
      double rgb[3];
      f->GetColor(x, rgb);
      out.push_back({ float(x), float(rgb[0]), float(rgb[1]), float(rgb[2]) });
    }
  }
  if (!f->GetClamping() && !out.empty())
  {
    // Black outside the nodes: a step at each end.
    const vfray::ColorPoint first = out.front(), last = out.back();
    out.insert(out.begin(), { first.s, 0.0f, 0.0f, 0.0f });
    out.push_back({ last.s, 0.0f, 0.0f, 0.0f });
  }
}

/// The same for a piecewise function (opacity, or gray colour).
void scalarNodes(
  vtkPiecewiseFunction* f, std::vector<vfray::OpacityPoint>& out, const char* what, std::vector<std::string>& warnings)
{
  const int n = f->GetSize();
  bool linear = !f->GetUseLogScale();
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < n; ++i)
  {
    double node[4];
    f->GetNodeValue(i, node);
    linear = linear && node[2] == 0.5 && node[3] == 0.0;
    lo = i == 0 ? node[0] : std::min(lo, node[0]);
    hi = i == 0 ? node[0] : std::max(hi, node[0]);
  }
  if (linear || n < 2)
    for (int i = 0; i < n; ++i)
    {
      double node[4];
      f->GetNodeValue(i, node);
      out.push_back({ float(node[0]), float(node[1]) });
    }
  else
  {
    warnings.push_back(std::string(what) +
      " function is not linear between its nodes (midpoint, sharpness or log scale): sampled in " +
      std::to_string(kSamples) + " pieces");
    for (int k = 0; k <= kSamples; ++k)
    {
      const double x = lo + (hi - lo) * k / kSamples;
      out.push_back({ float(x), float(f->GetValue(x)) });
    }
  }
  if (!f->GetClamping() && !out.empty())
  {
    const vfray::OpacityPoint first = out.front(), last = out.back();
    out.insert(out.begin(), { first.s, 0.0f });
    out.push_back({ last.s, 0.0f });
  }
}

} // namespace

vfray::TransferFunction transferFunction(vtkVolumeProperty* property, double scale, std::vector<std::string>& warnings)
{
  vfray::TransferFunction tf;
  if (property->GetColorChannels(0) == 1)
  {
    std::vector<vfray::OpacityPoint> gray;
    scalarNodes(property->GetGrayTransferFunction(0), gray, "gray transfer", warnings);
    for (const vfray::OpacityPoint& g : gray)
      tf.color.push_back({ g.s, g.a, g.a, g.a });
  }
  else
    colorNodes(property->GetRGBTransferFunction(0), tf.color, warnings);
  scalarNodes(property->GetScalarOpacity(0), tf.opacity, "scalar opacity", warnings);
  if (tf.color.empty())
    throw vfray::Error("the colour transfer function has no nodes");
  if (tf.opacity.empty())
    throw vfray::Error("the scalar opacity function has no nodes");
  // Attenuation per world length is opacity / unit distance; the rays measure data
  // lengths, which are world lengths / scale.
  tf.unitDistance = float(property->GetScalarOpacityUnitDistance(0) / scale);
  return tf;
}

} // namespace vtkvfray
