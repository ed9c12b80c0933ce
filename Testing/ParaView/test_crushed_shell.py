"""pvbatch: the crushed shell (Testing/Mapper/crushed_shell.h), a tangled mesh of
hexahedra as a crash simulation leaves a buckled tube, read from the .vtu its fixture
wrote, tetrahedralized by ParaView and shown as "VF-Ray Volume" coloured by each of its
point arrays from each of its views; each screenshot against the independent reference
renderer's image, every pixel held to the bar; the error where the reference found the
ray crossing overlapping cells, and elsewhere, is printed apart.
Usage: pvbatch test_crushed_shell.py OUTDIR SCENE_DIR."""
import os
import sys

import numpy
from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

# The bar of tangled meshes in the window (test_mapper_tangled), where rounding to 8
# bits alone gives about 1.1e-3.
MAX_RMSE = 2e-3


def rmse(a, b, where):
    """RMSE of the RGB difference of two images over the pixels `where` (rows, columns)."""
    d = (a - b)[where]
    return float((d * d).mean() ** 0.5) if d.size else 0.0


out, folder = sys.argv[1], sys.argv[2]
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())
failed = False
for array in ('linear', 'von_mises'):
    (source, array, tf, size), info = vfray_pv.crushed_shell(folder, array)
    view = vfray_pv.new_view(size)
    display = vfray_pv.show_vfray(source, view, array, tf)
    bounds = source.GetDataInformation().GetBounds()
    for k, v in enumerate(info['views']):
        vfray_pv.orbit_camera(view, bounds, v['azimuth'], v['elevation'])
        pvs.Render(view)
        png = os.path.join(out, 'pvbatch_crushed_shell_%s_view%d.png' % (array, k))
        pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
        display.UpdatePropertyInformation()
        backend = display.GetProperty('VFRayActiveBackend').GetData()
        image = vfray_pv.read_png(png)
        reference = vfray_pv.read_png(os.path.join(folder, v[array]))
        overlap = vfray_pv.read_png(os.path.join(folder, v['overlap']))[:, :, 0] > 0.5
        every, over, single = (rmse(image, reference, numpy.ones_like(overlap)),
                               rmse(image, reference, overlap), rmse(image, reference, ~overlap))
        ok = backend == 'OpenMP' and every <= MAX_RMSE
        failed = failed or not ok
        print('%s, view (%g, %g): backend %s, %s vs the reference %s: RMSE %.3g; at the %d '
              'pixels where cells overlap %.3g, at the others %.3g (%s)'
              % (array, v['azimuth'], v['elevation'], backend, png, v[array], every,
                 overlap.sum(), over, single, 'ok' if ok else 'FAILED'))
    pvs.Delete(display)
    pvs.Delete(view)
    pvs.Delete(source)
vfray_pv.finish(failed)
