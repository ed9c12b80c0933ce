// Generated meshes for tests and benchmarks: tetrahedralized structured grids and
// 1-to-8 refinement.
#include "vfray/generate.h"
#include "vfray/error.h"
#include "vfray/host_memory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <string>

#if defined(_OPENMP)
#include <parallel/algorithm>
#endif

namespace vfray
{

HostMesh structuredTets(int nx, int ny, int nz, HexSplit split, const GridMap& map, const ScalarField& field)
{
  if (nx < 1 || ny < 1 || nz < 1)
    throw Error("structured grid: every dimension needs at least one cell");
  HostMesh m;
  const int px = nx + 1, py = ny + 1, pz = nz + 1;
  const std::size_t np = std::size_t(px) * py * pz;
  m.points.resize(3 * np);
  m.scalars.resize(np);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j < py; ++j)
      for (int i = 0; i < px; ++i)
      {
        const std::size_t id = i + std::size_t(px) * (j + std::size_t(py) * k);
        const glm::dvec3 p = map({ double(i) / nx, double(j) / ny, double(k) / nz });
        m.points[3 * id] = float(p.x);
        m.points[3 * id + 1] = float(p.y);
        m.points[3 * id + 2] = float(p.z);
        m.scalars[id] = float(field(p));
      }

  // Corner c of a cell has offsets (c & 1, c >> 1 & 1, c >> 2 & 1).
  static const int kSix[6][4] = { { 0, 1, 3, 7 }, { 0, 1, 5, 7 }, { 0, 2, 3, 7 }, { 0, 2, 6, 7 }, { 0, 4, 5, 7 },
    { 0, 4, 6, 7 } };
  static const int kFiveEven[5][4] = { { 0, 3, 5, 6 }, { 1, 0, 3, 5 }, { 2, 0, 3, 6 }, { 4, 0, 5, 6 }, { 7, 3, 5, 6 } };
  static const int kFiveOdd[5][4] = { { 1, 2, 4, 7 }, { 0, 1, 2, 4 }, { 3, 1, 2, 7 }, { 5, 1, 4, 7 }, { 6, 2, 4, 7 } };
  const int per = split == HexSplit::Six ? 6 : 5;
  const std::size_t cells = std::size_t(nx) * ny * nz;
  m.tets.resize(4 * per * cells);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        const std::size_t cell = i + std::size_t(nx) * (j + std::size_t(ny) * k);
        int64_t corner[8];
        for (int c = 0; c < 8; ++c)
          corner[c] = (i + (c & 1)) + int64_t(px) * ((j + (c >> 1 & 1)) + int64_t(py) * (k + (c >> 2 & 1)));
        const int(*table)[4] = split == HexSplit::Six ? kSix : ((i + j + k) & 1 ? kFiveOdd : kFiveEven);
        for (int t = 0; t < per; ++t)
          for (int v = 0; v < 4; ++v)
            m.tets[4 * (per * cell + t) + v] = corner[table[t][v]];
      }
  return m;
}

glm::dvec3 unitCube(const glm::dvec3& p)
{
  return p;
}

glm::dvec3 cShell(const glm::dvec3& p)
{
  const double r = 0.5 + 0.5 * p.x;
  const double theta = 1.5 * 3.14159265358979323846 * p.y;
  return { r * std::cos(theta), r * std::sin(theta), p.z - 0.5 };
}

glm::dvec3 foldedCube(const glm::dvec3& p)
{
  constexpr double kPi = 3.14159265358979323846;
  const double sx = std::sin(kPi * p.x), sy = std::sin(kPi * p.y), sz = std::sin(kPi * p.z);
  // d x' / d x = 1 + 0.6 pi cos(2 pi x) sy^2 sz^2 < 0 where the bump is high: a Z fold.
  // d z' / d z = 1 + 0.45 pi cos(pi z) sx^2 sy^2 < 0 near z = 1: the layer under the
  // top face is pushed through it (up to z' = 1.07).
  return { p.x + 0.3 * std::sin(2.0 * kPi * p.x) * sy * sy * sz * sz, p.y, p.z + 0.45 * sz * sx * sx * sy * sy };
}

double defaultSceneField(const glm::dvec3& p)
{
  return std::sin(4.0 * p.x + 1.0) * std::cos(3.0 * p.y) * std::cos(2.5 * p.z) + 0.6 * p.z;
}

HostMesh defaultSceneMesh(int n)
{
  return structuredTets(n, 4 * n, n, HexSplit::Six, cShell, defaultSceneField);
}

