"""The test cases of vfray-convert: input files made here, and checks of the snapshots it
writes against values computed here from those files (not by the converter).

    convert_cases.py make OUTDIR
        cells.vtu     3x2x2 hexahedra on a sheared lattice and one triangle (not 3D: left
                      out); the 3-component cell array "v" (the active cell scalars) and
                      the point array "p" (not active)
        blocks.vtm    a 2x1x1 box of tets in two unstructured blocks that share the face
                      x = 1, with the active point scalars "s" = x + 2y + 3z
        inactive.vtu  one tet with the point array "q", not active
        no_arrays.vtu one tet without any array
        flat.vtp      a triangle with point scalars: no 3D cell
        bad_ids.vtu   a hexahedron one of whose point ids is 99, of 8 points
        nan_point.vtu one tet with a NaN coordinate
        large.vti     160^3 voxels with the point scalars "f": 24.6 million tets, some
                      2 GB to convert (vfray-convert.out_of_memory refuses it under a
                      1.5 GB address-space limit)

    convert_cases.py check CONVERT OUTDIR CASE [--mapper] [--bench VFRAY_BENCH]
        runs CONVERT (vfray-convert) on the case's file, checks what it printed, reads the
        snapshot (format: cuda/include/vfray/scene.h) and checks it:
        cell-magnitude  cells.vtu as it is: the magnitude of "v" per tet (version 2)
        cell-component  cells.vtu --array v --component 2: that component per tet
        point-array     cells.vtu --array p: "p" per point (version 1)
        blocks          blocks.vtm: the sum of the blocks' tets, their shared points merged
        With --mapper (needs the package vfray and a display), the mapper renders the
        same file and array: its tet and boundary-face counts must be the snapshot's.
        With --bench, vfray-bench renders the snapshot and measures it against the
        reference renderer (cell scalars: on split cells): RMSE(RGB) at most 1e-4.
"""
import argparse
import re
import os
import struct
import subprocess
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkFloatArray, vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_TETRA, VTK_TRIANGLE,
                                           vtkCellTypes, vtkImageData, vtkMultiBlockDataSet,
                                           vtkPolyData, vtkUnstructuredGrid)
from vtkmodules.vtkFiltersCore import vtkExtractCells
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import (vtkXMLImageDataWriter, vtkXMLMultiBlockDataReader,
                                 vtkXMLMultiBlockDataWriter, vtkXMLPolyDataWriter,
                                 vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter)

# The sheared lattice of cells.vtu: point (i, j, k) at SHEAR @ (i, j, k).
SHEAR = np.array([[1.0, 0.3, 0.0], [0.0, 1.2, 0.2], [0.1, 0.0, 0.9]])
NX, NY, NZ = 3, 2, 2


def fail(message):
    sys.exit(f"convert_cases: {message}")


def write(writer, path, data):
    writer.SetFileName(path)
    writer.SetInputData(data)
    if not writer.Write():
        fail(f"cannot write {path}")


def one_tet(array=None):
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
        points.InsertNextPoint(p)
    grid.SetPoints(points)
    grid.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])
    if array:
        q = vtkFloatArray()
        q.SetName(array)
        for v in (1, 2, 3, 4):
            q.InsertNextValue(v)
        grid.GetPointData().AddArray(q)
    return grid


def cells_grid():
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    p = vtkFloatArray()
    p.SetName("p")
    for k in range(NZ + 1):
        for j in range(NY + 1):
            for i in range(NX + 1):
                x = SHEAR @ np.array([i, j, k], dtype=float)
                points.InsertNextPoint(x)
                p.InsertNextValue(x[0] + 2 * x[1] - x[2])
    grid.SetPoints(points)

    def pid(i, j, k):
        return (k * (NY + 1) + j) * (NX + 1) + i

    for k in range(NZ):
        for j in range(NY):
            for i in range(NX):
                grid.InsertNextCell(VTK_HEXAHEDRON, 8, [
                    pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
                    pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1),
                    pid(i, j + 1, k + 1)])
    # A face of the box's bottom: not 3D, left out (its tuple of "v" with it).
    grid.InsertNextCell(VTK_TRIANGLE, 3, [pid(0, 0, 0), pid(1, 0, 0), pid(0, 1, 0)])
    v = vtkDoubleArray()
    v.SetName("v")
    v.SetNumberOfComponents(3)
    for c in range(grid.GetNumberOfCells()):
        v.InsertNextTuple3(np.sin(1.3 * c + 0.2), np.cos(0.7 * c) + 0.5, 0.25 * c - 1.0)
    grid.GetCellData().SetScalars(v)
    grid.GetPointData().AddArray(p)
    return grid


