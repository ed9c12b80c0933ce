"""vfray.pyvista with the PyVista release the platform's VTK supports: 0.49 where VTK is
9.3.1 or later (and not 9.4.0 or 9.4.1, which it refuses), else 0.44, the last for older
VTK (installed from the package index into a folder of the build tree on first run,
over the platform's VTK; skipped, exit 77, where that fails): add_volume on the
tetrahedralized wavelet, with PyVista's colour map, opacity and colour limits, draws
what a plain VTK scene of vtkVFRayMapper draws with PyVista's transfer functions moved
back to the data's scalars; the naive swap (the original grid under PyVista's
functions) does not; an image volume and a MultiBlock are converted first; the README's
example (between its pyvista.py markers) runs as written, off screen.
Usage: python3 test_pyvista.py SITE_DIR README."""
import importlib
import os
import subprocess
import sys

import numpy as np
from vtkmodules.vtkCommonCore import vtkVersion

site, readme = sys.argv[1], sys.argv[2]
vtk = (vtkVersion.GetVTKMajorVersion(), vtkVersion.GetVTKMinorVersion(), vtkVersion.GetVTKBuildVersion())
if vtk >= (9, 3, 1) and not (vtk[:2] == (9, 4) and vtk[2] < 2):
    PACKAGES = ["pyvista==0.49.3", "pyvista-validation==0.2.2", "scooby==0.12.1", "pooch==1.9.0",
                "platformdirs==4.16.0", "typing_extensions==4.16.0"]
else:
    PACKAGES = ["pyvista==0.44.2", "scooby==0.12.1", "pooch==1.9.0", "platformdirs==4.15.1",
                "typing_extensions==4.12.2"]
# One folder per release, so that a build tree never mixes them.
site = os.path.join(site, PACKAGES[0].replace("==", "-"))
sys.path.insert(0, site)
try:
    import pyvista as pv
except ImportError:
    pip = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", site]
                         + PACKAGES, capture_output=True, text=True)
    if pip.returncode != 0:
        print("PyVista could not be installed (%s): skipped\n%s" % (" ".join(PACKAGES), pip.stderr[-2000:]))
        sys.exit(77)
    importlib.invalidate_caches()  # the folder did not exist when first looked in
    import pyvista as pv

from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,  # noqa: E402
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)

import vfray  # noqa: E402
from vfray.pyvista import add_volume, use_vfray  # noqa: E402

SIZE = 160
print("PyVista %s, VTK %s" % (pv.__version__, pv.vtk_version_info))


def plotter():
    p = pv.Plotter(off_screen=True, window_size=[SIZE, SIZE])
    p.background_color = "black"
    return p


def screenshot(p):
    p.camera_position = "iso"
    p.camera.azimuth = 30.0
    p.camera.elevation = 20.0
    p.reset_camera_clipping_range()
    return p.screenshot(return_img=True).astype(float)[:, :, :3] / 255.0


def rmse(a, b):
    return float(np.sqrt(((a - b) ** 2).mean())), float(np.abs(a - b).max())


def rescales(prop, n):
    """Whether PyVista put its transfer functions at the colour table's indices 0..n-1
    and rescaled the scalars to them, as 0.44 does; 0.49 keeps both at the data's values."""
    lo_c, hi_c = prop.GetRGBTransferFunction(0).GetRange()
    return lo_c == 0.0 and hi_c == n - 1


def data_space_property(prop, lo, hi, n):
    """PyVista's transfer functions at the data's scalars: where PyVista rescales
    (rescales()), index k is lo + k (hi - lo) / (n - 1); else they are there already."""
    if rescales(prop, n):
        to_data = lambda k: lo + k * (hi - lo) / (n - 1)  # noqa: E731
    else:
        to_data = lambda k: k  # noqa: E731
    color, opacity = vtkColorTransferFunction(), vtkPiecewiseFunction()
    src_c, src_o = prop.GetRGBTransferFunction(0), prop.GetScalarOpacity(0)
    node = [0.0] * 6
    for i in range(src_c.GetSize()):
        src_c.GetNodeValue(i, node)
        color.AddRGBPoint(to_data(node[0]), node[1], node[2], node[3])
    node = [0.0] * 4
    for i in range(src_o.GetSize()):
        src_o.GetNodeValue(i, node)
        opacity.AddPoint(to_data(node[0]), node[1])
    p = vtkVolumeProperty()
    p.SetColor(color)
    p.SetScalarOpacity(opacity)
    p.SetScalarOpacityUnitDistance(prop.GetScalarOpacityUnitDistance())
    p.SetInterpolationTypeToLinear()
    return p


def vtk_image(grid, prop, camera):
    """The same volume in a plain VTK scene of vtkVFRayMapper, at PyVista's camera."""
    mapper = vfray.vtkVFRayMapper()
    mapper.SetInputData(grid)
    mapper.AutoAdjustSampleDistancesOff()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    renderer.GetActiveCamera().DeepCopy(camera)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(SIZE, SIZE)
    window.AddRenderer(renderer)
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    image = grab.GetOutput()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(SIZE, SIZE, -1)[::-1, :, :3]
    return pixels.astype(float) / 255.0


