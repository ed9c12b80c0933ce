"""Run by the paraview client (the Python shell's Run Script) in gui_select_vfray.xml:
the Wavelet scene of the mapper's regression test, shown as ParaView's own "Volume" in
the GUI's render view, with the baseline's colour map, opacity and camera. The XML test
then switches the display to "VF-Ray Volume".

With VFRAY_GUI_SOLID_COLOR=1 the display is a surface in Solid Color instead, and only
the colour map and opacity of RTData are set up: switching to VF-Ray Volume must pick
RTData itself (plugin/Client/pqVFRayArrayPicker), as Volume would, or the view stays
empty."""
import os
import sys

from paraview import simple as pvs

# The GUI runs this script without __file__: ctest says where the tests are.
sys.path.insert(0, os.environ['VFRAY_PARAVIEW_TESTS'])
import vfray_pv  # noqa: E402

source, array, tf, size = vfray_pv.wavelet()
view = pvs.GetActiveViewOrCreate('RenderView')
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
display = pvs.Show(source, view)
if os.environ.get('VFRAY_GUI_SOLID_COLOR') == '1':
    pvs.ColorBy(display, None)
    display.Representation = 'Surface'
else:
    pvs.ColorBy(display, ('POINTS', array))
    display.SetScalarBarVisibility(view, False)
    display.Representation = 'Volume'
vfray_pv.rainbow(display, array, *tf)
vfray_pv.orbit_camera(view, source.GetDataInformation().GetBounds())
pvs.SetActiveSource(source)
pvs.Render(view)
