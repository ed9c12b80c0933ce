#include "mapper_input.h"

#include "vfray/error.h"
#include "vfray/host_memory.h"
#include "vtk_compat.h"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkTessellatorFilter.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace vtkvfray
{
namespace
{

std::string cellTypeName(int type)
{
  const char* name = vtkVFRayCellTypes::GetClassNameFromTypeId(type);
  return std::string(name ? name : "unknown") + " (type " + std::to_string(type) + ")";
}

bool isBezier(int type)
{
  return type == VTK_BEZIER_TETRAHEDRON || type == VTK_BEZIER_HEXAHEDRON || type == VTK_BEZIER_WEDGE;
}

/// Whether a Lagrange or Bezier cell of `type` with `n` points has a uniform order p >= 1.
bool uniformOrder(int type, vtkIdType n)
{
  const bool tet = type == VTK_LAGRANGE_TETRAHEDRON || type == VTK_BEZIER_TETRAHEDRON;
  const bool wedge = type == VTK_LAGRANGE_WEDGE || type == VTK_BEZIER_WEDGE;
  for (vtkIdType p = 1; p <= 64; ++p)
  {
    const vtkIdType count = tet ? (p + 1) * (p + 2) * (p + 3) / 6
      : wedge                   ? (p + 1) * (p + 1) * (p + 2) / 2
                                : (p + 1) * (p + 1) * (p + 1);
    if (count == n)
      return true;
  }
  return false;
}

/// Checks every cell: a supported 3D type with the right number of points, all point ids
/// in range. Cells that are not 3D (vertices, lines, faces) are not checked: they are left
/// out, and `flat` receives how many and `flatTypes` the names of their types; `bezier`
/// whether any cell is a Bezier cell. Returns whether any cell needs splitting into tets.
bool checkCells(vtkUnstructuredGridBase* grid, std::size_t& flat, std::string& flatTypes, bool& bezier)
{
  bezier = false;
  const vtkIdType numPoints = grid->GetNumberOfPoints();
  const vtkIdType numCells = grid->GetNumberOfCells();
  vtkNew<vtkIdList> scratch;
  bool split = false;
  flat = 0;
  flatTypes.clear();
  std::vector<bool> seen(VTK_NUMBER_OF_CELL_TYPES, false);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const int type = grid->GetCellType(c);
    int expected = 0;
    switch (type)
    {
      case VTK_TETRA:
        expected = 4;
        break;
      case VTK_HEXAHEDRON:
      case VTK_VOXEL:
        expected = 8;
        break;
      case VTK_WEDGE:
        expected = 6;
        break;
      case VTK_PYRAMID:
        expected = 5;
        break;
      // Split by vtkDataSetTriangleFilter's ordered triangulator on the cell's own points
      // (ties broken by point id, so two cells sharing a face split it alike).
      case VTK_QUADRATIC_TETRA:
        expected = 10;
        break;
      case VTK_QUADRATIC_HEXAHEDRON:
        expected = 20;
        break;
      case VTK_TRIQUADRATIC_HEXAHEDRON:
        expected = 27;
        break;
      case VTK_QUADRATIC_WEDGE:
        expected = 15;
        break;
      case VTK_QUADRATIC_PYRAMID:
        expected = 13;
        break;
      case VTK_LAGRANGE_TETRAHEDRON:
      case VTK_LAGRANGE_WEDGE:
      case VTK_LAGRANGE_HEXAHEDRON:
        expected = -2; // of a uniform order: checked below
        break;
      // Tessellated by vtkTessellatorFilter, which evaluates them: their control points
      // are off the cell, so a split on them would draw the control net.
      case VTK_BEZIER_TETRAHEDRON:
      case VTK_BEZIER_WEDGE:
      case VTK_BEZIER_HEXAHEDRON:
        expected = -2;
        bezier = true;
        break;
      case VTK_POLYHEDRON:
      {
        // Split by vtkDataSetTriangleFilter (vtkPolyhedron::Triangulate); its faces must
        // refer to points of the grid.
        auto* ug = vtkUnstructuredGrid::SafeDownCast(grid);
        if (!ug)
          throw vfray::Error("cell " + std::to_string(c) +
            " is a polyhedron (VTK_POLYHEDRON) in a grid that is not a vtkUnstructuredGrid: split it into "
            "tetrahedra first (for example with vtkDataSetTriangleFilter)");
        ug->GetFaceStream(c, scratch);
        const vtkIdType numFaces = scratch->GetNumberOfIds() ? scratch->GetId(0) : 0;
        if (numFaces < 4)
          throw vfray::Error("cell " + std::to_string(c) + " is a polyhedron with " + std::to_string(numFaces) +
            " faces (a closed polyhedron has at least four)");
        for (vtkIdType k = 0, at = 1; k < numFaces; ++k)
        {
          const vtkIdType m = at < scratch->GetNumberOfIds() ? scratch->GetId(at) : 0;
          if (m < 3 || at + m >= scratch->GetNumberOfIds())
            throw vfray::Error("cell " + std::to_string(c) + " is a polyhedron with a bad face stream");
          for (vtkIdType j = 1; j <= m; ++j)
            if (scratch->GetId(at + j) < 0 || scratch->GetId(at + j) >= numPoints)
              throw vfray::Error("cell " + std::to_string(c) + " (a polyhedron) has a face with point id " +
                std::to_string(scratch->GetId(at + j)) + ", outside [0, " + std::to_string(numPoints) + ")");
          at += m + 1;
        }
        expected = -1; // any number of points
        break;
      }
      default:
        if (type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES && vtkVFRayCellTypes::GetDimension((unsigned char)type) < 3)
        {
          ++flat;
          if (!seen[std::size_t(type)])
          {
            seen[std::size_t(type)] = true;
            const char* name = vtkVFRayCellTypes::GetClassNameFromTypeId(type);
            flatTypes += std::string(flatTypes.empty() ? "" : ", ") + (name ? name : "unknown");
          }
          continue;
        }
        throw vfray::Error("cell " + std::to_string(c) + " has the unsupported type " + cellTypeName(type) +
          "; supported: tetrahedra, hexahedra, voxels, wedges, pyramids, polyhedra, quadratic tetrahedra, "
          "wedges and pyramids, quadratic and triquadratic hexahedra, Lagrange and Bezier tetrahedra, wedges and "
          "hexahedra (split "
          "the others into "
          "tetrahedra first, for example with vtkDataSetTriangleFilter)");
    }
    split = split || type != VTK_TETRA;
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, n, ids, scratch);
    if (expected == -2 && grid->GetCellData()->GetHigherOrderDegrees())
      throw vfray::Error("cell " + std::to_string(c) + " (" + cellTypeName(type) +
        ") is of the orders the cell array HigherOrderDegrees gives; orders by direction are not supported: " +
        (isBezier(type) ? "tessellate the grid first (vtkTessellatorFilter)"
                        : "split the cells into tetrahedra first (for example with vtkDataSetTriangleFilter)"));
    if (expected == -2 && !uniformOrder(type, n))
      throw vfray::Error("cell " + std::to_string(c) + " (" + cellTypeName(type) + ") has " + std::to_string(n) +
        " points, not the number of a uniform order (of order p, a tetrahedron has (p+1)(p+2)(p+3)/6, a wedge "
        "(p+1)^2(p+2)/2, a hexahedron (p+1)^3)");
    if (expected >= 0 && n != expected)
      throw vfray::Error("cell " + std::to_string(c) + " (" + cellTypeName(type) + ") has " + std::to_string(n) +
        " points, not " + std::to_string(expected));
    for (vtkIdType k = 0; k < n; ++k)
      if (ids[k] < 0 || ids[k] >= numPoints)
        throw vfray::Error("cell " + std::to_string(c) + " refers to point id " + std::to_string(ids[k]) +
          ", outside [0, " + std::to_string(numPoints) + ")");
  }
  if (flat == std::size_t(numCells))
    throw vfray::Error("the input has no 3D cell (its " + std::to_string(flat) + " cells are " + flatTypes +
      "): it is empty as a volume");
  return split;
}

