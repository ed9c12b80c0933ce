"""pvbatch: "VF-Ray Volume" is offered for composite datasets where ParaView's Volume
is, and draws their blocks as one volume: the tetrahedralized Wavelet cut into two
disjoint blocks, as a multiblock and as a partitioned dataset collection, against the
Wavelet's baseline; the PLOT3D reader's own output (a multiblock of one structured grid)
against Blunt Fin's, where the data is present. Usage: pvbatch test_composite.py OUTDIR
[BLUNTFIN_DIR]."""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

# The baselines are the mapper's of the same cells, but here ParaView's preprocessor
# merges the blocks (and their coincident points) and splits the cells again: Blunt
# Fin's collapsed cells then give other tets (measured: RMSE 8.2e-4, max 4/255). The
# bound is that of the image tests at 8 bits.
MAX_RMSE = 2e-3

out = sys.argv[1]
bluntfin_dir = sys.argv[2] if len(sys.argv) > 2 else ''
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())


def halves(source):
    """`source`'s cells in two disjoint blocks, x below and above 0.1 (cell centres)."""
    x = pvs.Calculator(Input=source, ResultArrayName='x', Function='coordsX')
    cx = pvs.PointDatatoCellData(Input=x, PassPointData=1)
    parts = []
    for method in ('Below Lower Threshold', 'Above Upper Threshold'):
        t = pvs.Threshold(Input=cx, Scalars=['CELLS', 'x'], LowerThreshold=0.1, UpperThreshold=0.1,
                          ThresholdMethod=method)
        parts.append(t)
    return pvs.GroupDatasets(Input=parts)


failed = False
wavelet, array, tf, size = vfray_pv.wavelet()
group = halves(wavelet)
group.UpdatePipeline()
cells = [group.GetDataInformation().GetNumberOfCells(), wavelet.GetDataInformation().GetNumberOfCells()]
if cells[0] != cells[1]:
    print('the two blocks hold %d cells, the Wavelet %d' % tuple(cells))
    failed = True
scenes = [('Wavelet', 'multiblock dataset', group),
          ('Wavelet', 'partitioned dataset collection', pvs.ConvertToPartitionedDataSetCollection(Input=group))]
bf = vfray_pv.plot3d(bluntfin_dir) if bluntfin_dir else None
if bf:
    scenes.append(('BluntFin', 'PLOT3D multiblock dataset', bf[0]))
else:
    print('Blunt Fin not found in %r: its scene is left out' % bluntfin_dir)

for name, kind, source in scenes:
    source.UpdatePipeline()
    scene_array, scene_tf, scene_size = (array, tf, size) if name == 'Wavelet' else bf[1:]
    view = vfray_pv.new_view(scene_size)
    display = pvs.Show(source, view)
    offered = 'VF-Ray Volume' in display.Representation.Available
    if not offered:
        print('%s (%s): "VF-Ray Volume" not offered by %s; offered: %s'
              % (name, kind, display.GetXMLName(), display.Representation.Available))
        failed = True
        continue
    pvs.ColorBy(display, ('POINTS', scene_array))
    display.Representation = 'VF-Ray Volume'
    display.VFRayBackend = 'OpenMP'
    vfray_pv.rainbow(display, scene_array, *scene_tf)
    vfray_pv.orbit_camera(view, source.GetDataInformation().GetBounds())
    pvs.Render(view)
    png = os.path.join(out, 'composite%s-%s.png' % (name, kind.split()[0]))
    pvs.SaveScreenshot(png, view, ImageResolution=[scene_size, scene_size])
    baseline = os.path.join(vfray_pv.BASELINES, 'TestVFRayMapper%s.png' % name)
    rmse, dmax = vfray_pv.difference(png, baseline)
    ok = rmse <= MAX_RMSE
    failed = failed or not ok
    print('%s as a %s (%s, %s): %s vs %s: RMSE %.3g, max %.3g (%s)'
          % (name, kind, source.GetDataInformation().GetDataSetTypeAsString(), display.GetXMLName(), png,
             baseline, rmse, dmax, 'ok' if ok else 'FAILED'))
    pvs.Delete(display)
    pvs.Delete(view)
vfray_pv.finish(failed)
