"""`from vfray import vtkVFRayMapper` beside vtkmodules, and one small render through it."""
import sys

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL render window)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import vtkUnstructuredGridVolumeMapper

from vfray import vtkVFRayMapper


def main():
    m = vtkVFRayMapper()
    assert isinstance(m, vtkUnstructuredGridVolumeMapper), type(m).__mro__
    assert m.GetBackend() == vtkVFRayMapper.Auto
    assert m.GetActiveBackend() == -1
    assert m.GetIntegrationMode() == vtkVFRayMapper.IntegrationExact
    m.SetIntegrationModeToPsiTable()
    assert m.GetIntegrationModeAsString(m.GetIntegrationMode()) == "PsiTable"
    # Every mode and backend the library has, by number, as ParaView sets them.
    modes = [m.GetIntegrationModeAsString(i) for i in range(m.GetNumberOfIntegrationModes())]
    assert modes[m.IntegrationPsiTable] == "PsiTable" and m.GetIntegrationModeMaxValue() == len(modes) - 1, modes
    backends = [m.GetBackendAsString(i) for i in range(m.GetNumberOfBackends())]
    assert backends[m.OpenMP] == "OpenMP" and m.GetBackendMaxValue() == len(backends) - 1, backends
    m.SetIntegrationMode(vtkVFRayMapper.IntegrationExact)

    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-6, 6, -6, 6, -6, 6)
    tets = vtkDataSetTriangleFilter()
    tets.SetInputConnection(src.GetOutputPort())
    m.SetInputConnection(tets.GetOutputPort())
    color = vtkColorTransferFunction()
    color.AddRGBPoint(37.0, 0.0, 0.0, 1.0)
    color.AddRGBPoint(277.0, 1.0, 0.0, 0.0)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(37.0, 0.0)
    opacity.AddPoint(277.0, 0.8)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(2.0)
    vol = vtkVolume()
    vol.SetMapper(m)
    vol.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(vol)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(ren)
    win.SetSize(64, 64)
    ren.ResetCamera()
    win.Render()

    assert m.GetActiveBackend() == vtkVFRayMapper.OpenMP, m.GetActiveBackend()
    assert m.GetNumberOfLayoutBuilds() == 1
    assert m.GetNumberOfTets() == tets.GetOutput().GetNumberOfCells()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    pixels = grab.GetOutput().GetPointData().GetScalars()
    red = max(pixels.GetTuple(i)[0] for i in range(pixels.GetNumberOfTuples()))
    assert red > 50, "nothing drawn (max red %d)" % red
    print("vfray import and render OK: %d tets, %.2f bytes/tet, %.1f ms"
          % (m.GetNumberOfTets(), m.GetBytesPerTet(), m.GetLastRenderTimeMs()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
