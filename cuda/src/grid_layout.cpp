// A structured grid's layout from its cell indices: the points mapped and sampled, each
// tet's record from a table of the 6-tet split's neighbours, the boundary faces wound
// outward. Each tet is judged by the same orientation test as buildLayout's.
#include "vfray/grid_layout.h"
#include "layout_steps.h"
#include "parallel_errors.h"
#include "tet_orientation.h"
#include "vfray/error.h"
#include "vfray/host_memory.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace vfray
{
namespace
{
/// The 6 tets of a cell around its diagonal from corner 0 to corner 7 (structuredTets'
/// kSix); corner c lies at offsets (c & 1, c >> 1 & 1, c >> 2 & 1). Each row ascends, and
/// point ids grow with the corner number, so local vertex i has rank i in every tet.
constexpr int kSix[6][4] = { { 0, 1, 3, 7 }, { 0, 1, 5, 7 }, { 0, 2, 3, 7 }, { 0, 2, 6, 7 }, { 0, 4, 5, 7 },
  { 0, 4, 6, 7 } };

glm::ivec3 cornerOffset(int c)
{
  return { c & 1, c >> 1 & 1, c >> 2 & 1 };
}

/// Across the face opposite local vertex i of tet k: the cell offset of the neighbour and
/// its tet in that cell.
struct Across
{
  glm::ivec3 cell{ 0 };
  int tet = 0;
};

/// The neighbours of the split, found by matching faces' corners among the cell's own
/// tets and those of its six face neighbours (every face of the split lies inside its
/// cell or on one of the cell's faces), and the sign of each tet's volume in the unit
/// cube.
struct SplitTable
{
  Across across[6][4];
  int sign[6];

  SplitTable()
  {
    const glm::ivec3 cells[7] = { { 0, 0, 0 }, { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
      { 0, 0, -1 } };
    for (int k = 0; k < 6; ++k)
    {
      const glm::dvec3 a(cornerOffset(kSix[k][0])), b(cornerOffset(kSix[k][1])), c(cornerOffset(kSix[k][2])),
        d(cornerOffset(kSix[k][3]));
      sign[k] = glm::dot(b - a, glm::cross(c - a, d - a)) > 0.0 ? 1 : -1;
      for (int i = 0; i < 4; ++i)
      {
        int found = 0;
        for (const glm::ivec3& o : cells)
          for (int q = 0; q < 6; ++q)
          {
            if (q == k && o == glm::ivec3(0))
              continue;
            int shared = 0;
            for (int v = 0; v < 4; ++v)
              for (int w = 0; w < 4; ++w)
                shared += v != i && cornerOffset(kSix[k][v]) == o + cornerOffset(kSix[q][w]) ? 1 : 0;
            if (shared == 3)
            {
              across[k][i] = { o, q };
              ++found;
            }
          }
        if (found != 1)
          throw Error("gridLayout: the 6-tet split's face table is inconsistent"); // a bug, not an input
      }
    }
  }
};

const SplitTable& splitTable()
{
  static const SplitTable table;
  return table;
}

struct CellOf
{
  int64_t i, j, k;
  int tet;
};

CellOf cellOf(const GridCells& g, uint64_t t)
{
  const uint64_t cell = t / 6;
  const uint64_t layer = uint64_t(g.nx) * uint64_t(g.ny);
  return { int64_t(cell % uint64_t(g.nx)), int64_t(cell % layer / uint64_t(g.nx)), int64_t(cell / layer), int(t % 6) };
}

int pointId(const GridCells& g, int64_t i, int64_t j, int64_t k)
{
  return int(i + int64_t(g.nx + 1) * (j + int64_t(g.ny + 1) * k));
}
} // namespace

void checkGridCells(const GridCells& g)
{
  if (g.nx < 1 || g.ny < 1 || g.nz < 1)
    throw Error("grid: every dimension needs at least one cell, not " + std::to_string(g.nx) + " x " +
      std::to_string(g.ny) + " x " + std::to_string(g.nz));
  // In double first: 64-bit products of three dimensions could wrap.
  if (6.0 * double(g.nx) * double(g.ny) * double(g.nz) > double(kMaxTets) || g.numTets() > kMaxTets)
  {
    std::ostringstream msg;
    msg << "grid: " << std::fixed << std::setprecision(0) << 6.0 * double(g.nx) * double(g.ny) * double(g.nz)
        << " tets exceed the layout's limit of " << kMaxTets << " (2^32 - 1: tet indices are 32-bit); take fewer cells";
    throw Error(msg.str());
  }
  if (g.numPoints() > kMaxPoints)
    throw Error("grid: " + std::to_string(g.numPoints()) + " points exceed the layout's limit of " +
      std::to_string(kMaxPoints) + " (2^31 - 1: vertex ids are 31-bit); take fewer cells");
  const int64_t layer = 6 * int64_t(g.nx) * int64_t(g.ny) + 5;
  if (layer > kMaxDelta)
    throw Error("grid: a layer of " + std::to_string(g.nx) + " x " + std::to_string(g.ny) + " cells puts neighbours " +
      std::to_string(layer) + " tets apart, beyond the records' " + std::to_string(kMaxDelta) +
      "; take fewer cells along x or y and more along z");
}

namespace
{
glm::ivec4 idsOf(const GridCells& g, const CellOf& c)
{
  int ids[4];
  for (int v = 0; v < 4; ++v)
  {
    const glm::ivec3 o = cornerOffset(kSix[c.tet][v]);
    ids[v] = pointId(g, c.i + o.x, c.j + o.y, c.k + o.z);
  }
  return { ids[0], ids[1], ids[2], ids[3] };
}
} // namespace

glm::ivec4 gridTetIds(const GridCells& g, uint64_t t)
{
  return idsOf(g, cellOf(g, t));
}

bool gridRecordsNarrow(const GridCells& g)
{
  // The farthest neighbour is a layer away: 6 nx ny tets, give or take the 5 of a cell.
  return 6 * int64_t(g.nx) * int64_t(g.ny) + 5 <= kMaxNarrowDelta;
}

namespace
{
/// The record of the tet of cell c with vertex ids `ids` (gridTetIds'), of width `narrow`.
glm::uvec4 recordOf(const GridCells& g, const CellOf& c, const glm::ivec4& ids, bool narrow)
{
  const SplitTable& table = splitTable();
  glm::uvec4 record(uint32_t(ids.x ^ ids.y ^ ids.z ^ ids.w), 0u, 0u, 0u);
  for (int i = 0; i < 4; ++i)
  {
    const Across& a = table.across[c.tet][i];
    const int64_t ni = c.i + a.cell.x, nj = c.j + a.cell.y, nk = c.k + a.cell.z;
    int32_t field = kDeltaBoundary;
    if (ni >= 0 && ni < g.nx && nj >= 0 && nj < g.ny && nk >= 0 && nk < g.nz)
      field = int32_t(6 * (a.cell.x + int64_t(g.nx) * (a.cell.y + int64_t(g.ny) * a.cell.z)) + a.tet - c.tet);
    setDeltaField(record, i, field, narrow); // local vertex i has rank i (kSix)
  }
  return record;
}
} // namespace

glm::uvec4 gridTetRecord(const GridCells& g, uint64_t t)
{
  const CellOf c = cellOf(g, t);
  return recordOf(g, c, idsOf(g, c), gridRecordsNarrow(g));
}

Layout gridLayout(const GridCells& g, const GridMap& map, const ScalarField& field)
{
  checkGridCells(g);
  const std::size_t np = std::size_t(g.numPoints()), nt = std::size_t(g.numTets());
  const std::size_t nb =
    4 * (std::size_t(g.nx) * g.ny + std::size_t(g.ny) * g.nz + std::size_t(g.nz) * g.nx); // 2 per cell face
  const double bytes =
    16.0 * double(np) + (gridRecordsNarrow(g) ? 12.0 : 16.0) * double(nt) + double(sizeof(BoundaryFace)) * double(nb);
  const std::string what = "grid: out of host memory for the layout of " + std::to_string(nt) + " tets";
  checkHostMemory(bytes, what, "take fewer cells");
  try
  {
    Layout L;
    L.stats.numPoints = np;
    L.stats.numTets = nt;
    L.vertList.resize(np);
    ParallelErrors errors; // the map and the field are the caller's, and may throw
    const int px = g.nx + 1, py = g.ny + 1;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t id = 0; id < std::ptrdiff_t(np); ++id)
      errors.run([&] {
        const std::size_t u = std::size_t(id);
        const double i = double(u % std::size_t(px)), j = double(u / std::size_t(px) % std::size_t(py)),
                     k = double(u / (std::size_t(px) * std::size_t(py)));
        // As structuredTets: the point rounded to float, the field at the exact point.
        const glm::dvec3 p = map({ i / g.nx, j / g.ny, k / g.nz });
        L.vertList[u] = { float(p.x), float(p.y), float(p.z), float(field(p)) };
      });
    errors.rethrow();

    std::size_t bad = np;
#pragma omp parallel for reduction(min : bad) schedule(static)
    for (std::ptrdiff_t id = 0; id < std::ptrdiff_t(np); ++id)
    {
      const glm::vec4 v = L.vertList[std::size_t(id)];
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.w))
        bad = std::min(bad, std::size_t(id));
    }
    if (bad < np)
      throw Error("grid: point " + std::to_string(bad) + " has a NaN or infinite coordinate or scalar");
    // As buildLayout: the frame from the points' bounds, the points brought into it, then
    // the bounds and scalar range of the layout.
    glm::dvec3 lo, hi;
    boundsOf(&L.vertList[0].x, np, 4, lo, hi);
    L.frame = layoutFrame(lo, hi, glm::dvec3(0.0));
    const float toLocal = 1.0f / L.frame.scale; // a power of two: exact
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t id = 0; id < std::ptrdiff_t(np); ++id)
    {
      glm::vec4& v = L.vertList[std::size_t(id)];
      v = { v.x * toLocal, v.y * toLocal, v.z * toLocal, v.w };
    }
    setBoundsAndScalarRange(L);

    // Records, and each tet's orientation: all of one sign relative to the split's (the
    // map's), else the map folds the grid.
    const SplitTable& table = splitTable();
    CompactTopology& C = L.compact;
    const bool narrow = gridRecordsNarrow(g);
    C.resize(nt, narrow);
    std::vector<std::vector<BoundaryFace>> boundary(static_cast<std::size_t>(omp_get_max_threads()));
    const double det0 = [&] {
      double longest2 = 0.0;
      return orientation(L.vertList.data(), gridTetIds(g, 0), longest2);
    }();
    const int mapSign = det0 * table.sign[0] > 0.0 ? 1 : -1;
    std::size_t flipped = 0, zero = nt, folded = nt;
