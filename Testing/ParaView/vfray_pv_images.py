"""Image comparisons of the ParaView tests: PNGs as float RGB arrays (numpy, VTK's PNG
reader), without paraview.simple, so plain Python drivers can use them too."""
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy


def read_png(path):
    """A PNG as a float array (rows, columns, RGB) in [0, 1], row 0 at the bottom."""
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars())
    return pixels.reshape(h, w, -1)[:, :, :3].astype(float) / 255.0


def difference(a_path, b_path):
    """RMSE and max of the RGB difference of two PNGs of the same size."""
    a, b = read_png(a_path), read_png(b_path)
    if a.shape != b.shape:
        raise RuntimeError('%s is %s, %s is %s' % (a_path, a.shape, b_path, b.shape))
    d = a - b
    return float((d * d).mean() ** 0.5), float(abs(d).max())
