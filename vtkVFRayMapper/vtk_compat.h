// What differs between the VTK versions VF-Ray builds against (the table of
// platform.cmake), on the C++ side: VTK 9.4 replaced GLEW with glad as its OpenGL loader.
#ifndef vtkvfray_vtk_compat_h
#define vtkvfray_vtk_compat_h

#include <vtkVersionMacros.h>

// VTK's OpenGL loader, whose header stands in for OpenGL's.
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 4, 0)
#include <vtk_glad.h>
#else
#include <vtk_glew.h>
#endif

#endif