failed = False
grid = pv.Wavelet().cast_to_unstructured_grid().triangulate()
lo, hi = grid["RTData"].min(), grid["RTData"].max()
kwargs = dict(scalars="RTData", cmap="viridis", opacity="linear", opacity_unit_distance=4.0,
              show_scalar_bar=False)

p = plotter()
actor = add_volume(p, grid, **kwargs)
m = actor.GetMapper()
m.AutoAdjustSampleDistancesOff()
ours = screenshot(p)
expected = vtk_image(grid, data_space_property(actor.GetProperty(), lo, hi, 256), p.camera)
e = rmse(ours, expected)
drew = ours.max()
backend = vfray.vtkVFRayMapper.GetBackendAsString(m.GetActiveBackend())
print("add_volume: drawn by %s (%s), brightest %.3f; against the plain VTK scene: RMSE %.3g, max %.3g"
      % (m.GetClassName(), backend, drew, *e))
# Two VF-Ray images of one volume; PyVista's rescaled float scalars round otherwise, a
# step of 8 bits at a few pixels at most.
if not (m.IsA("vtkVFRayMapper") and drew > 0.2 and e[0] <= 2e-3 and e[1] <= 2.0 / 255 + 1e-9):
    failed = True

# The naive swap: VF-Ray on the original grid under PyVista's functions.
p2 = plotter()
naive = p2.add_volume(grid, **kwargs)
swapped = vfray.vtkVFRayMapper()
swapped.SetInputData(grid)
swapped.AutoAdjustSampleDistancesOff()
naive.SetMapper(swapped)
n = rmse(screenshot(p2), expected)
# Where PyVista rescales the scalars, the original grid's values miss its functions;
# where it does not, the naive swap is right too.
if rescales(actor.GetProperty(), 256):
    print("naive swap onto the original grid: RMSE %.3g against the plain VTK scene (should be far)" % n[0])
    failed = failed or n[0] < 0.02
else:
    print("naive swap onto the original grid: RMSE %.3g against the plain VTK scene (PyVista keeps the "
          "scalars: should be near)" % n[0])
    failed = failed or n[0] > 2e-3

# use_vfray on what Plotter.add_volume returned (PyVista's own mapper first).
p3 = plotter()
own = p3.add_volume(grid, **kwargs)
use_vfray(own).AutoAdjustSampleDistancesOff()
u = rmse(screenshot(p3), ours)
print("use_vfray on add_volume's actor: RMSE %.3g against add_volume's image" % u[0])
failed = failed or u[0] != 0.0

# An image volume and a MultiBlock of two halves: converted, drawn as one volume.
image = pv.Wavelet()
p4 = plotter()
img_actor = add_volume(p4, image, **kwargs)
img_actor.GetMapper().AutoAdjustSampleDistancesOff()
i = rmse(screenshot(p4), ours)
blocks = pv.MultiBlock([grid.extract_cells(np.arange(grid.n_cells // 2)),
                        grid.extract_cells(np.arange(grid.n_cells // 2, grid.n_cells))])
p5 = plotter()
mb_actor = add_volume(p5, blocks, **kwargs)
mb_actor.GetMapper().AutoAdjustSampleDistancesOff()
b = rmse(screenshot(p5), ours)
print("ImageData: RMSE %.3g; MultiBlock of two halves: RMSE %.3g (against the unstructured grid's image)"
      % (i[0], b[0]))
# The image is split into tets by PyVista alike; the halves merge into the same cells.
failed = failed or i[0] > 2e-3 or b[0] > 2e-3

sphere = pv.Sphere()
sphere["RTData"] = sphere.points[:, 0]
for bad, what in ((sphere, "a surface"),):
    try:
        add_volume(plotter(), bad, **kwargs)
        print("%s was accepted" % what)
        failed = True
    except TypeError as err:
        print("%s refused: %s" % (what, err))
# The README's example as written; pyvista.OFF_SCREEN makes its show() render off screen.
text = open(readme).read()
begin = text.find("<!-- pyvista.py: begin")
block = text[text.find("```python", begin) + len("```python"):text.find("```", text.find("```python", begin) + 9)]
if begin < 0 or "add_volume" not in block:
    print("no pyvista.py example in %s" % readme)
    failed = True
else:
    pv.OFF_SCREEN = True
    scope = {}
    exec(compile(block, readme + " (pyvista.py)", "exec"), scope)
    example = scope["actor"].GetMapper()
    print("README example: drawn by %s (%s), %d tets" % (example.GetClassName(), vfray.vtkVFRayMapper.GetBackendAsString(
        example.GetActiveBackend()), example.GetNumberOfTets()))
    failed = failed or not example.IsA("vtkVFRayMapper") or example.GetNumberOfTets() == 0
sys.exit(1 if failed else 0)
