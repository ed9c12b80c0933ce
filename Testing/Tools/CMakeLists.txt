# vfray-convert: VTK datasets (and PLOT3D) to VF-Ray scene snapshots. Built where the
# mapper is (VTK::RenderingCore for VTK's own camera set-up, VTK::IOParallel for
# vtkMultiBlockPLOT3DReader): its input conversion is the mapper's own,
# vtkvfray::convertInput of libvtkVFRay (mapper_input.h, a private header of the module).
if(NOT TARGET VFRay::vtkVFRayMapper)
  message(STATUS "VF-Ray: vfray-convert not built (it needs vtkVFRayMapper)")
  return()
endif()
add_executable(vfray-convert vfray_convert.cxx)
target_link_libraries(vfray-convert PRIVATE VFRay::vtkVFRayMapper vfray_core ${VFRAY_VTK_LIBRARIES})
# The mapper's private headers: its input conversion and camera conversion.
target_include_directories(vfray-convert PRIVATE ${PROJECT_SOURCE_DIR}/vtkVFRayMapper)
install(TARGETS vfray-convert RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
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

# vfray-convert on files made for it (convert_cases.py make): cell scalars by magnitude
# and by component, a point array, a multiblock of two blocks; each snapshot against
# values computed by the script from the files, rendered by vfray-bench against the
# reference; with the package vfray, the mapper's tet and boundary-face counts of the
# same file against the snapshot's. Then the refusals, each with its message.
if(BUILD_TESTING)
  set(_cases_py "${CMAKE_CURRENT_SOURCE_DIR}/convert_cases.py")
  set(_cases_dir "${CMAKE_CURRENT_BINARY_DIR}/convert_cases")
  add_test(NAME vfray-convert.cases.make COMMAND ${VFRAY_PYTHON} ${_cases_py} make ${_cases_dir})
  set_tests_properties(vfray-convert.cases.make PROPERTIES LABELS python FIXTURES_SETUP convert_cases)
  foreach(case cell-magnitude cell-component point-array blocks)
    set(_check_args ${case} --bench $<TARGET_FILE:vfray-bench>)
    if(VFRAY_WRAP_PYTHON AND NOT case STREQUAL "blocks")
      list(APPEND _check_args --mapper)
    endif()
    set(_check ${VFRAY_PYTHON} ${_cases_py} check $<TARGET_FILE:vfray-convert> ${_cases_dir} ${_check_args})
    if(VFRAY_WRAP_PYTHON AND NOT case STREQUAL "blocks")
      # The mapper renders in a window.
      vfray_add_x_test(vfray-convert.${case} COMMAND ${_check})
      set_tests_properties(vfray-convert.${case} PROPERTIES ENVIRONMENT "PYTHONPATH=${VFRAY_PYTHONPATH}")
    else()
      add_test(NAME vfray-convert.${case} COMMAND ${_check})
    endif()
    set_tests_properties(vfray-convert.${case} PROPERTIES LABELS python FIXTURES_REQUIRED convert_cases)
  endforeach()

  # vfray_convert_refuses(NAME REGEX ARGS...): vfray-convert ARGS must fail with a message
  # matching REGEX.
  function(vfray_convert_refuses name regex)
    add_test(NAME vfray-convert.refuses.${name} COMMAND vfray-convert ${ARGN} -o ${_cases_dir}/refused.vfs)
    set_tests_properties(vfray-convert.refuses.${name} PROPERTIES LABELS python FIXTURES_REQUIRED convert_cases
      PASS_REGULAR_EXPRESSION "vfray-convert: error: (.*)?${regex}")
  endfunction()
  vfray_convert_refuses(missing-array
    "has no point or cell array 'nope' \\(point arrays: 'p'; cell arrays: 'v'\\)" ${_cases_dir}/cells.vtu --array nope)
  vfray_convert_refuses(missing-array-in-blocks
    "blocks.vtm' \\(of its 2 blocks merged, which keep the arrays that every block has\\) has no point or cell array 'f' \\(point arrays: 's'; cell arrays: none\\)"
    ${_cases_dir}/blocks.vtm --array f)
  vfray_convert_refuses(component-out-of-range
    "--component 3: the cell array 'v' has 3 components: give K from 0 to 2, or leave --component out for the magnitude"
    ${_cases_dir}/cells.vtu --array v --component 3)
  vfray_convert_refuses(component-of-a-scalar "--component 1: the point array 'p' has 1 component: the only one is 0"
    ${_cases_dir}/cells.vtu --array p --component 1)
  vfray_convert_refuses(component-not-a-number "option --component: '-1' is not a component number"
    ${_cases_dir}/cells.vtu --component -1)
  vfray_convert_refuses(no-active-scalars
    "has no active point or cell scalars; choose an array with --array NAME \\(point arrays: 'q'; cell arrays: none\\)"
    ${_cases_dir}/inactive.vtu)
  vfray_convert_refuses(no-arrays "has no point or cell array to render" ${_cases_dir}/no_arrays.vtu)
  vfray_convert_refuses(truncated "VTK's reader could not read '.*truncated.vtu'" ${_cases_dir}/truncated.vtu)
  vfray_convert_refuses(no-3d-cells "the input has no 3D cell \\(its 1 cells are vtkTriangle\\)" ${_cases_dir}/flat.vtp)
  vfray_convert_refuses(bad-ids "cell 0 refers to point id 99, outside \\[0, 8\\)" ${_cases_dir}/bad_ids.vtu)
  vfray_convert_refuses(nan-point "point 2 has a NaN or infinite coordinate" ${_cases_dir}/nan_point.vtu)
  # Under a 1.5 GB address-space limit, 24.6 million tets (some 2 GB to convert) are
  # refused with the memory they need, before VTK's filter runs, not an abort.
  add_test(NAME vfray-convert.out_of_memory COMMAND ${PROJECT_SOURCE_DIR}/Testing/Benchmarks/under_memory_limit.sh
    1500000 "out of host memory tetrahedralizing '.*large.vti' (4096000 cells) (needs about"
    $<TARGET_FILE:vfray-convert> ${_cases_dir}/large.vti -o ${_cases_dir}/refused.vfs)
  set_tests_properties(vfray-convert.out_of_memory PROPERTIES LABELS python FIXTURES_REQUIRED convert_cases)
endif()