/// Forwards a filter's progress into part of the caller's range.
struct ProgressForward
{
  const std::function<void(double)>* target;
  double lo, hi;
  static void call(vtkObject*, unsigned long, void* client, void* callData)
  {
    auto* self = static_cast<ProgressForward*>(client);
    const double p = callData ? *static_cast<double*>(callData) : 0.0;
    if (*self->target)
      (*self->target)(self->lo + (self->hi - self->lo) * p);
  }
};

/// The scalars' presence, component and length for this grid.
void checkScalars(vtkUnstructuredGridBase* grid, vtkDataArray* scalars, bool cellScalars, int component)
{
  if (!scalars)
    throw vfray::Error("no scalars to render");
  if (component != kMagnitude && (component < 0 || component >= scalars->GetNumberOfComponents()))
    throw vfray::Error("component " + std::to_string(component) + " requested of scalars with " +
      std::to_string(scalars->GetNumberOfComponents()) + " components");
  const vtkIdType expectedTuples = cellScalars ? grid->GetNumberOfCells() : grid->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() != expectedTuples)
    throw vfray::Error(std::string(cellScalars ? "cell" : "point") + " scalars '" +
      (scalars->GetName() ? scalars->GetName() : "") + "' have " + std::to_string(scalars->GetNumberOfTuples()) +
      " tuples for " + std::to_string(expectedTuples) + (cellScalars ? " cells" : " points"));
}