def blocks():
    image = vtkImageData()
    image.SetDimensions(3, 2, 2)
    s = vtkDoubleArray()
    s.SetName("s")
    for n in range(image.GetNumberOfPoints()):
        x = image.GetPoint(n)
        s.InsertNextValue(x[0] + 2 * x[1] + 3 * x[2])
    image.GetPointData().SetScalars(s)
    tets = vtkDataSetTriangleFilter()
    tets.SetInputData(image)
    tets.Update()
    box = tets.GetOutput()
    mb = vtkMultiBlockDataSet()
    for b in range(2):
        ids = vtkIdList()
        for c in range(box.GetNumberOfCells()):
            bounds = box.GetCell(c).GetBounds()
            if (0.5 * (bounds[0] + bounds[1]) > 1.0) == (b == 1):
                ids.InsertNextId(c)
        extract = vtkExtractCells()  # each block with its own copy of the points it uses
        extract.SetInputData(box)
        extract.SetCellList(ids)
        extract.Update()
        block = vtkUnstructuredGrid()
        block.DeepCopy(extract.GetOutput())
        block.GetPointData().SetActiveScalars("s")
        block.GetCellData().Initialize()
        block.GetPointData().RemoveArray("vtkOriginalPointIds")
        mb.SetBlock(b, block)
    return mb


