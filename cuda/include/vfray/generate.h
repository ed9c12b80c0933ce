// Generated meshes: tetrahedralized structured grids with analytic fields, and
// refinement of any mesh by splitting every tet into 8.
#pragma once

#include "vfray/layout.h"

#include <functional>

namespace vfray
{

enum class HexSplit
{
  Six,  ///< 6 tets around the main diagonal (Kuhn); conforming with one orientation
  Five, ///< 5 tets, alternating parity per cell so shared faces match
};

/// Maps a point of the unit cube [0,1]^3 to world space.
using GridMap = std::function<glm::dvec3(const glm::dvec3&)>;
/// Scalar field at a world point.
using ScalarField = std::function<double(const glm::dvec3&)>;

/// An nx * ny * nz cell structured grid over the unit cube, mapped through `map`,
/// each hexahedron split into tets, with `field` sampled at the points.
HostMesh structuredTets(int nx, int ny, int nz, HexSplit split, const GridMap& map, const ScalarField& field);

/// Identity map (the unit cube).
glm::dvec3 unitCube(const glm::dvec3& p);
/// A C-shaped thick shell: radius 0.5..1, angle 0..270 degrees, height -0.5..0.5.
/// Non-convex: rays leave and re-enter it.
glm::dvec3 cShell(const glm::dvec3& p);

/// The unit cube folded in its middle: interior points move along x by
/// 0.3 sin(2 pi x) sin^2(pi y) sin^2(pi z), which reverses x in a band around x = 0.5
/// near the centre, so cells there overlap their neighbours and some tets are inverted
/// (a tangled mesh, as a crash simulation's folded region). The boundary stays put.
glm::dvec3 foldedCube(const glm::dvec3& p);

/// The embedded default scene's field.
double defaultSceneField(const glm::dvec3& p);
/// The embedded default scene's mesh: an n x 4n x n grid over the C shell with
/// defaultSceneField.
HostMesh defaultSceneMesh(int n);

/// Splits every tet into 8 (edge midpoints; the inner octahedron along its shortest
/// diagonal). Midpoint scalars are the average, so the piecewise-linear field is
/// unchanged. Faces stay conforming.
HostMesh refine8(const HostMesh& mesh);

/// The mesh's cells on vertices of their own, each vertex carrying its cell's value of
/// `cells` (one per tet) as a point scalar: no face is shared, and any point-scalar
/// renderer draws the cells at exactly their values (what cell scalars are tested and
/// timed against).
HostMesh splitCells(const HostMesh& mesh, const std::vector<float>& cells);

} // namespace vfray
