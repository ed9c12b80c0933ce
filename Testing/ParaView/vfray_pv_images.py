"""Image comparisons of the ParaView tests: PNGs as float RGB arrays (numpy, VTK's PNG
reader), and the ranks' images of a distributed render composited as ParaView does,
without paraview.simple, so plain Python drivers can use them too."""
import functools

import numpy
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


def read_png_bytes(path):
    """A PNG's RGB as integers 0 to 255 (rows, columns, RGB), row 0 at the bottom."""
    return (read_png(path) * 255.0 + 0.5).astype(int)


def region_order(regions, eye):
    """The ranks front to back as seen from `eye`: their regions of ordered compositing,
    boxes of a k-d tree (xmin, xmax, ymin, ymax, zmin, zmax), each pair apart along an
    axis, where the one on the eye's side is in front (how IceT is told to blend)."""
    def compare(a, b):
        for axis in range(3):
            lo, hi = 2 * axis, 2 * axis + 1
            if regions[a][hi] <= regions[b][lo]:
                return -1 if eye[axis] < regions[a][hi] else 1
            if regions[b][hi] <= regions[a][lo]:
                return 1 if eye[axis] < regions[b][hi] else -1
        raise RuntimeError('regions %d and %d overlap' % (a, b))
    return sorted(range(len(regions)), key=functools.cmp_to_key(compare))


def composite(images, order):
    """Premultiplied float RGBA images blended front to back in `order`, in float64."""
    result = numpy.zeros(images[0].shape, numpy.float64)
    for rank in order:
        result += (1.0 - result[:, :, 3:4]) * images[rank]
    return result


def composite_8bit(images, order, truncate=True):
    """What IceT makes of the same images in ParaView 5.11: each rounded to 8 bits, as the
    rank's framebuffer holds it, then blended front to back in integers with IceT's
    ICET_BLEND_UBYTE (back * (255 - front alpha) / 255, truncated, + front). RGB, 0 to 255.
    IceT groups the blends its own way (radix-k), which truncates at other places: the same
    to within one 8-bit step (measured). truncate=False: the same 8-bit images blended
    exactly, then rounded, to tell the truncation's share."""
    rounded = [numpy.floor(numpy.clip(image, 0.0, 1.0) * 255.0 + 0.5).astype(numpy.int64)
               for image in images]
    if truncate:
        result = rounded[order[0]].copy()
        for rank in order[1:]:
            result = rounded[rank] * (255 - result[:, :, 3:4]) // 255 + result
        return result[:, :, :3]
    result = rounded[order[0]].astype(numpy.float64)
    for rank in order[1:]:
        result = rounded[rank] * (255.0 - result[:, :, 3:4]) / 255.0 + result
    return numpy.floor(result[:, :, :3] + 0.5).astype(numpy.int64)
