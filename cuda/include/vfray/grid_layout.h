// A structured grid's layout made straight from the grid: its topology is known from
// the cell indices, so no tetList or conTet is made nor any face matched, and the host
// holds what a backend holds (16 B a point and 12 or 16 a tet, plus the boundary faces).
// This is how meshes of billions of tets are made where buildLayout's 64 B a tet more of
// host memory would not fit; structuredTets(HexSplit::Six) and buildLayout give the same
// arrays.
#pragma once

#include "vfray/generate.h"
#include "vfray/layout.h"

#include <cstdint>

namespace vfray
{

/// Cells of a grid along each axis; each hexahedron is split into 6 tets around its main
/// diagonal (HexSplit::Six), tet 6 * cell + k, cell i + nx * (j + ny * k).
struct GridCells
{
  int nx = 1;
  int ny = 1;
  int nz = 1;

  /// Exact for the grids checkGridCells passes.
  uint64_t numPoints() const { return (uint64_t(nx) + 1) * (uint64_t(ny) + 1) * (uint64_t(nz) + 1); }
  uint64_t numTets() const { return 6 * uint64_t(nx) * uint64_t(ny) * uint64_t(nz); }
};

/// Throws vfray::Error where the grid cannot be made: fewer than one cell along an axis,
/// more than kMaxTets tets (layout.h), more points than 32-bit vertex ids address, or a
/// layer of more tets than a record's 24-bit differences reach (nx * ny too large).
void checkGridCells(const GridCells& g);

/// Vertex ids of tet t (ascending, as structuredTets lists them).
glm::ivec4 gridTetIds(const GridCells& g, uint64_t t);
/// Are the grid's records narrow (RecordWidth)? Where a layer of cells holds few enough
/// tets for every neighbour to be within 16 bits, as buildLayout would choose them.
bool gridRecordsNarrow(const GridCells& g);
/// Tet t's record in the compact topology (CompactView::record), of gridRecordsNarrow's
/// width, without kZeroVolumeBit.
glm::uvec4 gridTetRecord(const GridCells& g, uint64_t t);

/// The layout of the grid over the unit cube mapped through `map`, with `field` at its
/// points: vertList, the compact topology and the stats, as buildLayout gives them for
/// structuredTets(g.nx, g.ny, g.nz, HexSplit::Six, map, field), the boundary faces
/// listed in tet order; tetList, conTet and extFaces stay empty. Throws vfray::Error for
/// a grid checkGridCells refuses, a NaN or infinite point or scalar, a zero-volume tet,
/// or a map that folds the grid (a tet inverted against its neighbours: build such a
/// mesh with buildLayout, which cuts folded faces); HostMemoryError before anything is
/// allocated where the layout would not fit.
Layout gridLayout(const GridCells& g, const GridMap& map, const ScalarField& field);

} // namespace vfray
