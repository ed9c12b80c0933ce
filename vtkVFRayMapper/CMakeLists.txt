# vtkVFRayMapper: the VTK side (input conversion, volume property, camera, Z-buffer,
# display); the kernel library does the rest.
vtk_module_add_module(VFRay::vtkVFRayMapper
  CLASSES
    vtkVFRayMapper
  PRIVATE_CLASSES
    vtkVFRayDisplay
    vtkVFRayInput
    vtkVFRayView)
vtk_module_link(VFRay::vtkVFRayMapper PRIVATE vfray_core)
vtk_module_compile_options(VFRay::vtkVFRayMapper PRIVATE ${VFRAY_WARNINGS})
