"""pvbatch: VF-Ray's settings changed after a render take effect at the next render,
without re-running the pipeline into a new layout: each change must change the image,
and the mapper must still have built its layout once. The camera likewise.
Usage: pvbatch test_settings.py OUTDIR"""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402
import vfray  # noqa: E402,F401  (the mapper's Python class, for its counters)

out = sys.argv[1]
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())
source, array, tf, size = vfray_pv.wavelet()
view = vfray_pv.new_view(size)
display = vfray_pv.show_vfray(source, view, array, tf)
previous = os.path.join(out, 'settings0.png')
pvs.SaveScreenshot(previous, view, ImageResolution=[size, size])
mapper = display.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()

changes = [('VFRayEarlyTermination', 0.3), ('VFRaySampleDistance', 3.0),
           ('VFRayIntegration', 'Averaged'), ('ScalarOpacityUnitDistance', 2.0),
           ('CameraPosition', None)]
failed = False
for k, (name, value) in enumerate(changes, 1):
    if name == 'CameraPosition':
        view.CameraPosition = [2.0 * x for x in view.CameraPosition]
    else:
        setattr(display, name, value)
    png = os.path.join(out, 'settings%d.png' % k)
    pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
    rmse, dmax = vfray_pv.difference(previous, png)
    builds = mapper.GetNumberOfLayoutBuilds()
    ok = dmax > 0.0 and builds == 1
    failed = failed or not ok
    print('%s -> %r: image changed by RMSE %.3g, max %.3g; layout builds %d (%s)'
          % (name, value, rmse, dmax, builds, 'ok' if ok else 'FAILED'))
    previous = png
vfray_pv.finish(failed)
