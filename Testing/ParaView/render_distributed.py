"""pvbatch --symmetric: a scene as "VF-Ray Volume", on however many MPI ranks run it.
ParaView spreads the cells over the ranks; each rank renders its piece and the pieces are
composited in depth order. Writes IMAGE and, as JSON beside it, each rank's tets, the
frame times, each rank's region of ordered compositing, the bounds and volume of its
piece, the faces its layout found folded, and, as IMAGE's name with .rankR.npy, each
rank's float image (premultiplied RGBA, row 0 at the bottom). Tets of a rank's piece
that repeat a point (ParaView's redistribution merges coincident points, and Blunt Fin
has collapsed cells) are left out by the mapper and counted apart.

SCENE is the folder of Blunt Fin, cshell:N for vfray_pv.c_shell(N), wavelet for
vfray_pv.wavelet_volume() (made piece by piece on the ranks), or crushed:FOLDER and
crushed.ARRAY:FOLDER for vfray_pv.crushed_shell(FOLDER) coloured by its stress or by ARRAY.

Usage: pvbatch --symmetric render_distributed.py IMAGE SCENE SIZE FRAMES THREADS
"""
import json
import os
import statistics
import sys
import time

import numpy
from paraview import simple as pvs
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkFloatArray
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402
import vfray  # noqa: E402,F401  (the mapper's Python class, for its counters)


def piece_volume(grid):
    """The volume of a rank's piece: its cells' absolute volumes summed."""
    if grid is None or grid.GetNumberOfCells() == 0:
        return 0.0
    sizes = vtkCellSizeFilter()
    sizes.SetInputData(grid)
    sizes.ComputeVertexCountOff()
    sizes.ComputeLengthOff()
    sizes.ComputeAreaOff()
    sizes.Update()
    volumes = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray('Volume'))
    return float(numpy.abs(volumes).sum())


def main():
    image, scene = sys.argv[1], sys.argv[2]
    size, frames, threads = int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
    controller = vtkMultiProcessController.GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()

    pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())
    show = vfray_pv.show_vfray
    if scene.startswith('cshell'):
        source, array, (lo, hi, opacity, unit), _ = vfray_pv.c_shell(int(scene.split(':')[1]))
    elif scene == 'wavelet':
        source, array, (lo, hi, opacity, unit), _ = vfray_pv.wavelet_volume()
        show = vfray_pv.show_cool_to_warm
    elif scene.startswith('crushed'):
        kind, _, folder = scene.partition(':')
        (source, array, (lo, hi, opacity, unit), _), _ = vfray_pv.crushed_shell(
            folder, kind.partition('.')[2] or 'von_mises')
    else:
        source, array, (lo, hi, opacity, unit), _ = vfray_pv.blunt_fin(scene)
    # In symmetric mode each rank sees its own piece's scalar range: the colour map spans
    # the whole grid's, as on one rank.
    local, whole = vtkDoubleArray(), vtkDoubleArray()
    local.InsertNextValue(-lo)
    local.InsertNextValue(hi)
    controller.AllReduce(local, whole, vtkCommunicator.MAX_OP)
    lo, hi = -whole.GetValue(0), whole.GetValue(1)
    view = vfray_pv.new_view(size)
    display = show(source, view, array, (lo, hi, opacity, unit))
    display.VFRayNumberOfThreads = threads
    camera = pvs.GetActiveCamera()

    # The first frame builds the layouts; the timed ones turn the camera by 0.5 degrees.
    pvs.Render(view)
    mapper = display.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
    times, ray_cast = [], []
    for _ in range(frames):
        camera.Azimuth(0.5)
        controller.Barrier()
        t0 = time.perf_counter()
        pvs.Render(view)
        controller.Barrier()
        times.append(1e3 * (time.perf_counter() - t0))
        ray_cast.append(mapper.GetLastRenderTimeMs())
    camera.Azimuth(-0.5 * frames)
    pvs.SaveScreenshot(image, view, ImageResolution=[size, size])

    # This rank's float image of that screenshot, and its piece against its region.
    rgba = vtkFloatArray()
    mapper.GetLastImage(rgba)
    width, height = mapper.GetLastImageSize()
    pixels = vtk_to_numpy(rgba).reshape(height, width, 4) if rgba.GetNumberOfTuples() else \
        numpy.zeros((size, size, 4), numpy.float32)
    numpy.save('%s.rank%d.npy' % (os.path.splitext(image)[0], rank), pixels)
    display.UpdatePropertyInformation()
    region = list(display.GetProperty('VFRayRegionBounds').GetData())
    piece = mapper.GetInput()
    bounds = list(piece.GetBounds()) if piece and piece.GetNumberOfCells() else [1, -1] * 3

    local = vtkDoubleArray()
    for value in [mapper.GetNumberOfTets(), mapper.GetNumberOfCollapsedTets(),
                  statistics.median(ray_cast) if ray_cast else 0.0, piece_volume(piece)]:
        local.InsertNextValue(value)
    for value in region + bounds + [mapper.GetNumberOfFoldedFaces()]:
        local.InsertNextValue(value)
    gathered = vtkDoubleArray()
    controller.AllGather(local, gathered)
    if rank == 0:
        n = local.GetNumberOfTuples()
        values = [[gathered.GetValue(n * r + i) for i in range(n)] for r in range(ranks)]
        report = {
            'ranks': ranks, 'threads_per_rank': threads, 'size': size, 'frames': frames,
            'scene': scene,
            'tets_per_rank': [int(v[0]) for v in values],
            'collapsed_per_rank': [int(v[1]) for v in values],
            'mapper_ms_per_rank': [v[2] for v in values],
            'volume_per_rank': [v[3] for v in values],
            'region_per_rank': [v[4:10] for v in values],
            'piece_bounds_per_rank': [v[10:16] for v in values],
            'folded_faces_per_rank': [int(v[16]) for v in values],
            'camera_position': list(view.CameraPosition),
            'frame_ms_median': statistics.median(times) if times else 0.0, 'frame_ms': times,
            'backend': vfray.vtkVFRayMapper.GetBackendAsString(mapper.GetActiveBackend()),
        }
        with open(os.path.splitext(image)[0] + '.json', 'w') as f:
            json.dump(report, f, indent=1)
        print(json.dumps(report))
    # Ends without sys.exit, which would leave MPI unfinalized.
    vfray_pv.close_views()


main()
