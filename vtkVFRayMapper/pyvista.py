"""VF-Ray in PyVista (0.49 on VTK 9.3.1 or later; 0.44, the last release that imports
with VTK 9.2).

    import pyvista as pv
    from vfray.pyvista import add_volume

    plotter = pv.Plotter()
    actor = add_volume(plotter, grid, scalars="density", cmap="viridis", opacity="linear")
    plotter.show()

``add_volume`` takes ``Plotter.add_volume``'s arguments and gives the image VF-Ray draws
of the volume PyVista builds. PyVista forces its own unstructured-grid mapper on such a
grid, and 0.44 also rescales the scalars to the colour table's indices (0 to
n_colors - 1) and puts its transfer functions in those indices: a mapper swapped onto the
actor with the original grid as input reads the wrong values and draws black. So the
VF-Ray mapper takes PyVista's own copy of the data (tetrahedralized, cell data moved to
the points, scalars rescaled where PyVista does), which its transfer functions were made
for.
"""
from vtkmodules.vtkRenderingCore import vtkVolume
from vtkmodules.vtkRenderingVolume import vtkUnstructuredGridVolumeMapper

from .vtkVFRay import vtkVFRayMapper

__all__ = ["add_volume", "use_vfray"]


def use_vfray(actor):
    """Replaces the mapper of a volume that ``Plotter.add_volume`` returned (drawn by
    PyVista's unstructured-grid mapper) with a vtkVFRayMapper drawing the same data and
    scalars. Returns the new mapper, for its settings (SetBackend, SetIntegrationMode,
    ...). Raises TypeError for anything else: an image volume (add_volume converts it
    first), or a list of volumes (a MultiBlock: add_volume merges its blocks)."""
    if not isinstance(actor, vtkVolume):
        raise TypeError("use_vfray takes the vtkVolume Plotter.add_volume returns, not %s (a MultiBlock gives "
                        "one per block: use vfray.pyvista.add_volume, which merges them)" % type(actor).__name__)
    old = actor.GetMapper()
    if not isinstance(old, vtkUnstructuredGridVolumeMapper):
        raise TypeError("the volume is drawn by %s, not an unstructured-grid mapper: pass the grid to "
                        "vfray.pyvista.add_volume, which converts it to tetrahedra first"
                        % (type(old).__name__ if old is not None else "no mapper"))
    if old.GetBlendMode() != old.COMPOSITE_BLEND:
        raise TypeError("VF-Ray composites (blending='composite'); this volume asks for blend mode %d"
                        % old.GetBlendMode())
    mapper = vtkVFRayMapper()
    if old.GetNumberOfInputConnections(0):
        mapper.SetInputConnection(old.GetInputConnection(0, 0))
    else:
        mapper.SetInputData(old.GetInput())
    mapper.SetScalarMode(old.GetScalarMode())
    mapper.SetArrayAccessMode(old.GetArrayAccessMode())
    if old.GetArrayName():
        mapper.SelectScalarArray(old.GetArrayName())
    actor.SetMapper(mapper)
    return mapper


def add_volume(plotter, volume, **kwargs):
    """``plotter.add_volume(volume, **kwargs)`` drawn by VF-Ray: the same colour map,
    opacity, colour limits and scalars (PyVista's conventions), cast by VF-Ray's rays.
    Any dataset PyVista can volume-render is taken: an image or structured grid is
    converted to an unstructured grid, a MultiBlock merged into one, and the cells are
    split into tetrahedra. Returns the vtkVolume (its mapper is the vtkVFRayMapper)."""
    import pyvista

    if "mapper" in kwargs:
        raise TypeError("vfray.pyvista.add_volume chooses the mapper (VF-Ray); leave out mapper=")
    if isinstance(volume, pyvista.PolyData):
        raise TypeError("a PolyData is a surface: volume rendering needs 3D cells (an unstructured, structured "
                        "or image grid)")
    if isinstance(volume, pyvista.MultiBlock):
        volume = volume.combine()
    elif not isinstance(volume, pyvista.UnstructuredGrid):
        volume = pyvista.wrap(volume)
        if not hasattr(volume, "cast_to_unstructured_grid"):
            raise TypeError("not a 3D dataset: %s" % type(volume).__name__)
        volume = volume.cast_to_unstructured_grid()
    actor = plotter.add_volume(volume, **kwargs)
    use_vfray(actor)
    return actor
