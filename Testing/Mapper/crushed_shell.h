// The crushed shell: a thin tube of hexahedra crushed along its axis into folds whose
// layers pass through each other, as a crash simulation leaves a tube buckled against a
// wall, with a von Mises stress of its material points. Shared by the mapper's tangled
// test and write_crushed_shell (the .vtu, the views and the reference images the
// ParaView tests read): the one definition of the scene.
#pragma once

#include "regression_scenes.h"

#include <vtkCellType.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace mapper_test
{

struct CrushedShell
{
  double radius = 1.0;     ///< of the wall's mid-surface before the crush
  double thickness = 0.12; ///< of the wall
  double length = 2.0;     ///< of the tube before the crush
  int layers = 3;          ///< hexahedra through the wall
  int around = 40;         ///< hexahedra around the tube
  int along = 48;          ///< hexahedra along the tube
  int folds = 3;           ///< waves of the accordion along the tube
  double crush = 0.45;     ///< the crushed length over the length
  /// The wall's steepest way back along the axis over its mean way forward: past 1 each
  /// wave folds back over itself (a Z in the wall's section, three layers deep); here
  /// the Zs of neighbouring waves overlap too, four and five deep.
  double overfold = 4.7;
  double lobe = 0.5; ///< the folds' outward bulge, in wall thicknesses
  int lobes = 4;     ///< bulges around the tube (the diamond mode of a crushed tube)

  /// The point of material coordinates u (through the wall, -0.5 inside to 0.5
  /// outside), theta (around) and s (along, 0 to 1).
  glm::dvec3 point(double u, double theta, double s) const
  {
    const double w = 2.0 * kPi * folds;
    const double z = length * crush * (s + overfold / w * std::sin(w * s));
    const double bulge = lobe * thickness * 0.5 * (1.0 - std::cos(w * s)) * (1.0 + 0.5 * std::cos(lobes * theta));
    const double r = radius + thickness * u + bulge;
    return { r * std::cos(theta), r * std::sin(theta), z };
  }
  /// The von Mises stress of plane stress at a material point: an axial membrane
  /// compression that varies around the tube, the folds' bending (opposite on the two
  /// faces of the wall, largest at the hinges) and a hoop stress where the wall bulges.
  /// Smooth: the axial stress never vanishes.
  double stress(double u, double theta, double s) const
  {
    const double w = 2.0 * kPi * folds;
    const double axial = -(0.6 + 0.2 * std::cos(theta)) + 0.6 * u * std::sin(w * s);
    const double hoop = 0.3 * (1.0 - std::cos(w * s)) * (1.0 + 0.5 * std::cos(lobes * theta));
    return std::sqrt(axial * axial - axial * hoop + hoop * hoop);
  }
  /// A linear field of the position. Every tet's interpolant of it is the field itself,
  /// so where layers overlap they agree on its value at every point, and an image of it
  /// does not depend on which layer's scalar is drawn there (for "von_mises" it does).
  static double linear(const glm::dvec3& p) { return 0.3 * p.x + 0.2 * p.y + 0.5 * p.z; }
  /// The grid: (layers + 1) x around x (along + 1) points (closed around), hexahedra
  /// (VTK_HEXAHEDRON) ordered inside to outside, around, along; the point arrays
  /// "von_mises" (stress, the active scalars) and "linear" (linear).
  vtkSmartPointer<vtkUnstructuredGrid> grid() const
  {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkFloatArray> vm, lin;
    vm->SetName("von_mises");
    lin->SetName("linear");
    for (int k = 0; k <= along; ++k)
      for (int j = 0; j < around; ++j)
        for (int i = 0; i <= layers; ++i)
        {
          const double u = double(i) / layers - 0.5, theta = 2.0 * kPi * j / around, s = double(k) / along;
          const glm::dvec3 p = point(u, theta, s);
          pts->InsertNextPoint(p.x, p.y, p.z);
          vm->InsertNextValue(float(stress(u, theta, s)));
          lin->InsertNextValue(float(linear(p)));
        }
    auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
    g->SetPoints(pts);
    g->GetPointData()->SetScalars(vm);
    g->GetPointData()->AddArray(lin);
    auto id = [this](int i, int j, int k) { return vtkIdType(i + (layers + 1) * ((j % around) + around * k)); };
    g->Allocate(vtkIdType(layers) * around * along);
    for (int k = 0; k < along; ++k)
      for (int j = 0; j < around; ++j)
        for (int i = 0; i < layers; ++i)
        {
          // Bottom (k) counter-clockwise seen from above (+z), then top: positive volume
          // before the crush.
          const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
          g->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
        }
    return g;
  }
};

/// The views of the tests (azimuth and elevation after VTK's ResetCamera, Stage::orbit
/// and vfray_pv.orbit_camera): along the axis through the accordion, from 15 degrees
/// above the side across the folds, and obliquely.
constexpr std::array<std::array<double, 2>, 3> kCrushedShellViews = { { { 0.0, 0.0 }, { 0.0, 75.0 }, { 30.0, 20.0 } } };
/// The window's size in pixels (square), and the rainbow's opacity and unit distance.
constexpr int kCrushedShellSize = 128;
constexpr float kCrushedShellOpacity = 0.8f;
constexpr float kCrushedShellUnitDistance = 0.1f;
inline vfray::TransferFunction crushedShellTF(vtkDataSet* grid)
{
  return rainbowOf(grid, kCrushedShellOpacity, kCrushedShellUnitDistance);
}

/// How tangled a mesh of tets is: the tets of negative signed volume, and per tet how
/// many tets hold its centroid (its own included): the layers that overlap there.
struct Tangledness
{
  std::size_t tets = 0, inverted = 0;
  int maxDepth = 0;
  std::vector<std::size_t> tetsAtDepth; ///< index: depth
};

inline Tangledness tangledness(const vfray::HostMesh& m)
{
  Tangledness r;
  r.tets = m.numTets();
  auto at = [&m](std::size_t t, int k) {
    const std::size_t p = std::size_t(m.tets[4 * t + k]);
    return glm::dvec3(m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]);
  };
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (std::size_t p = 0; p < m.numPoints(); ++p)
  {
    const glm::dvec3 x(m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]);
    lo = glm::min(lo, x);
    hi = glm::max(hi, x);
  }
  // Tets binned by their bounding boxes on a grid of about one tet per bin.
  const int nb = std::max(1, int(std::cbrt(double(r.tets))));
  const glm::dvec3 cell = (hi - lo) / double(nb) + 1e-12;
  auto bin = [&](const glm::dvec3& x) {
    return glm::clamp(glm::ivec3((x - lo) / cell), glm::ivec3(0), glm::ivec3(nb - 1));
  };
  std::vector<std::vector<std::size_t>> bins(std::size_t(nb) * nb * nb);
  auto index = [nb](const glm::ivec3& b) { return (std::size_t(b.z) * nb + b.y) * nb + b.x; };
  for (std::size_t t = 0; t < r.tets; ++t)
  {
    glm::dvec3 a(INFINITY), b(-INFINITY);
    for (int k = 0; k < 4; ++k)
    {
      a = glm::min(a, at(t, k));
      b = glm::max(b, at(t, k));
    }
    const glm::ivec3 b0 = bin(a), b1 = bin(b);
    for (int z = b0.z; z <= b1.z; ++z)
      for (int y = b0.y; y <= b1.y; ++y)
        for (int x = b0.x; x <= b1.x; ++x)
          bins[index({ x, y, z })].push_back(t);
    const double v = glm::dot(at(t, 1) - at(t, 0), glm::cross(at(t, 2) - at(t, 0), at(t, 3) - at(t, 0)));
    r.inverted += v < 0.0 ? 1 : 0;
  }
  // Strictly inside (barycentric coordinates above a small margin): a neighbour across
  // a shared face does not count.
  auto holds = [&](std::size_t t, const glm::dvec3& x) {
    const glm::dvec3 p0 = at(t, 0);
    const glm::dmat3 e(at(t, 1) - p0, at(t, 2) - p0, at(t, 3) - p0);
    if (std::fabs(glm::determinant(e)) < 1e-300)
      return false;
    const glm::dvec3 b = glm::inverse(e) * (x - p0);
    return b.x > 1e-9 && b.y > 1e-9 && b.z > 1e-9 && b.x + b.y + b.z < 1.0 - 1e-9;
  };
  for (std::size_t t = 0; t < r.tets; ++t)
  {
    const glm::dvec3 c = 0.25 * (at(t, 0) + at(t, 1) + at(t, 2) + at(t, 3));
    int depth = 0;
    for (std::size_t u : bins[index(bin(c))])
      depth += holds(u, c) ? 1 : 0;
    if (std::size_t(depth) >= r.tetsAtDepth.size())
      r.tetsAtDepth.resize(std::size_t(depth) + 1, 0);
    ++r.tetsAtDepth[std::size_t(depth)];
    r.maxDepth = std::max(r.maxDepth, depth);
  }
  return r;
}

} // namespace mapper_test
