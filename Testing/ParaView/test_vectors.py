"""pvbatch: "VF-Ray Volume" on a grid of voxels (hexahedra) coloured by a 3-component point array,
by Magnitude (ParaView's default for vectors) and by one component (Y), draws what it
draws of a one-component array holding that magnitude or component (made here by
ParaView's Calculator); and the magnitude and the component draw otherwise. Usage:
pvbatch test_vectors.py OUTDIR."""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

out = sys.argv[1]
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())

# The Wavelet's image data as an unstructured grid of voxels, with the vector
# v = (RTData, 150 + 8 x, 100 - 1.5 y z) at its points.
wavelet = pvs.Wavelet(WholeExtent=[-6, 6, -6, 6, -6, 6])
hexes = pvs.AppendDatasets(Input=wavelet)
vec = pvs.Calculator(Input=hexes, ResultArrayName='v', Function='RTData*iHat + (150+8*coordsX)*jHat + '
                     '(100-1.5*coordsY*coordsZ)*kHat')
mag = pvs.Calculator(Input=vec, ResultArrayName='vmag', Function='mag(v)')
both = pvs.Calculator(Input=mag, ResultArrayName='vy', Function='v_Y')
both.UpdatePipeline()
size = 128


def render(array, component, tag):
    """VF-Ray Volume coloured by `array` (component: 'Magnitude', 'Y' or None), the colour
    map and opacity over that colouring's range; the PNG's path."""
    view = vfray_pv.new_view(size)
    display = pvs.Show(both, view)
    pvs.ColorBy(display, ('POINTS', array, component) if component else ('POINTS', array))
    display.Representation = 'VF-Ray Volume'
    display.VFRayBackend = 'OpenMP'
    info = both.PointData[array]
    k = {'Magnitude': -1, 'Y': 1, None: 0}[component]
    lo, hi = info.GetRange(k)
    vfray_pv.rainbow(display, array, lo, hi, 0.8, 3.0)
    vfray_pv.orbit_camera(view, both.GetDataInformation().GetBounds())
    pvs.Render(view)
    png = os.path.join(out, 'vectors-%s.png' % tag)
    pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
    pvs.Delete(display)
    pvs.Delete(view)
    return png


failed = False
cells = both.GetDataInformation().DataInformation.GetDataSetTypeAsString()
images = {}
for tag, array, component in (('magnitude', 'v', 'Magnitude'), ('vmag', 'vmag', None),
                              ('y', 'v', 'Y'), ('vy', 'vy', None)):
    images[tag] = render(array, component, tag)
drawn = vfray_pv.read_png(images['magnitude']).max()
for vector, scalar in (('magnitude', 'vmag'), ('y', 'vy')):
    rmse, dmax = vfray_pv.difference(images[vector], images[scalar])
    ok = rmse <= 2e-3
    failed = failed or not ok
    print('%s (%s) coloured by v %s vs by %s: RMSE %.3g, max %.3g (%s)'
          % (cells, both.GetDataInformation().GetNumberOfCells(), vector, scalar, rmse, dmax,
             'ok' if ok else 'FAILED'))
apart, _ = vfray_pv.difference(images['magnitude'], images['y'])
print('magnitude vs Y: RMSE %.3g (they should differ); brightest pixel %.3f' % (apart, drawn))
failed = failed or apart < 0.01 or drawn < 0.2
vfray_pv.finish(failed)