def make(out):
    os.makedirs(out, exist_ok=True)
    write(vtkXMLUnstructuredGridWriter(), os.path.join(out, "cells.vtu"), cells_grid())
    write(vtkXMLMultiBlockDataWriter(), os.path.join(out, "blocks.vtm"), blocks())
    write(vtkXMLUnstructuredGridWriter(), os.path.join(out, "inactive.vtu"), one_tet("q"))
    write(vtkXMLUnstructuredGridWriter(), os.path.join(out, "no_arrays.vtu"), one_tet())
    flat = vtkPolyData()
    points = vtkPoints()
    for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0)]:
        points.InsertNextPoint(p)
    flat.SetPoints(points)
    flat.Allocate()
    flat.InsertNextCell(VTK_TRIANGLE, 3, [0, 1, 2])
    f = vtkFloatArray()
    f.SetName("f")
    for v in (1, 2, 3):
        f.InsertNextValue(v)
    flat.GetPointData().SetScalars(f)
    write(vtkXMLPolyDataWriter(), os.path.join(out, "flat.vtp"), flat)
    hexahedron = vtkUnstructuredGrid()
    points = vtkPoints()
    for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]:
        points.InsertNextPoint(p)
    hexahedron.SetPoints(points)
    hexahedron.InsertNextCell(VTK_HEXAHEDRON, 8, [0, 1, 2, 3, 4, 5, 6, 99])
    s = vtkFloatArray()
    s.SetName("s")
    for v in range(8):
        s.InsertNextValue(v)
    hexahedron.GetPointData().SetScalars(s)
    write(vtkXMLUnstructuredGridWriter(), os.path.join(out, "bad_ids.vtu"), hexahedron)
    nan = one_tet("s")
    nan.GetPoints().SetPoint(2, 0.0, float("nan"), 0.0)
    nan.GetPointData().SetActiveScalars("s")
    write(vtkXMLUnstructuredGridWriter(), os.path.join(out, "nan_point.vtu"), nan)
    large = vtkImageData()
    large.SetDimensions(161, 161, 161)
    f = numpy_to_vtk(np.linspace(0.0, 1.0, 161**3, dtype=np.float32), deep=1)
    f.SetName("f")
    large.GetPointData().SetScalars(f)
    write(vtkXMLImageDataWriter(), os.path.join(out, "large.vti"), large)
    # A file cut short, as a copy interrupted leaves it: the reader fails on it.
    with open(os.path.join(out, "cells.vtu"), "rb") as f:
        whole = f.read()
    with open(os.path.join(out, "truncated.vtu"), "wb") as f:
        f.write(whole[: len(whole) // 2])
    print(f"convert_cases: test files in {out}")


def read_snapshot(path):
    """The snapshot as scene.h lays it out."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"VFRAYSNP":
        fail(f"{path}: no snapshot magic")
    version, n_points, n_tets = struct.unpack_from("<IQQ", data, 8)
    at = 28
    points = np.frombuffer(data, "<f4", 3 * n_points, at).reshape(-1, 3)
    at += 12 * n_points
    n_scalars = {1: n_points, 2: n_tets}[version]
    scalars = np.frombuffer(data, "<f4", n_scalars, at)
    at += 4 * n_scalars
    tets = np.frombuffer(data, "<i8", 4 * n_tets, at).reshape(-1, 4)
    at += 32 * n_tets
    (n_color,) = struct.unpack_from("<I", data, at)
    color = np.frombuffer(data, "<f4", 4 * n_color, at + 4).reshape(-1, 4)
    at += 4 + 16 * n_color
    (n_opacity,) = struct.unpack_from("<I", data, at)
    at += 4 + 8 * n_opacity + 4 + 11 * 8 + 3 * 4
    if at != len(data):
        fail(f"{path}: {len(data)} bytes, the layout of scene.h gives {at}")
    return {"version": version, "points": points, "scalars": scalars, "tets": tets, "color": color}


def volumes(points, tets):
    p = points.astype(float)[tets]
    return np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6


def boundary_faces(tets):
    faces = np.sort(np.concatenate([tets[:, [0, 1, 2]], tets[:, [0, 1, 3]], tets[:, [0, 2, 3]],
                                    tets[:, [1, 2, 3]]]), axis=1)
    _, counts = np.unique(faces, axis=0, return_counts=True)
    return int(np.sum(counts == 1))


def expect(ok, message):
    if not ok:
        fail(message)


def read_vtu(path):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def cell_of_each_tet(grid, tets):
    """For each tet, the one 3D cell of `grid` that holds its four points."""
    cells = []
    ids = vtkIdList()
    for c in range(grid.GetNumberOfCells()):
        grid.GetCellPoints(c, ids)
        is3d = vtkCellTypes.GetDimension(grid.GetCellType(c)) == 3
        cells.append(set(ids.GetId(k) for k in range(ids.GetNumberOfIds())) if is3d else set())
    out = []
    for t, tet in enumerate(tets):
        holders = [c for c, pts in enumerate(cells) if set(tet.tolist()) <= pts]
        expect(len(holders) == 1, f"tet {t} {tet.tolist()} lies in cells {holders}, not in one 3D cell")
        out.append(holders[0])
    return np.array(out)


def mapper_counts(path, array, cells, component):
    """The mapper's tet and boundary-face counts for the file and array."""
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                             vtkRenderWindow, vtkVolume, vtkVolumeProperty)
    from vfray import vtkVFRayMapper

    mapper = vtkVFRayMapper()
    mapper.SetInputData(read_vtu(path))
    if cells:
        mapper.SetScalarModeToUseCellFieldData()
    else:
        mapper.SetScalarModeToUsePointFieldData()
    mapper.SelectScalarArray(array)
    color = vtkColorTransferFunction()
    color.AddRGBPoint(-2, 0, 0, 1)
    color.AddRGBPoint(2, 1, 0, 0)
    if component is None:
        color.SetVectorModeToMagnitude()
    else:
        color.SetVectorModeToComponent()
        color.SetVectorComponent(component)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(-2, 0.5)
    opacity.AddPoint(2, 0.5)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(32, 32)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    window.Render()
    expect(mapper.GetNumberOfTets() > 0, "the mapper drew nothing")
    return mapper.GetNumberOfTets(), mapper.GetNumberOfBoundaryFaces()


def bench_error(bench, snap, cells):
    """vfray-bench's RMSE(RGB) of the snapshot against the reference renderer; its layout
    must hold cell scalars where the snapshot has them."""
    cmd = [bench, "--snapshot", snap, "--backend", "openmp", "--frames", "1", "--warmup", "0", "--reference"]
    run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    print(run.stdout + run.stderr, end="")
    expect(run.returncode == 0, f"{' '.join(cmd)} failed")
    m = re.search(r"error vs reference: RMSE\(RGB\) ([-+0-9.eE]+)", run.stdout)
    expect(m is not None, "vfray-bench printed no error against the reference")
    kind = "cell" if cells else "point"
    expect(f"{kind} scalars; code" in run.stdout, f"vfray-bench did not render {kind} scalars")
    return float(m.group(1))


def check_bench(bench, snap, s):
    if not bench:
        return
    rmse = bench_error(bench, snap, s["version"] == 2)
    expect(rmse <= 1e-4, f"vfray-bench's image of the snapshot is RMSE(RGB) {rmse} off the reference's")
    print(f"convert_cases: vfray-bench renders the snapshot within RMSE(RGB) {rmse:.3g} of the reference")


def check(convert, out, case, with_mapper, bench):
    snap = os.path.join(out, f"{case}.vfs")
    args = {"cell-magnitude": ["cells.vtu"],
            "cell-component": ["cells.vtu", "--array", "v", "--component", "2"],
            "point-array": ["cells.vtu", "--array", "p"],
            "blocks": ["blocks.vtm"]}[case]
    printed = {"cell-magnitude": "the magnitude of the 3-component cell array 'v'",
               "cell-component": "component 2 of the 3-component cell array 'v'",
               "point-array": "point scalars 'p'",
               "blocks": "point scalars 's'"}[case]
    cmd = [convert, os.path.join(out, args[0])] + args[1:] + ["--size", "32x32", "-o", snap]
    run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    print(run.stdout + run.stderr, end="")
    expect(run.returncode == 0, f"{' '.join(cmd)} failed")
    expect(printed in run.stdout, f"vfray-convert did not say it rendered {printed}")
    s = read_snapshot(snap)
    points, tets, scalars = s["points"], s["tets"], s["scalars"]
    vol = volumes(points, tets)
    expect(np.all(np.abs(vol) > 1e-9), "a tet has no volume")
    faces = boundary_faces(tets)

    if case == "blocks":
        reader = vtkXMLMultiBlockDataReader()
        reader.SetFileName(os.path.join(out, "blocks.vtm"))
        reader.Update()
        mb = reader.GetOutput()
        block_points = np.vstack([vtk_to_numpy(mb.GetBlock(b).GetPoints().GetData())
                                  for b in range(mb.GetNumberOfBlocks())])
        block_tets = sum(mb.GetBlock(b).GetNumberOfCells() for b in range(mb.GetNumberOfBlocks()))
        distinct = np.unique(block_points, axis=0)
        expect(s["version"] == 1, f"version {s['version']}, expected 1 (point scalars)")
        expect(len(tets) == block_tets, f"{len(tets)} tets, the blocks have {block_tets} together")
        expect(len(points) == len(distinct),
               f"{len(points)} points; the blocks have {len(block_points)}, {len(distinct)} distinct")
        expect(len(np.unique(points, axis=0)) == len(points), "a point is there twice")
        expect(abs(np.abs(vol).sum() - 2.0) < 1e-6, f"the tets' volume is {abs(vol).sum()}, not 2")
        # The box's 10 unit squares, 2 triangles each: the shared face x = 1 is inside.
        expect(faces == 20, f"{faces} boundary faces, expected 20 (the blocks joined at x = 1)")
        f = points[:, 0].astype(float) + 2 * points[:, 1] + 3 * points[:, 2]
        err = np.max(np.abs(scalars - f))
        expect(err < 1e-6, f"the scalars are off s = x + 2y + 3z by {err}")
        print(f"convert_cases: blocks: {len(tets)} tets = the blocks' sum, {len(points)} points "
              f"({len(block_points)} before merging), {faces} boundary faces, volume "
              f"{abs(vol).sum():.9g}, scalars within {err:.3g} of s")
        check_bench(bench, snap, s)
        return

    grid = read_vtu(os.path.join(out, "cells.vtu"))
    expect(len(points) == grid.GetNumberOfPoints(), f"{len(points)} points, the file has "
           f"{grid.GetNumberOfPoints()}")
    expect(np.array_equal(points, vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float32)),
           "the points are not the file's, in its order")
    cell = cell_of_each_tet(grid, tets)
    n_cells = NX * NY * NZ
    per_cell = np.bincount(cell, weights=np.abs(vol), minlength=n_cells)
    det = np.linalg.det(SHEAR)
    expect(np.allclose(per_cell[:n_cells], det, rtol=1e-6),
           f"the tets of each hexahedron do not fill it: {per_cell} against {det}")
    if case == "point-array":
        expected = vtk_to_numpy(grid.GetPointData().GetArray("p")).astype(np.float32)
        expect(s["version"] == 1, f"version {s['version']}, expected 1 (point scalars)")
        expect(len(scalars) == len(points), "not one scalar per point")
    else:
        v = vtk_to_numpy(grid.GetCellData().GetArray("v"))
        if case == "cell-magnitude":
            per = np.sqrt((v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1]) + v[:, 2] * v[:, 2])
        else:
            per = v[:, 2]
        expected = per.astype(np.float32)[cell]
        expect(s["version"] == 2, f"version {s['version']}, expected 2 (cell scalars)")
        expect(len(scalars) == len(tets), "not one scalar per tet")
    err = np.max(np.abs(scalars - expected) / np.maximum(np.abs(expected), 1e-30))
    expect(err <= 2.0 ** -22, f"the scalars differ from those computed here by up to {err:.3g} (relative)")
    lo, hi = float(expected.min()), float(expected.max())
    expect(s["color"][0][0] == np.float32(lo) and s["color"][-1][0] == np.float32(hi),
           f"the transfer function spans [{s['color'][0][0]}, {s['color'][-1][0]}], not [{lo}, {hi}]")
    print(f"convert_cases: {case}: {len(tets)} tets in the {n_cells} hexahedra, each filled; "
          f"scalars within {err:.3g} (relative) of those computed here, range [{lo:.9g}, {hi:.9g}]")
    if with_mapper:
        component = {"cell-magnitude": None, "cell-component": 2, "point-array": 0}[case]
        array = "p" if case == "point-array" else "v"
        n, b = mapper_counts(os.path.join(out, "cells.vtu"), array, case != "point-array", component)
        expect((n, b) == (len(tets), faces), f"the mapper has {n} tets and {b} boundary faces, the "
               f"snapshot {len(tets)} and {faces}")
        print(f"convert_cases: the mapper renders the same {n} tets, {b} boundary faces")
    check_bench(bench, snap, s)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "make":
        make(sys.argv[2])
    elif len(sys.argv) > 4 and sys.argv[1] == "check":
        p = argparse.ArgumentParser(prog="convert_cases.py check")
        p.add_argument("convert")
        p.add_argument("out")
        p.add_argument("case", choices=["cell-magnitude", "cell-component", "point-array", "blocks"])
        p.add_argument("--mapper", action="store_true")
        p.add_argument("--bench")
        a = p.parse_args(sys.argv[2:])
        check(a.convert, a.out, a.case, a.mapper, a.bench)
    else:
        sys.exit(__doc__)
