// Input conversion of vtkVFRayMapper: a vtkUnstructuredGridBase and its chosen scalars
// to the kernel library's HostMesh (tetrahedra, float points, one float scalar per
// point or per tet), and the scalars alone for a grid already converted. Not part of
// the public API.
#pragma once

#include "vfray/layout.h"

#include <vtkType.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

class vtkDataArray;
class vtkMatrix4x4;
class vtkUnstructuredGridBase;

namespace vtkvfray
{

/// The `component` that asks for the magnitude of each tuple (the Euclidean norm of all
/// its components, as vtkScalarsToColors::MAGNITUDE maps vectors) instead of one
/// component.
constexpr int kMagnitude = -1;

/// Converts the grid. `scalars` is the array chosen by the mapper's scalar mode: point
/// data (one tuple per point) or, when `cellScalars`, cell data (one tuple per cell);
/// `component` is the component rendered, or kMagnitude for the tuples' magnitude. Hexahedra, voxels, wedges,
/// pyramids and quadratic tetrahedra are split into conforming tetrahedra by vtkDataSetTriangleFilter; `split` tells
/// whether any was (the library's tet numbers then refer to the tetrahedralization). `progress` receives values in [0,
/// 1]. With `toWorld`, the points are moved by it (for volume matrices that are not a similarity, which the camera
/// cannot absorb). Throws vfray::Error naming the problem (and the first offending cell or point) for an empty grid, an
/// unsupported 3D cell type (other non-linear cells), a polyhedron with a bad face stream, out-of-range point ids,
/// non-finite coordinates or scalars, or scalars of the wrong length. Tets that repeat a point id (collapsed cells:
/// merged coincident points, degenerate hexahedra) have no volume and would make their two faces look shared by more
/// than two cells; they are left out, and `collapsed` receives how many. Cell scalars are one value per kept tet
/// (HostMesh::cellScalars), that of its input cell; `tetCells` receives each kept tet's input cell, which
/// convertScalars needs. Cells that are not 3D (vertices, lines, faces) are no part of a volume: they are left out,
/// `leftOut` receives how many and `leftOutTypes` their type names; a grid of such cells only is an error. Quadratic
/// tetrahedra, wedges, pyramids and hexahedra and triquadratic hexahedra are split by the filter's ordered triangulator
/// on their own points, polyhedra by vtkPolyhedron::Triangulate on theirs (no point is added, so point scalars stay as
/// they are). A grid with Bezier cells (tetrahedra, wedges, hexahedra of a uniform order) is tessellated as a whole by
/// vtkTessellatorFilter, which evaluates them: the mesh's points and `tetCells` are then the tessellation's. With
/// `origin`, the points are measured from the origin it receives (vfray::MeshArrays::origin): the bounds' centre for a
/// mesh far from the world's origin, whose coordinates would lose their precision in float, else 0.
vfray::HostMesh convertInput(vtkUnstructuredGridBase* grid, vtkDataArray* scalars, bool cellScalars, int component,
  const std::function<void(double)>& progress, vtkMatrix4x4* toWorld = nullptr, bool* split = nullptr,
  std::size_t* collapsed = nullptr, std::vector<vtkIdType>* tetCells = nullptr, std::size_t* leftOut = nullptr,
  std::string* leftOutTypes = nullptr, glm::dvec3* origin = nullptr);

/// Host memory that converting `cells` cells and `points` points takes, the cells split
/// into tets where `split` (tetrahedralized by VTK's filter): what convertInput checks
/// before it starts.
double conversionBytes(double cells, double points, bool split);

/// What convertInput's Error says where the conversion would not fit in host memory
/// (checked before it starts), with kOutOfMemoryAdvice: for a std::bad_alloc on the way.
std::string outOfMemoryConverting(vtkUnstructuredGridBase* grid);
constexpr const char* kOutOfMemoryAdvice = "free memory, or draw a smaller or decimated mesh";

/// The scalars of a grid convertInput converted (its geometry unchanged), for
/// vfray::updateScalars: one value per point, or with `cellScalars` one per kept tet,
/// `tetCells` as convertInput gave them (of a grid with Bezier cells, the scalars of its
/// tessellation again). Throws vfray::Error as convertInput does for missing scalars, a
/// bad component, a wrong length or non-finite values.
std::vector<float> convertScalars(vtkUnstructuredGridBase* grid, vtkDataArray* scalars, bool cellScalars, int component,
  const std::vector<vtkIdType>& tetCells);

} // namespace vtkvfray