#pragma omp parallel reduction(+ : flipped) reduction(min : zero, folded)
    {
      // Static chunks in thread order, so that the boundary lists join in tet order.
      const std::size_t threads = std::size_t(omp_get_num_threads()), me = std::size_t(omp_get_thread_num());
      const std::size_t begin = nt / threads * me + std::min(me, nt % threads);
      const std::size_t end = begin + nt / threads + (me < nt % threads ? 1 : 0);
      std::vector<BoundaryFace>& mine = boundary[me];
      errors.run([&] { mine.reserve(nb / threads + 8); });
      for (std::size_t t = begin; t < end; ++t)
      {
        const CellOf c = cellOf(g, t);
        glm::ivec4 tv = idsOf(g, c);
        double longest2 = 0.0;
        const double det = orientation(L.vertList.data(), tv, longest2);
        if (hasZeroVolume(det, longest2))
          zero = std::min(zero, t);
        else if ((det > 0.0 ? 1 : -1) != table.sign[c.tet] * mapSign)
          folded = std::min(folded, t);
        const glm::uvec4 record = recordOf(g, c, tv, narrow);
        C.setRecord(t, record);
        const bool swap = det < 0.0; // as buildLayout: z and w swapped
        if (swap)
        {
          std::swap(tv.z, tv.w);
          ++flipped;
        }
        for (int i = 0; i < 4; ++i)
        {
          if (deltaField(record, i, narrow) != kDeltaBoundary)
            continue;
          // Local vertex i of the split's order stands at q of the oriented tet; the face
          // opposite q is face (q + 1) & 3.
          const int q = swap && i >= 2 ? 5 - i : i;
          const int f = (q + 1) & 3;
          const glm::ivec3 v = boundaryFaceIds(tv, f);
          const BoundaryFace b{ { v.x, v.y, v.z }, uint32_t(t) };
          errors.run([&] { mine.push_back(b); });
        }
      }
    }
    errors.rethrow();
    if (zero < nt)
      throw Error("grid: tet " + std::to_string(zero) +
        " has zero volume (the map flattens a cell); build the mesh with structuredTets and buildLayout");
    if (folded < nt)
      throw Error("grid: tet " + std::to_string(folded) +
        " is inverted against its neighbours (the map folds the grid); build the mesh with structuredTets and "
        "buildLayout, which cuts folded faces");
    C.boundary.reserve(nb);
    for (const std::vector<BoundaryFace>& list : boundary)
      C.boundary.insert(C.boundary.end(), list.begin(), list.end());
    L.stats.numReoriented = flipped;
    L.stats.numBoundaryFaces = C.boundary.size();
    L.stats.numFaces = (4 * nt + C.boundary.size()) / 2;
    return L;
  }
  catch (const std::bad_alloc&)
  {
    std::ostringstream msg;
    msg << what << " (about " << std::llround(bytes / 1e6) << " MB): take fewer cells";
    throw HostMemoryError(msg.str());
  }
}

} // namespace vfray
