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


def icet_order(regions, eye):
    """The ranks front to back as IceT blends them in ParaView 5.11 (measured): the k-d
    tree of their regions, each set of regions parted by the plane of the highest axis
    (z, then y, then x) that parts them, the side of the eye first. One of the orders
    region_order allows."""
    def order(ranks):
        if len(ranks) == 1:
            return list(ranks)
        for axis in (2, 1, 0):
            lo, hi = 2 * axis, 2 * axis + 1
            for plane in sorted(set(regions[r][hi] for r in ranks)):
                below = [r for r in ranks if regions[r][hi] <= plane]
                above = [r for r in ranks if regions[r][lo] >= plane]
                if below and above and len(below) + len(above) == len(ranks):
                    first, second = (below, above) if eye[axis] < plane else (above, below)
                    return order(first) + order(second)
        raise RuntimeError('regions %s are parted by no plane' % ranks)
    return order(list(range(len(regions))))


def composite(images, order):
    """Premultiplied float RGBA images blended front to back in `order`, in float64."""
    result = numpy.zeros(images[0].shape, numpy.float64)
    for rank in order:
        result += (1.0 - result[:, :, 3:4]) * images[rank]
    return result


def composite_8bit(images, order, truncate=True):
    """What IceT makes of the same images in ParaView 5.11: each rounded to 8 bits, as the
    rank's framebuffer holds it, then blended in integers with IceT's ICET_BLEND_UBYTE
    (back * (255 - front alpha) / 255, truncated, + front) in `order` (icet_order), each
    image over its neighbour in pairs, then the pairs' results so, up to one (how its
    radix-k blends up to 8 ranks: where three or more images overlap, another grouping
    truncates at other places). RGB, 0 to 255. truncate=False: the same 8-bit images
    blended exactly, front to back, then rounded, to tell the truncation's share."""
    rounded = [numpy.floor(numpy.clip(image, 0.0, 1.0) * 255.0 + 0.5).astype(numpy.int64)
               for image in images]
    if truncate:
        layers = [rounded[rank] for rank in order]
        while len(layers) > 1:
            layers = [layers[i + 1] * (255 - layers[i][:, :, 3:4]) // 255 + layers[i]
                      if i + 1 < len(layers) else layers[i] for i in range(0, len(layers), 2)]
        return layers[0][:, :, :3]
    result = rounded[order[0]].astype(numpy.float64)
    for rank in order[1:]:
        result = rounded[rank] * (255.0 - result[:, :, 3:4]) / 255.0 + result
    return numpy.floor(result[:, :, :3] + 0.5).astype(numpy.int64)