/// One float per point, or per kept tet from its input cell: the component, or with
/// kMagnitude the tuple's magnitude (computed in double, then rounded); non-finite
/// values named by input point or cell (the library would name its own vertex or tet).
std::vector<float> scalarValues(
  vtkDataArray* scalars, bool cellScalars, int component, vtkIdType numPoints, const std::vector<vtkIdType>& tetCells)
{
  const vtkIdType numValues = scalars->GetNumberOfTuples();
  const int numComponents = scalars->GetNumberOfComponents();
  // The value of each tuple, once.
  std::vector<float> values(static_cast<std::size_t>(numValues));
  for (vtkIdType i = 0; i < numValues; ++i)
  {
    double value = 0.0;
    if (component == kMagnitude)
    {
      for (int k = 0; k < numComponents; ++k)
      {
        const double c = scalars->GetComponent(i, k);
        value += c * c;
      }
      value = std::sqrt(value);
    }
    else
      value = scalars->GetComponent(i, component);
    values[std::size_t(i)] = float(value);
    if (!std::isfinite(values[std::size_t(i)]))
      throw vfray::Error(std::string("the scalar '") + (scalars->GetName() ? scalars->GetName() : "") + "' of " +
        (cellScalars ? "cell " : "point ") + std::to_string(i) + " is NaN or infinite");
  }
  if (!cellScalars)
  {
    values.resize(std::size_t(numPoints));
    return values;
  }
  std::vector<float> v(tetCells.size());
  for (std::size_t t = 0; t < tetCells.size(); ++t)
    v[t] = values[std::size_t(tetCells[t])];
  return v;
}

