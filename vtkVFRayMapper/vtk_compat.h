// What differs between the VTK versions VF-Ray builds against (the table of
// platform.cmake), on the C++ side.
#ifndef vtkvfray_vtk_compat_h
#define vtkvfray_vtk_compat_h

#include <vtkVersionMacros.h>

// VTK's OpenGL loader, whose header stands in for OpenGL's: VTK 9.4 replaced GLEW with
// glad.
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 4, 0)
#include <vtk_glad.h>
#else
#include <vtk_glew.h>
#endif

// The cell types' names and dimensions: VTK 9.6 moved them from vtkCellTypes to
// vtkCellTypeUtilities.
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 6, 0)
#include <vtkCellTypeUtilities.h>
using vtkVFRayCellTypes = vtkCellTypeUtilities;
#else
#include <vtkCellTypes.h>
using vtkVFRayCellTypes = vtkCellTypes;
#endif

#endif
