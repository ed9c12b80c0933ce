"""pvbatch: the plugin loads, "VF-Ray Volume" renders the mapper's regression scenes
(Wavelet, and Blunt Fin where the data is present), and each image matches the
mapper's baseline. Usage: pvbatch test_pvbatch_scenes.py OUTDIR [BLUNTFIN_DIR]."""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

# The ParaView image and the baseline come from the same mapper, rays and 8-bit
# rounding; what may differ is float rounding in ParaView's camera and colour-map set-up,
# one 8-bit step at a few pixels.
MAX_RMSE = 2e-3
MAX_DIFF = 2.0 / 255.0 + 1e-9

out = sys.argv[1]
bluntfin_dir = sys.argv[2] if len(sys.argv) > 2 else ''
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())

scenes = [('Wavelet', vfray_pv.wavelet())]
bf = vfray_pv.blunt_fin(bluntfin_dir) if bluntfin_dir else None
if bf:
    scenes.append(('BluntFin', bf))
else:
    print('Blunt Fin not found in %r: its scene is left out' % bluntfin_dir)

failed = False
for name, (source, array, tf, size) in scenes:
    view = vfray_pv.new_view(size)
    display = vfray_pv.show_vfray(source, view, array, tf)
    pvs.Render(view)
    png = os.path.join(out, 'pvbatch%s.png' % name)
    pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
    display.UpdatePropertyInformation()
    backend = display.GetProperty('VFRayActiveBackend').GetData()
    baseline = os.path.join(vfray_pv.BASELINES, 'TestVFRayMapper%s.png' % name)
    rmse, dmax = vfray_pv.difference(png, baseline)
    ok = rmse <= MAX_RMSE and dmax <= MAX_DIFF and backend == 'OpenMP'
    failed = failed or not ok
    print('%s: backend %s, %s vs %s: RMSE %.3g, max %.3g (%s)'
          % (name, backend, png, baseline, rmse, dmax, 'ok' if ok else 'FAILED'))
    pvs.Delete(display)
    pvs.Delete(view)
vfray_pv.finish(failed)
