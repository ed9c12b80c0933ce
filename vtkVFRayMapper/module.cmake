# Builds vtkVFRayMapper as a VTK module (vtk_module_scan / vtk_module_build) and wraps it
# in Python as the package `vfray` (vtk_module_wrap_python), beside VTK's `vtkmodules`.
# Included from the top-level CMakeLists where VTK is found.
include(GNUInstallDirs)

# Where the build tree puts libraries, so that the wrapped Python module finds the
# module library next to it (and so LD_LIBRARY_PATH=build/lib works).
if(NOT CMAKE_LIBRARY_OUTPUT_DIRECTORY)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
endif()

vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_LIST_DIR}/vtk.module"
  REQUEST_MODULES VFRay::vtkVFRayMapper
  PROVIDES_MODULES vfray_vtk_modules
  HIDE_MODULES_FROM_CACHE ON)

# The module and its Python module are shared libraries (VTK's Python wrapping needs
# that); the kernel library stays static inside the module.
set(_vfray_shared "${BUILD_SHARED_LIBS}")
set(BUILD_SHARED_LIBS ON)
vtk_module_build(
  MODULES ${vfray_vtk_modules}
  PACKAGE VFRayVTK
  INSTALL_EXPORT VFRay
  VERSION ${PROJECT_VERSION}
  SOVERSION 1
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/vfray-vtk"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vfray")

set(VFRAY_WRAP_PYTHON OFF)
if(TARGET VTK::Python AND TARGET VTK::WrapPython)
  set(VFRAY_WRAP_PYTHON ON)
endif()

if(VFRAY_WRAP_PYTHON)
  # Debian's Python searches <prefix>/lib/pythonX.Y/dist-packages (/usr/local and /usr),
  # not site-packages; elsewhere VTK's default applies.
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c
      "import sys; print('%d.%d' % sys.version_info[:2]); print(int(any(p.endswith('dist-packages') for p in sys.path)))"
    OUTPUT_VARIABLE _vfray_py OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REPLACE "\n" ";" _vfray_py "${_vfray_py}")
  list(GET _vfray_py 0 _vfray_py_version)
  list(GET _vfray_py 1 _vfray_py_debian)
  if(_vfray_py_debian)
    set(_vfray_py_dest "lib/python${_vfray_py_version}/dist-packages")
  else()
    vtk_module_python_default_destination(_vfray_py_dest)
  endif()
  set(VFRAY_PYTHON_MODULE_DESTINATION "${_vfray_py_dest}" CACHE STRING
    "Where the Python package vfray goes, relative to the install prefix (and the build tree)")

  vtk_module_wrap_python(
    MODULES ${vfray_vtk_modules}
    TARGET VFRay::VFRayPython
    PYTHON_PACKAGE vfray
    MODULE_DESTINATION "${VFRAY_PYTHON_MODULE_DESTINATION}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vfray"
    INSTALL_EXPORT VFRayPython
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF)

  # The package: `from vfray import vtkVFRayMapper` gives the class (the wrapped
  # extension module is vfray.vtkVFRay).
  set(_vfray_init "${PROJECT_BINARY_DIR}/${VFRAY_PYTHON_MODULE_DESTINATION}/vfray/__init__.py")
  configure_file("${CMAKE_CURRENT_LIST_DIR}/__init__.py.in" "${_vfray_init}" @ONLY)
  # vfray.pyvista: the route from PyVista (imports PyVista only when used).
  configure_file("${CMAKE_CURRENT_LIST_DIR}/pyvista.py"
    "${PROJECT_BINARY_DIR}/${VFRAY_PYTHON_MODULE_DESTINATION}/vfray/pyvista.py" COPYONLY)
  install(FILES "${_vfray_init}" "${PROJECT_BINARY_DIR}/${VFRAY_PYTHON_MODULE_DESTINATION}/vfray/pyvista.py"
    DESTINATION "${VFRAY_PYTHON_MODULE_DESTINATION}/vfray")
  set(VFRAY_PYTHONPATH "${PROJECT_BINARY_DIR}/${VFRAY_PYTHON_MODULE_DESTINATION}")
  set(VFRAY_PYTHON_VERSION "${_vfray_py_version}") # the package's dependency (plugin/package.cmake)
endif()
set(BUILD_SHARED_LIBS "${_vfray_shared}")
message(STATUS "VF-Ray: vtkVFRayMapper module, Python wrapping ${VFRAY_WRAP_PYTHON}")
