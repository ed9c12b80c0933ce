# vtkVFRayMapper: the VTK side (input conversion, volume property, camera, Z-buffer,
# display); the kernel library does the rest.
# The image shared with OpenGL on the device where the build has CUDA (mapper_interop.h).
if(VFRAY_HAVE_CUDA)
  set(_vfray_interop mapper_interop.cxx)
else()
  set(_vfray_interop mapper_interop_unavailable.cxx)
endif()
vtk_module_add_module(VFRay::vtkVFRayMapper
  CLASSES
    vtkVFRayMapper
  SOURCES
    mapper_display.cxx
    mapper_input.cxx
    ${_vfray_interop}
    mapper_view.cxx
  PRIVATE_HEADERS
    camera_from_vtk.h
    mapper_display.h
    mapper_input.h
    mapper_interop.h
    mapper_view.h
    vtk_compat.h)
vtk_module_link(VFRay::vtkVFRayMapper PRIVATE vfray_core)
if(VFRAY_HAVE_CUDA)
  # The same static runtime as the kernel library's, so one CUDA context serves both.
  vtk_module_link(VFRay::vtkVFRayMapper PRIVATE CUDA::cudart_static)
endif()
vtk_module_compile_options(VFRay::vtkVFRayMapper PRIVATE ${VFRAY_WARNINGS})
