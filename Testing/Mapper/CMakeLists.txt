# Tests of vtkVFRayMapper (label vtk): Python import and rendering, C++ tests of the
# caching counters, bad input and images against the kernel library and the reference.
# They render offscreen: run ctest under xvfb-run -a.

if(VFRAY_WRAP_PYTHON)
  # The build tree's package beside the system's vtkmodules (python3-paraview).
  set(_vfray_py_env "PYTHONPATH=${VFRAY_PYTHONPATH}")
  add_test(NAME vtkVFRayMapper.python.import
    COMMAND ${VFRAY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_import.py)
  set_tests_properties(vtkVFRayMapper.python.import PROPERTIES
    LABELS "vtk;python" ENVIRONMENT "${_vfray_py_env}")
endif()
