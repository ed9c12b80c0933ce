"""Scenes and checks shared by the ParaView tests of the VFRay plugin.

The scenes are those of the mapper's regression tests (Testing/Mapper/regression_scenes.h),
built with ParaView's own sources and filters, so a ParaView render must match the
mapper's baselines, which a test checks against the independent reference renderer.
Runs inside pvpython / pvbatch / paraview (paraview.simple).
"""
import json
import math
import os
import sys

from paraview import simple as pvs
from vfray_pv_images import difference, read_png  # noqa: F401  (for the tests)
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, vtkUnstructuredGrid
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.vtkRenderingCore import vtkCamera

BASELINES = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'Data', 'Baseline')


def plugin_path():
    """The plugin library the build tree made (VFRAY_PLUGIN, set by ctest)."""
    return os.environ['VFRAY_PLUGIN']


def color_by(display, array):
    """Colours `display` by the point array `array` with its colour and opacity maps, as
    ColorBy does, but without ColorBy's look at the data's range (the callers set the
    maps' ranges): in ParaView 6.1.1 that look aborts pvbatch --symmetric with
    MPI_ERR_TRUNCATE where the dataset's cells lie on one rank (plain Surface too)."""
    display.ColorArrayName = ['POINTS', array]
    display.LookupTable = pvs.GetColorTransferFunction(array)
    display.ScalarOpacityFunction = pvs.GetOpacityTransferFunction(array)


def rainbow(view_display, array, lo, hi, max_opacity, unit_distance):
    """vfray::rainbowTF: blue, green, red over [lo, hi] in RGB, opacity 0 to max_opacity."""
    lut = pvs.GetColorTransferFunction(array)
    lut.AutomaticRescaleRangeMode = 'Never'
    lut.ColorSpace = 'RGB'
    mid = 0.5 * (lo + hi)
    lut.RGBPoints = [lo, 0.2, 0.2, 1.0, mid, 0.2, 1.0, 0.2, hi, 1.0, 0.2, 0.2]
    pwf = pvs.GetOpacityTransferFunction(array)
    pwf.Points = [lo, 0.0, 0.5, 0.0, hi, max_opacity, 0.5, 0.0]
    view_display.ScalarOpacityUnitDistance = unit_distance


def orbit_camera(view, bounds, azimuth=30.0, elevation=20.0):
    """VTK's ResetCamera on the bounds of a square view (vtkRenderer::ResetCamera's
    arithmetic, operation for operation, so the camera is the same to the last bit as
    the mapper tests'), then azimuth and elevation. A vtkRenderer of its own would do it,
    but one outside ParaView's windows upsets the GL context at exit."""
    cam = vtkCamera()
    vn = cam.GetViewPlaneNormal()
    centre = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    w = [(bounds[2 * i + 1] - bounds[2 * i]) ** 2 for i in range(3)]
    radius = w[0] + w[1] + w[2]
    radius = 1.0 if radius == 0.0 else radius
    radius = math.sqrt(radius) * 0.5
    angle = math.radians(cam.GetViewAngle())
    distance = radius / math.sin(angle * 0.5)
    cam.SetFocalPoint(centre)
    cam.SetPosition([centre[i] + distance * vn[i] for i in range(3)])
    cam.SetParallelScale(radius)
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    view.CameraPosition = cam.GetPosition()
    view.CameraFocalPoint = cam.GetFocalPoint()
    view.CameraViewUp = cam.GetViewUp()
    view.CameraViewAngle = cam.GetViewAngle()
    view.CameraParallelScale = cam.GetParallelScale()


def new_view(size):
    """A render view that shows the volume alone on black, as the mapper tests render.
    Without FXAA, which ParaView applies to the image composited on several ranks (not
    on one): see plugin/README.md, "In parallel"."""
    view = pvs.CreateRenderView()
    view.ViewSize = [size, size]
    view.UseFXAA = 0
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    view.EnableRenderOnInteraction = 0
    return view


