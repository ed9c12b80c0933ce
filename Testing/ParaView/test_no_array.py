"""pvbatch: "VF-Ray Volume" chosen on data shown with Solid Color (no colouring array)
draws nothing and says what to do, once; coloured by an array, it draws. Usage: pvbatch
test_no_array.py OUTDIR."""
import os
import sys

from paraview import simple as pvs
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

out = sys.argv[1]
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())

source, array, tf, size = vfray_pv.wavelet()
view = vfray_pv.new_view(size)
display = pvs.Show(source, view)
pvs.ColorBy(display, None)
display.Representation = 'VF-Ray Volume'
# The representation's warnings, as events of its VTK object (builtin session).
warnings = []
vfray_repr = display.GetClientSideObject().GetActiveRepresentation()
assert vfray_repr.IsA('vtkVFRayVolumeRepresentation'), vfray_repr.GetClassName()


@calldata_type(VTK_STRING)
def on_warning(obj, event, text):
    warnings.append(text)


vfray_repr.AddObserver(vtkCommand.WarningEvent, on_warning)
display.VFRayBackend = 'OpenMP'
vfray_pv.orbit_camera(view, source.GetDataInformation().GetBounds())
images = {}
for name in ('solid', 'solid-again', 'coloured'):
    if name == 'coloured':
        pvs.ColorBy(display, ('POINTS', array))
        vfray_pv.rainbow(display, array, *tf)
    pvs.Render(view)
    png = os.path.join(out, 'noArray-%s.png' % name)
    pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
    images[name] = png

warning = 'VF-Ray Volume has no array to draw: colour the data by a point or cell array'
count = sum(warning in w for w in warnings)
black = vfray_pv.read_png(images["solid"]).max()
drawn = vfray_pv.read_png(images["coloured"]).max()
print('Solid Color: brightest pixel %g, %d warning(s); coloured by %s: brightest pixel %g'
      % (black, count, array, drawn))
failed = black != 0 or count != 1 or drawn < 0.2
if count != 1:
    print('warnings: %r' % warnings)
vfray_pv.finish(failed)
