"""pvbatch: a state file (.pvsm) restores "VF-Ray Volume" and its properties.

  pvbatch test_state_file.py save OUTDIR   renders the scene with non-default VF-Ray
                                           settings, writes the image and the state;
  pvbatch test_state_file.py load OUTDIR   in a new process, loads the state: the display
                                           must be VF-Ray with the same settings and
                                           render the same image.
"""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

SETTINGS = {'VFRayBackend': 'OpenMP', 'VFRayIntegration': 'Psi Table',
            'VFRayEarlyTermination': 0.95,
            'VFRaySampleDistance': 2.0, 'VFRayNumberOfThreads': 1, 'VFRayDeviceIndex': 2,
            'ScalarOpacityUnitDistance': 3.0}

mode, out = sys.argv[1], sys.argv[2]
state = os.path.join(out, 'vfray.pvsm')
before = os.path.join(out, 'stateSaved.png')
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())

if mode == 'save':
    source, array, tf, size = vfray_pv.wavelet()
    view = vfray_pv.new_view(size)
    display = vfray_pv.show_vfray(source, view, array, tf)
    for name, value in SETTINGS.items():
        setattr(display, name, value)
    pvs.SaveScreenshot(before, view, ImageResolution=[size, size])
    pvs.SaveState(state)
    print('saved %s and %s' % (state, before))
    vfray_pv.finish(False)

pvs.LoadState(state)
view = pvs.GetActiveView()
restored = pvs.FindSource('wavelet')
if restored is None or view is None:
    sys.exit('the state has no source named wavelet, or no view')
display = pvs.GetDisplayProperties(restored, view)
failed = False
if display.Representation != 'VF-Ray Volume':
    print('Representation: %r, not VF-Ray Volume' % display.Representation)
    failed = True
for name, value in SETTINGS.items():
    got = getattr(display, name)
    if got != value:
        print('%s: %r after loading, %r before saving' % (name, got, value))
        failed = True
after = os.path.join(out, 'stateLoaded.png')
pvs.SaveScreenshot(after, view, ImageResolution=list(view.ViewSize))
rmse, dmax = vfray_pv.difference(before, after)
print('%s: Representation %r, %s; image after loading vs before saving: RMSE %.3g, max %.3g'
      % (state, display.Representation,
         ', '.join('%s %r' % (n, getattr(display, n)) for n in SETTINGS), rmse, dmax))
# The same mapper, settings and camera: the same image, bit for bit.
vfray_pv.finish(failed or dmax != 0.0)