namespace
{
/// What refining nt tets takes: 8 x 32 bytes of ids a tet and about as many points as
/// tets (16 bytes each), and the edges' keys (6 x 8 bytes a tet of the input).
double refinedBytes(std::size_t nt)
{
  return 8.0 * double(nt) * (32.0 + 16.0) + 48.0 * double(nt);
}
std::string refineOutOfMemory(std::size_t nt)
{
  return "refine8: out of host memory for " + std::to_string(8 * nt) + " tets";
}

HostMesh refine(const HostMesh& in)
{
  const std::size_t np = in.numPoints(), nt = in.numTets();
  if (np > kMaxPoints)
    throw Error(
      "refine8: " + std::to_string(np) + " points exceed the layout's limit of " + std::to_string(kMaxPoints));
  // Refused before anything is allocated: the result could not be drawn.
  if (nt > kMaxTets / 8)
    throw Error("refine8: 8 x " + std::to_string(nt) + " tets exceed the layout's limit of " +
      std::to_string(kMaxTets) + " tets; refine fewer times");
  checkHostMemory(refinedBytes(nt), refineOutOfMemory(nt), "refine fewer times");
  static const int kEdge[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  auto key = [](int64_t a, int64_t b) {
    return a < b ? uint64_t(a) << 32 | uint64_t(b) : uint64_t(b) << 32 | uint64_t(a);
  };
  std::vector<uint64_t> edges(6 * nt);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(nt); ++t)
    for (int e = 0; e < 6; ++e)
      edges[6 * t + e] = key(in.tets[4 * t + kEdge[e][0]], in.tets[4 * t + kEdge[e][1]]);
#if defined(_OPENMP)
  __gnu_parallel::sort(edges.begin(), edges.end(), __gnu_parallel::balanced_quicksort_tag()); // in place
#else
  std::sort(edges.begin(), edges.end());
#endif
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // A point a new edge: refused before the refined mesh is made, which no layout could take.
  if (np + edges.size() > kMaxPoints)
    throw Error("refine8: " + std::to_string(np + edges.size()) + " points exceed the layout's limit of " +
      std::to_string(kMaxPoints) + "; refine fewer times");

  HostMesh out;
  const std::size_t ne = edges.size();
  out.points.resize(3 * (np + ne));
  out.scalars.resize(np + ne);
  std::copy(in.points.begin(), in.points.end(), out.points.begin());
  std::copy(in.scalars.begin(), in.scalars.end(), out.scalars.begin());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t e = 0; e < std::ptrdiff_t(ne); ++e)
  {
    const std::size_t a = edges[e] >> 32, b = edges[e] & 0xffffffffu, id = np + e;
    for (int k = 0; k < 3; ++k)
      out.points[3 * id + k] = float(0.5 * (double(in.points[3 * a + k]) + in.points[3 * b + k]));
    out.scalars[id] = float(0.5 * (double(in.scalars[a]) + in.scalars[b]));
  }

  out.tets.resize(32 * nt);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(nt); ++t)
  {
    const int64_t* v = &in.tets[4 * t];
    int64_t mid[6]; // m01 m02 m03 m12 m13 m23
    for (int e = 0; e < 6; ++e)
      mid[e] = int64_t(np) +
        (std::lower_bound(edges.begin(), edges.end(), key(v[kEdge[e][0]], v[kEdge[e][1]])) - edges.begin());
    enum
    {
      m01,
      m02,
      m03,
      m12,
      m13,
      m23
    };
    const std::array<std::array<int64_t, 4>, 4> corners = { { { v[0], mid[m01], mid[m02], mid[m03] },
      { v[1], mid[m01], mid[m12], mid[m13] }, { v[2], mid[m02], mid[m12], mid[m23] },
      { v[3], mid[m03], mid[m13], mid[m23] } } };
    // The inner octahedron, split along its shortest diagonal; each diagonal's equator
    // is listed in cyclic order.
    static const int kAxis[3][2] = { { m01, m23 }, { m02, m13 }, { m03, m12 } };
    static const int kRing[3][4] = { { m02, m03, m13, m12 }, { m01, m03, m23, m12 }, { m01, m02, m23, m13 } };
    auto length2 = [&](int64_t a, int64_t b) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        const double d = double(out.points[3 * a + k]) - out.points[3 * b + k];
        s += d * d;
      }
      return s;
    };
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (length2(mid[kAxis[a][0]], mid[kAxis[a][1]]) < length2(mid[kAxis[axis][0]], mid[kAxis[axis][1]]))
        axis = a;
    int64_t* o = &out.tets[32 * t];
    for (const auto& c : corners)
      for (int64_t id : c)
        *o++ = id;
    for (int r = 0; r < 4; ++r)
    {
      *o++ = mid[kAxis[axis][0]];
      *o++ = mid[kAxis[axis][1]];
      *o++ = mid[kRing[axis][r]];
      *o++ = mid[kRing[axis][(r + 1) & 3]];
    }
  }
  return out;
}

} // namespace

HostMesh refine8(const HostMesh& in)
{
  try
  {
    return refine(in);
  }
  catch (const std::bad_alloc&)
  {
    throw HostMemoryError(refineOutOfMemory(in.numTets()) + " (about " +
      std::to_string(std::llround(refinedBytes(in.numTets()) / 1e6)) + " MB): refine fewer times");
  }
}

HostMesh splitCells(const HostMesh& m, const std::vector<float>& cells)
{
  HostMesh s;
  s.points.resize(12 * m.numTets());
  s.scalars.resize(4 * m.numTets());
  s.tets.resize(4 * m.numTets());
  for (std::size_t v = 0; v < s.tets.size(); ++v)
  {
    const std::size_t from = std::size_t(m.tets[v]);
    std::copy_n(m.points.begin() + std::ptrdiff_t(3 * from), 3, s.points.begin() + std::ptrdiff_t(3 * v));
    s.scalars[v] = cells[v / 4];
    s.tets[v] = int64_t(v);
  }
  return s;
}

} // namespace vfray
