# vfray-convert: VTK datasets (and PLOT3D) to VF-Ray scene snapshots. Built only where
# VTK is found (needs VTK::RenderingCore for VTK's own camera set-up, and
# VTK::IOParallel for vtkMultiBlockPLOT3DReader).
add_executable(vfray-convert vfray_convert.cxx)
target_link_libraries(vfray-convert PRIVATE vfray_core ${VFRAY_VTK_LIBRARIES})
# The camera conversion the mapper uses (header-only).
target_include_directories(vfray-convert PRIVATE ${PROJECT_SOURCE_DIR}/vtkVFRayMapper)
target_compile_options(vfray-convert PRIVATE ${VFRAY_WARNINGS})
vtk_module_autoinit(TARGETS vfray-convert MODULES ${VFRAY_VTK_LIBRARIES})

# Blunt Fin, when the shared data is present: the converter must give 40,960 points and
# 187,395 tets, and VTK's camera must match vfray::orbitCamera. Its snapshot (the
# acceptance scene at 256x256) is the fixture of test_bluntfin.
if(BUILD_TESTING AND EXISTS "${VFRAY_BLUNTFIN_DIR}/bluntfinxyz.bin"
    AND EXISTS "${VFRAY_BLUNTFIN_DIR}/bluntfinq.bin")
  set(VFRAY_BLUNTFIN_SNAPSHOT "${CMAKE_CURRENT_BINARY_DIR}/bluntfin256.vfs")
  add_test(NAME vfray-convert.bluntfin
    COMMAND vfray-convert --plot3d "${VFRAY_BLUNTFIN_DIR}/bluntfinxyz.bin"
      "${VFRAY_BLUNTFIN_DIR}/bluntfinq.bin" --size 256x256 -o "${VFRAY_BLUNTFIN_SNAPSHOT}")
  set_tests_properties(vfray-convert.bluntfin PROPERTIES
    PASS_REGULAR_EXPRESSION "40960 points, 187395 tets, .*orbitCamera matches VTK"
    FAIL_REGULAR_EXPRESSION "warning"
    FIXTURES_SETUP bluntfin)
  set(VFRAY_BLUNTFIN_SNAPSHOT "${VFRAY_BLUNTFIN_SNAPSHOT}" PARENT_SCOPE)
endif()

# The Delaunay tessellation of the linear cube (Qhull through scipy), through the
# converter: the fixture of test_delaunay_cube.
if(BUILD_TESTING)
  set(VFRAY_DELAUNAY_SNAPSHOT "${CMAKE_CURRENT_BINARY_DIR}/delaunay_cube.vfs")
  add_test(NAME delaunay_cube.vtu
    COMMAND ${VFRAY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/delaunay_cube.py ${CMAKE_CURRENT_BINARY_DIR}/delaunay_cube.vtu)
  set_tests_properties(delaunay_cube.vtu PROPERTIES FIXTURES_SETUP delaunay_vtu)
  add_test(NAME delaunay_cube.snapshot
    COMMAND vfray-convert ${CMAKE_CURRENT_BINARY_DIR}/delaunay_cube.vtu --array f --size 96x96
      --opacity 0.9 --unit-distance 0.7 -o "${VFRAY_DELAUNAY_SNAPSHOT}")
  set_tests_properties(delaunay_cube.snapshot PROPERTIES FIXTURES_REQUIRED delaunay_vtu FIXTURES_SETUP delaunay)
  set(VFRAY_DELAUNAY_SNAPSHOT "${VFRAY_DELAUNAY_SNAPSHOT}" PARENT_SCOPE)
endif()
