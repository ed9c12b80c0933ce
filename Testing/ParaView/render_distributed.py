"""pvbatch --symmetric: Blunt Fin as "VF-Ray Volume", on however many MPI ranks run it.
ParaView spreads the cells over the ranks; each rank renders its piece and the pieces are
composited in depth order. Writes IMAGE and, as JSON beside it, each rank's tets and the
frame times. Tets of a rank's piece that repeat a point (ParaView's redistribution merges
coincident points, and Blunt Fin has collapsed cells) are left out by the mapper and
counted apart.

Usage: pvbatch --symmetric render_distributed.py IMAGE BLUNTFIN_DIR SIZE FRAMES THREADS
"""
import json
import os
import statistics
import sys
import time

from paraview import simple as pvs
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402
import vfray  # noqa: E402,F401  (the mapper's Python class, for its counters)

image, folder = sys.argv[1], sys.argv[2]
size, frames, threads = int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
controller = vtkMultiProcessController.GetGlobalController()
rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()

pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())
source, array, (lo, hi, opacity, unit), _ = vfray_pv.blunt_fin(folder)
# In symmetric mode each rank sees its own piece's scalar range: the colour map spans
# the whole grid's, as on one rank.
local, whole = vtkDoubleArray(), vtkDoubleArray()
local.InsertNextValue(-lo)
local.InsertNextValue(hi)
controller.AllReduce(local, whole, vtkCommunicator.MAX_OP)
lo, hi = -whole.GetValue(0), whole.GetValue(1)
view = vfray_pv.new_view(size)
display = vfray_pv.show_vfray(source, view, array, (lo, hi, opacity, unit))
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

local = vtkDoubleArray()
local.InsertNextValue(mapper.GetNumberOfTets())
local.InsertNextValue(mapper.GetNumberOfCollapsedTets())
local.InsertNextValue(statistics.median(ray_cast))
gathered = vtkDoubleArray()
controller.AllGather(local, gathered)
if rank == 0:
    report = {
        'ranks': ranks, 'threads_per_rank': threads, 'size': size, 'frames': frames,
        'tets_per_rank': [int(gathered.GetValue(3 * r)) for r in range(ranks)],
        'collapsed_per_rank': [int(gathered.GetValue(3 * r + 1)) for r in range(ranks)],
        'mapper_ms_per_rank': [gathered.GetValue(3 * r + 2) for r in range(ranks)],
        'frame_ms_median': statistics.median(times), 'frame_ms': times,
        'backend': vfray.vtkVFRayMapper.GetBackendAsString(mapper.GetActiveBackend()),
    }
    with open(os.path.splitext(image)[0] + '.json', 'w') as f:
        json.dump(report, f, indent=1)
    print(json.dumps(report))
# Ends without sys.exit, which would leave MPI unfinalized.
vfray_pv.close_views()