/// The grid tessellated into linear cells by vtkTessellatorFilter, which evaluates its
/// Bezier cells (points are added, shared between the cells), with `scalars` carried as
/// the point or cell array "vtkVFRayScalars". The chord error is relative to the grid's
/// size, so the tessellation does not depend on its units.
vtkSmartPointer<vtkUnstructuredGrid> tessellate(
  vtkUnstructuredGridBase* grid, vtkDataArray* scalars, bool cellScalars, const std::function<void(double)>& progress)
{
  vtkNew<vtkUnstructuredGrid> bare;
  bare->SetPoints(grid->GetPoints());
  bare->Allocate(grid->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    if (grid->GetCellType(c) == VTK_POLYHEDRON)
      vtkUnstructuredGrid::SafeDownCast(grid)->GetFaceStream(c, ids); // checked by checkCells
    else
      grid->GetCellPoints(c, ids);
    bare->InsertNextCell(grid->GetCellType(c), ids);
  }
  vtkSmartPointer<vtkDataArray> copy = vtk::TakeSmartPointer(scalars->NewInstance());
  copy->ShallowCopy(scalars);
  copy->SetName("vtkVFRayScalars");
  (cellScalars ? static_cast<vtkDataSetAttributes*>(bare->GetCellData()) : bare->GetPointData())->AddArray(copy);
  // What the Bezier cells read of their grid besides the points.
  if (vtkDataArray* w = grid->GetPointData()->GetRationalWeights())
    bare->GetPointData()->SetRationalWeights(w);

  vtkNew<vtkTessellatorFilter> filter;
  filter->SetInputData(bare);
  filter->SetOutputDimension(3);
  filter->MergePointsOn();
  filter->SetMaximumNumberOfSubdivisions(3);
  double b[6];
  grid->GetBounds(b);
  filter->SetChordError(
    1e-3 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4])));
  ProgressForward forward{ &progress, 0.05, 0.5 };
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetCallback(&ProgressForward::call);
  onProgress->SetClientData(&forward);
  filter->AddObserver(vtkCommand::ProgressEvent, onProgress);
  filter->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = filter->GetOutput();
  return out;
}

} // namespace

double conversionBytes(double cells, double points, bool split)
{
  // The tets, up to 6 a cell where cells are split, 4 ids and the input cell each (40
  // bytes) here and ids, offset and type (41 bytes) in the filter's output; the points.
  return (split ? 6.0 * cells * (40.0 + 41.0) : 40.0 * cells) + 16.0 * points;
}

std::string outOfMemoryConverting(vtkUnstructuredGridBase* grid)
{
  return "out of host memory converting the input's " + std::to_string(grid->GetNumberOfCells()) + " cells and " +
    std::to_string(grid->GetNumberOfPoints()) + " points into tets";
}

