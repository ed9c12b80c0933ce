"""Regression images of vtkVFRayMapper from Python, against the same baselines as the C++
TestVFRayMapperRegression (Testing/Data/Baseline/TestVFRayMapper<scene>.png), which
test_baselines checks against the reference renderer.

    xvfb-run -a /usr/bin/python3 test_regression.py SCENE BASELINE_DIR TEMP_DIR

SCENE: Wavelet or WaveletSphere, set up as regression_scenes.h does. The window is
compared with vtkmodules.test.Testing.compareImage (VTK's thresholded comparison) and,
since that passes clearly different images, also by RMSE over RGB against the baseline.
"""
import os
import sys

import numpy as np

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL render window)
from vtkmodules.test import Testing
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkRenderingCore import (vtkActor, vtkColorTransferFunction,
                                         vtkPolyDataMapper, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)

from vfray import vtkVFRayMapper


def scene(name):
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-10, 10, -10, 10, -10, 10)
    tets = vtkDataSetTriangleFilter()
    tets.SetInputConnection(src.GetOutputPort())
    tets.TetrahedraOnlyOn()

    # vfray::rainbowTF(37, 277, 0.7, 4)
    color = vtkColorTransferFunction()
    color.AddRGBPoint(37.0, 0.2, 0.2, 1.0)
    color.AddRGBPoint(157.0, 0.2, 1.0, 0.2)
    color.AddRGBPoint(277.0, 1.0, 0.2, 0.2)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(37.0, 0.0)
    opacity.AddPoint(277.0, 0.7)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(4.0)
    prop.SetInterpolationTypeToLinear()

    mapper = vtkVFRayMapper()
    mapper.SetInputConnection(tets.GetOutputPort())
    mapper.AutoAdjustSampleDistancesOff()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetMultiSamples(0)
    win.SetSize(200, 200)
    win.AddRenderer(ren)

    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Azimuth(30.0)
    cam.Elevation(20.0)
    ren.ResetCameraClippingRange()
    cam.OrthogonalizeViewUp()
    keep = [src, tets, color, opacity, prop]
    if name == "WaveletSphere":
        sphere = vtkSphereSource()
        sphere.SetCenter(3.0, -2.0, -3.0)
        sphere.SetRadius(8.0)
        sphere.SetThetaResolution(96)
        sphere.SetPhiResolution(96)
        pm = vtkPolyDataMapper()
        pm.SetInputConnection(sphere.GetOutputPort())
        actor = vtkActor()
        actor.SetMapper(pm)
        actor.GetProperty().SetColor(0.8, 0.8, 0.8)
        actor.GetProperty().LightingOff()
        ren.AddActor(actor)
        keep += [sphere, pm, actor]
    elif name != "Wavelet":
        raise SystemExit(f"unknown scene {name!r}")
    ren.ResetCameraClippingRange()
    return win, mapper, keep


def rgb(image):
    a = vtk_to_numpy(image.GetPointData().GetScalars())
    return a[:, :3].astype(np.float64) / 255.0


def main():
    name, baseline_dir, temp_dir = sys.argv[1:4]
    baseline = os.path.join(baseline_dir, f"TestVFRayMapper{name}.png")
    if not os.path.isfile(baseline):
        raise SystemExit(f"no baseline {baseline}")
    win, mapper, _ = scene(name)
    win.Render()
    if mapper.GetActiveBackend() != vtkVFRayMapper.OpenMP:
        raise SystemExit(f"the mapper did not render (active backend {mapper.GetActiveBackend()})")

    Testing.VTK_TEMP_DIR = temp_dir
    Testing.compareImage(win, baseline, threshold=0.15)  # raises on failure

    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.SetInputBufferTypeToRGB()
    grab.Update()
    png = vtkPNGReader()
    png.SetFileName(baseline)
    png.Update()
    mine, base = rgb(grab.GetOutput()), rgb(png.GetOutput())
    if mine.shape != base.shape:
        raise SystemExit(f"window {mine.shape} and baseline {base.shape} differ in size")
    rmse = float(np.sqrt(np.mean((mine - base) ** 2)))
    print(f"{name}: window vs baseline RMSE(RGB) {rmse:.3g}, max {np.abs(mine - base).max():.3g}")
    # As the C++ test: within about a quarter of an 8-bit step.
    return 0 if rmse <= 1e-3 else 1


if __name__ == "__main__":
    sys.exit(main())