def wavelet():
    """The scene "Wavelet": ParaView's Wavelet (extent [-10, 10]^3), tetrahedralized."""
    src = pvs.Wavelet()
    return pvs.Tetrahedralize(registrationName='wavelet', Input=src), 'RTData', (37.0, 277.0, 0.7, 4.0), 200


def wavelet_volume():
    """The Wavelet of extent [-12, 12]^3 made piece by piece on the ranks that run it (as
    ParaView's Wavelet source is), tetrahedralized, coloured by RTData in "Cool to Warm"
    (show_cool_to_warm), 200x200."""
    src = pvs.Wavelet(WholeExtent=[-12, 12, -12, 12, -12, 12])
    tets = pvs.Tetrahedralize(registrationName='wavelet', Input=src)
    tets.UpdatePipeline()
    lo, hi = tets.PointData['RTData'].GetRange()
    return tets, 'RTData', (lo, hi, 0.8, 3.0), 200


def show_cool_to_warm(source, view, array, tf, backend='OpenMP'):
    """Shows `source` in `view` as "VF-Ray Volume" in the preset "Cool to Warm" over
    [lo, hi], opacity 0 to max_opacity, seen from (38, 27, 52) towards the origin."""
    lo, hi, max_opacity, unit_distance = tf
    display = pvs.Show(source, view)
    color_by(display, array)
    display.Representation = 'VF-Ray Volume'
    display.VFRayBackend = backend
    lut = pvs.GetColorTransferFunction(array)
    lut.ApplyPreset('Cool to Warm', True)
    lut.AutomaticRescaleRangeMode = 'Never'
    lut.RescaleTransferFunction(lo, hi)
    pwf = pvs.GetOpacityTransferFunction(array)
    pwf.Points = [lo, 0.0, 0.5, 0.0, hi, max_opacity, 0.5, 0.0]
    display.ScalarOpacityUnitDistance = unit_distance
    view.CameraPosition = [38.0, 27.0, 52.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = 30.0
    return display


def blunt_fin(folder):
    """The scene "BluntFin": PLOT3D density, tetrahedralized, 256x256; None without data."""
    xyz = os.path.join(folder, 'bluntfinxyz.bin')
    q = os.path.join(folder, 'bluntfinq.bin')
    if not (os.path.exists(xyz) and os.path.exists(q)):
        return None
    reader = pvs.PLOT3DReader(registrationName='bluntfin', FileName=xyz, QFileName=[q])
    # Tetrahedralized as a structured grid (as the mapper tests do), then one grid;
    # MergeBlocks must not merge points, or the grid's collapsed cells would become tets
    # that repeat a point, which the mapper rejects.
    tets = pvs.Tetrahedralize(Input=reader)
    merged = pvs.MergeBlocks(Input=tets, MergePoints=0)
    merged.UpdatePipeline()
    lo, hi = merged.PointData['Density'].GetRange()
    return merged, 'Density', (lo, hi, 0.6, 0.5), 256


def c_shell(n):
    """The non-convex C-shaped shell of the default scene (vfray::defaultSceneMesh,
    vfray::cShell), coarse: n x 4n x n hexahedra, tetrahedralized by ParaView, its point
    array 'f' the default scene's field; rainbow, opacity 0.6, unit distance 0.2 (as
    make demo), 512x512. In parallel the whole grid is made on rank 0 and the other
    ranks hold none, as a reader of one file gives it (PVTrivialProducer: a
    ProgrammableSource would run ParaView's script preamble in the caller's globals)."""
    nx, ny, nz = n, 4 * n, n
    points, values = vtkPoints(), vtkFloatArray()
    values.SetName('f')
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                x, y, z = i / nx, j / ny, k / nz
                r, theta = 0.5 + 0.5 * x, 1.5 * math.pi * y
                points.InsertNextPoint(r * math.cos(theta), r * math.sin(theta), z - 0.5)
                values.InsertNextValue(
                    math.sin(4.0 * x + 1.0) * math.cos(3.0 * y) * math.cos(2.5 * z) + 0.6 * z)
    lo, hi = values.GetRange()
    grid = vtkUnstructuredGrid()
    controller = vtkMultiProcessController.GetGlobalController()
    if not controller or controller.GetLocalProcessId() == 0:
        grid.SetPoints(points)
        grid.GetPointData().SetScalars(values)

        def index(i, j, k):
            return i + (nx + 1) * (j + (ny + 1) * k)
        grid.Allocate(nx * ny * nz)
        for k in range(nz):
            for j in range(ny):
                for i in range(nx):
                    grid.InsertNextCell(VTK_HEXAHEDRON, 8, [
                        index(i, j, k), index(i + 1, j, k), index(i + 1, j + 1, k),
                        index(i, j + 1, k), index(i, j, k + 1), index(i + 1, j, k + 1),
                        index(i + 1, j + 1, k + 1), index(i, j + 1, k + 1)])
    producer = pvs.PVTrivialProducer(registrationName='cshell')
    producer.GetClientSideObject().SetOutput(grid)
    tets = pvs.Tetrahedralize(Input=producer)
    tets.UpdatePipeline()
    return tets, 'f', (lo, hi, 0.6, 0.2), 512


def crushed_shell(folder, array='von_mises'):
    """The crushed shell of the mapper's tangled test (Testing/Mapper/crushed_shell.h) as
    its fixture writes it into `folder` (write_crushed_shell): the hexahedra read from
    crushed_shell.vtu and tetrahedralized by ParaView, coloured by the point array
    `array` ('von_mises' or 'linear') with the rainbow and size of crushed_shell.json;
    also that JSON, whose views name their reference images. In parallel rank 0 reads
    the whole grid and the other ranks none."""
    with open(os.path.join(folder, 'crushed_shell.json')) as f:
        info = json.load(f)
    reader = pvs.XMLUnstructuredGridReader(
        registrationName='crushed_shell', FileName=[os.path.join(folder, 'crushed_shell.vtu')])
    tets = pvs.Tetrahedralize(Input=reader)
    tets.UpdatePipeline()
    lo, hi = info['arrays'][array]
    return (tets, array, (lo, hi, info['opacity'], info['unit_distance']), info['size']), info


def plot3d(folder):
    """Blunt Fin as the PLOT3D reader gives it (a multiblock of one structured grid),
    with the array, transfer function and size of the scene "BluntFin"; None without
    data."""
    xyz = os.path.join(folder, 'bluntfinxyz.bin')
    q = os.path.join(folder, 'bluntfinq.bin')
    if not (os.path.exists(xyz) and os.path.exists(q)):
        return None
    reader = pvs.PLOT3DReader(registrationName='bluntfin.plot3d', FileName=xyz, QFileName=[q])
    reader.UpdatePipeline()
    lo, hi = reader.PointData['Density'].GetRange()
    return reader, 'Density', (lo, hi, 0.6, 0.5), 256


def show_vfray(source, view, array, tf, backend='OpenMP'):
    """Shows `source` in `view` as "VF-Ray Volume", coloured by a point array."""
    display = pvs.Show(source, view)
    color_by(display, array)
    display.Representation = 'VF-Ray Volume'
    display.VFRayBackend = backend
    rainbow(display, array, *tf)
    orbit_camera(view, source.GetDataInformation().GetBounds())
    return display


def close_views():
    """Deletes the views: pvbatch leaving with a view still alive trips an X error
    (GLXBadContext) on the way out."""
    for view in list(pvs.GetViews()):
        pvs.Delete(view)


def finish(failed):
    """Exits with the test's status, views closed first."""
    close_views()
    sys.stdout.flush()
    sys.exit(1 if failed else 0)
