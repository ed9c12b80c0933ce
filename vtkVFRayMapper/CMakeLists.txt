# vtkVFRayMapper: the VTK side (input conversion, volume property, camera, Z-buffer,
# display); the kernel library does the rest.
vtk_module_add_module(VFRay::vtkVFRayMapper
  CLASSES
    vtkVFRayMapper
  SOURCES
    mapper_display.cxx
    mapper_input.cxx
    mapper_view.cxx
  PRIVATE_HEADERS
    camera_from_vtk.h
    mapper_display.h
    mapper_input.h
    mapper_view.h)
vtk_module_link(VFRay::vtkVFRayMapper PRIVATE vfray_core)
vtk_module_compile_options(VFRay::vtkVFRayMapper PRIVATE ${VFRAY_WARNINGS})
