vtk_module_add_module(VFRay::vtkVFRayRepresentation
  CLASSES
    vtkVFRayVolumeRepresentation)
vtk_module_compile_options(VFRay::vtkVFRayRepresentation PRIVATE ${VFRAY_WARNINGS})
