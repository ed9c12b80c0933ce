"""Writes the Delaunay tessellation (Qhull, through scipy) of the unit cube's corners and
400 random interior points, with the linear field f = x + 2y + 3z, as a .vtu file."""
import sys

import numpy as np
from scipy.spatial import Delaunay
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkCellArray, vtkUnstructuredGrid
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter


def main(path):
    rng = np.random.default_rng(7)
    corners = np.array([[c & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)], dtype=float)
    pts = np.vstack([corners, rng.random((400, 3))])
    tets = Delaunay(pts).simplices.astype(np.int64)
    p = pts[tets]
    volume = np.abs(np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))).sum() / 6
    if abs(volume - 1.0) > 1e-9:
        sys.exit(f"delaunay_cube: the tessellation covers volume {volume}, not the cube")

    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(pts, deep=True))
    grid.SetPoints(points)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 4 * len(tets) + 1, 4), deep=True),
                  numpy_to_vtkIdTypeArray(tets.ravel(), deep=True))
    grid.SetCells(VTK_TETRA, cells)
    f = numpy_to_vtk(pts[:, 0] + 2 * pts[:, 1] + 3 * pts[:, 2], deep=True)
    f.SetName("f")
    grid.GetPointData().SetScalars(f)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(grid)
    if not writer.Write():
        sys.exit(f"delaunay_cube: cannot write {path}")
    print(f"delaunay_cube: {len(pts)} points, {len(tets)} tets -> {path}")


if __name__ == "__main__":
    main(sys.argv[1])
