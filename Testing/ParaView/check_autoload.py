"""pvpython, with PV_PLUGIN_PATH naming the plugin's folder and no LoadPlugin call:
ParaView must have loaded VFRay at start-up, so "VF-Ray Volume" is offered for an
unstructured grid and renders the Wavelet scene as the mapper's baseline shows it.
Usage: pvpython check_autoload.py OUTDIR"""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

out = sys.argv[1]
source, array, tf, size = vfray_pv.wavelet()
view = vfray_pv.new_view(size)
display = pvs.Show(source, view)
offered = list(display.Representation.Available)
if 'VF-Ray Volume' not in offered:
    print('PV_PLUGIN_PATH=%r: "VF-Ray Volume" is not among %s'
          % (os.environ.get('PV_PLUGIN_PATH'), offered))
    vfray_pv.finish(True)
pvs.Hide(source, view)
display = vfray_pv.show_vfray(source, view, array, tf)
png = os.path.join(out, 'autoloadWavelet.png')
pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
rmse, dmax = vfray_pv.difference(png, os.path.join(vfray_pv.BASELINES, 'TestVFRayMapperWavelet.png'))
print('loaded from PV_PLUGIN_PATH=%s; %s vs the baseline: RMSE %.3g, max %.3g'
      % (os.environ.get('PV_PLUGIN_PATH'), png, rmse, dmax))
vfray_pv.finish(dmax != 0.0)