vfray::HostMesh convertInput(vtkUnstructuredGridBase* grid, vtkDataArray* scalars, bool cellScalars, int component,
  const std::function<void(double)>& progress, vtkMatrix4x4* toWorld, bool* splitOut, std::size_t* collapsed,
  std::vector<vtkIdType>* tetCellsOut, std::size_t* leftOut, std::string* leftOutTypes, glm::dvec3* origin)
{
  if (collapsed)
    *collapsed = 0;
  if (leftOut)
    *leftOut = 0;
  auto report = [&](double p) {
    if (progress)
      progress(p);
  };
  if (!grid || grid->GetNumberOfCells() == 0)
    throw vfray::Error("the input has no cells");
  if (grid->GetNumberOfPoints() == 0)
    throw vfray::Error("the input has no points");
  checkScalars(grid, scalars, cellScalars, component);
  report(0.0);

  // Ids are checked before anything reads points through them (the triangle filter
  // does not check).
  std::size_t flat = 0;
  std::string flatTypes;
  bool bezier = false;
  const bool split = checkCells(grid, flat, flatTypes, bezier);
  if (bezier)
  {
    // Converted as the tessellation (its cells all linear), whose tets then refer to
    // its points and cells, not the input's.
    vtkSmartPointer<vtkUnstructuredGrid> t = tessellate(grid, scalars, cellScalars, progress);
    vtkDataArray* carried = (cellScalars ? static_cast<vtkDataSetAttributes*>(t->GetCellData()) : t->GetPointData())
                              ->GetArray("vtkVFRayScalars");
    if (!carried)
      throw vfray::Error("the scalars were lost in the tessellation of the Bezier cells");
    vfray::HostMesh mesh = convertInput(
      t, carried, cellScalars, component, [&](double p) { report(0.5 + 0.5 * p); }, toWorld, splitOut, collapsed,
      tetCellsOut, leftOut, leftOutTypes, origin);
    if (splitOut)
      *splitOut = true;
    return mesh;
  }
  if (leftOut)
    *leftOut = flat;
  if (leftOutTypes)
    *leftOutTypes = flatTypes;
  if (splitOut)
    *splitOut = split;
  // Refused before anything is allocated: VTK's filters do not survive running out.
  vfray::checkHostMemory(conversionBytes(double(grid->GetNumberOfCells()), double(grid->GetNumberOfPoints()), split),
    outOfMemoryConverting(grid), kOutOfMemoryAdvice);
  report(0.05);

  // The grid the tets come from: the input itself, or its tetrahedralization. Only the
  // geometry and each tet's input cell go through the filter (the points, and so point
  // scalars, stay as they are).
  vtkSmartPointer<vtkUnstructuredGridBase> tets = grid;
  vtkIdTypeArray* splitCells = nullptr; // per tet of the tetrahedralization, its cell
  if (split)
  {
    vtkNew<vtkUnstructuredGrid> bare;
    bare->SetPoints(grid->GetPoints());
    vtkNew<vtkIdList> ids;
    bare->Allocate(grid->GetNumberOfCells());
    vtkNew<vtkIdTypeArray> cellIds;
    cellIds->SetName("vtkVFRayCell");
    cellIds->Allocate(grid->GetNumberOfCells());
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    {
      const int type = grid->GetCellType(c);
      if (vtkVFRayCellTypes::GetDimension((unsigned char)type) < 3)
        continue; // left out
      if (type == VTK_POLYHEDRON)
        vtkUnstructuredGrid::SafeDownCast(grid)->GetFaceStream(c, ids); // checked by checkCells
      else
        grid->GetCellPoints(c, ids);
      bare->InsertNextCell(type, ids);
      cellIds->InsertNextValue(c);
    }
    bare->GetCellData()->AddArray(cellIds);

    // vtkDataSetTriangleFilter splits each 3D cell with vtkOrderedTriangulator, which
    // orders the points by global id: the two cells sharing a quad face split it along
    // the same diagonal, so the tets are conforming (checked by the tests: a split hex
    // grid has two boundary triangles per boundary quad and none inside).
    vtkNew<vtkDataSetTriangleFilter> filter;
    filter->SetInputData(bare);
    filter->TetrahedraOnlyOn();
    ProgressForward forward{ &progress, 0.05, 0.6 };
    vtkNew<vtkCallbackCommand> onProgress;
    onProgress->SetCallback(&ProgressForward::call);
    onProgress->SetClientData(&forward);
    filter->AddObserver(vtkCommand::ProgressEvent, onProgress);
    filter->Update();
    vtkUnstructuredGrid* out = filter->GetOutput();
    if (out->GetNumberOfPoints() != grid->GetNumberOfPoints())
      throw vfray::Error("tetrahedralization changed the number of points");
    tets = out;
    splitCells = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkVFRayCell"));
    if (!splitCells || splitCells->GetNumberOfTuples() != out->GetNumberOfCells())
      throw vfray::Error("the cells of the tets were lost in tetrahedralization");
  }
  report(0.6);

  vfray::HostMesh mesh;
  const vtkIdType numPoints = grid->GetNumberOfPoints();
  const vtkIdType numTets = tets->GetNumberOfCells();
  vtkPoints* pts = grid->GetPoints();
  if (!pts)
    throw vfray::Error("the input has no points");

  // Points as float, as the layout stores them, measured from `origin` where asked:
  // the bounds' centre for a mesh farther from the world's origin than four times its
  // extent, so that float keeps the precision of its size (vfray::MeshArrays::origin).
  auto pointAt = [&](vtkIdType i, double y[3]) {
    if (!toWorld)
    {
      pts->GetPoint(i, y);
      return;
    }
    double x[4] = { 0.0, 0.0, 0.0, 1.0 }, h[4];
    pts->GetPoint(i, x);
    toWorld->MultiplyPoint(x, h);
    for (int k = 0; k < 3; ++k)
      y[k] = h[k] / h[3];
  };
  double shift[3] = { 0.0, 0.0, 0.0 };
  if (origin)
  {
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (vtkIdType i = 0; i < numPoints; ++i)
    {
      double y[3];
      pointAt(i, y);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], y[k]);
        hi[k] = std::max(hi[k], y[k]);
      }
    }
    const double extent = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] });
    double distance = 0.0;
    for (int k = 0; k < 3; ++k)
      distance = std::max(distance, std::fabs(0.5 * (lo[k] + hi[k])));
    if (std::isfinite(distance) && std::isfinite(extent) && distance > 4.0 * extent)
      for (int k = 0; k < 3; ++k)
        shift[k] = 0.5 * (lo[k] + hi[k]);
    *origin = glm::dvec3(shift[0], shift[1], shift[2]);
  }
  std::vector<float> xyz(std::size_t(numPoints) * 3);
  auto* fa = vtkFloatArray::SafeDownCast(pts->GetData());
  if (fa && !toWorld && shift[0] == 0.0 && shift[1] == 0.0 && shift[2] == 0.0)
    std::memcpy(xyz.data(), fa->GetPointer(0), xyz.size() * sizeof(float));
  else
    for (vtkIdType i = 0; i < numPoints; ++i)
    {
      double y[3];
      pointAt(i, y);
      for (int k = 0; k < 3; ++k)
        xyz[std::size_t(i) * 3 + k] = float(y[k] - shift[k]);
    }
  report(0.7);

  for (vtkIdType i = 0; i < numPoints; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(xyz[std::size_t(i) * 3 + k]))
        throw vfray::Error("point " + std::to_string(i) + " has a NaN or infinite coordinate");

  // The tets, less those that repeat a point id, and each kept tet's input cell.
  vtkNew<vtkIdList> scratch;
  std::vector<vtkIdType> tetCells;
  tetCells.reserve(std::size_t(numTets));
  mesh.tets.reserve(std::size_t(numTets) * 4);
  std::size_t left = 0;
  for (vtkIdType t = 0; t < numTets; ++t)
  {
    if (!splitCells && flat && tets->GetCellType(t) != VTK_TETRA)
      continue; // not 3D: left out
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    tets->GetCellPoints(t, n, ids, scratch);
    if (ids[0] == ids[1] || ids[0] == ids[2] || ids[0] == ids[3] || ids[1] == ids[2] || ids[1] == ids[3] ||
      ids[2] == ids[3])
    {
      ++left;
      continue;
    }
    for (int k = 0; k < 4; ++k)
      mesh.tets.push_back(int64_t(ids[k]));
    tetCells.push_back(splitCells ? splitCells->GetValue(t) : t);
  }
  if (collapsed)
    *collapsed = left;
  mesh.points = std::move(xyz);
  // Cell scalars stay one value per tet: the layout keeps the shared faces and
  // integrates each cell at its own constant value.
  (cellScalars ? mesh.cellScalars : mesh.scalars) = scalarValues(scalars, cellScalars, component, numPoints, tetCells);
  if (tetCellsOut)
    *tetCellsOut = std::move(tetCells);
  report(0.8);
  return mesh;
}

std::vector<float> convertScalars(vtkUnstructuredGridBase* grid, vtkDataArray* scalars, bool cellScalars, int component,
  const std::vector<vtkIdType>& tetCells)
{
  checkScalars(grid, scalars, cellScalars, component);
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    if (isBezier(grid->GetCellType(c)))
    {
      // The layout's points and tets are the tessellation's: the same again for the
      // same geometry, so its scalars fit the layout.
      vfray::HostMesh mesh = convertInput(grid, scalars, cellScalars, component, {});
      return cellScalars ? mesh.cellScalars : mesh.scalars;
    }
  return scalarValues(scalars, cellScalars, component, grid->GetNumberOfPoints(), tetCells);
}

} // namespace vtkvfray
