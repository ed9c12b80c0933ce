"""pvbatch: runs the Python example of plugin/README.md (between its paraview.py markers) with the
build tree's plugin path, then checks that VF-Ray rendered something.
Usage: pvbatch test_readme.py plugin/README.md OUTDIR"""
import os
import re
import sys

readme, out = sys.argv[1], sys.argv[2]
text = open(readme).read()
block = re.search(r'<!-- paraview\.py: begin.*?```python\n(.*?)```\n<!-- paraview\.py: end -->',
                  text, re.S)
if not block:
    sys.exit('no paraview.py block in %s' % readme)
script = block.group(1)
# The build tree's plugin, in the folder of the ParaView it was built for (X.Y).
path = re.compile(r'build/lib/paraview-[0-9]+\.[0-9]+/plugins/VFRay/VFRay\.so')
if not path.search(script):
    sys.exit('the README example does not load %s' % path.pattern)
exec(compile(path.sub(os.environ['VFRAY_PLUGIN'], script), readme, 'exec'))

from paraview import simple as pvs  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402
import vfray_pv_images  # noqa: E402

png = os.path.join(out, 'readme.png')
pvs.SaveScreenshot(png, pvs.GetActiveView(), ImageResolution=[200, 200])
display = pvs.GetDisplayProperties()
display.UpdatePropertyInformation()
backend = display.GetProperty('VFRayActiveBackend').GetData()
image = vfray_pv_images.read_png(png)
background = image[0, 0]
covered = float((abs(image - background).max(axis=2) > 0.05).mean())
print('README example: representation %r, backend %s, %.0f%% of the image differs from the '
      'background' % (display.Representation, backend, 100 * covered))
# The Wavelet fills the middle of the default view.
vfray_pv.finish(display.Representation != 'VF-Ray Volume' or backend == 'none' or covered < 0.1)
