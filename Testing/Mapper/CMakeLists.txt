# Tests of vtkVFRayMapper (label vtk): Python import and rendering, C++ tests of the
# caching counters, bad input and images against the kernel library and the reference.
# They render offscreen, each test program on an X server of its own (vfray_add_x_test).

if(VFRAY_WRAP_PYTHON)
  # The build tree's package beside the system's vtkmodules (python3-paraview).
  set(_vfray_py_env "PYTHONPATH=${VFRAY_PYTHONPATH}")
  vfray_add_x_test(vtkVFRayMapper.python.import
    COMMAND ${VFRAY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_import.py)
  set_tests_properties(vtkVFRayMapper.python.import PROPERTIES
    LABELS "vtk;python" ENVIRONMENT "${_vfray_py_env}")
  # vfray.pyvista with the PyVista the platform's VTK supports (0.49 or 0.44), which the
  # test installs into the build tree from the package index (skipped where it cannot).
  vfray_add_x_test(vtkVFRayMapper.python.pyvista
    COMMAND ${VFRAY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_pyvista.py
      ${CMAKE_CURRENT_BINARY_DIR}/pyvista-site ${PROJECT_SOURCE_DIR}/vtkVFRayMapper/README.md)
  set_tests_properties(vtkVFRayMapper.python.pyvista PROPERTIES
    LABELS "vtk;python" ENVIRONMENT "${_vfray_py_env}" SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

set(_vfray_mapper_test_vtk VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral
  VTK::ImagingCore VTK::IOParallel VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingVolume VTK::FiltersSources VTK::CommonTransforms VTK::IOImage)

# vfray_mapper_add_test(SUFFIX SKIP_RETURN_CODE code [LABELS ...] [ENVIRONMENT ...]
#   COMMAND ...): the test vtkVFRayMapper.SUFFIX (label vtk) on the backend under test
# (VFRAY_TEST_BACKEND, Auto where unset: CUDA where a device is usable, else OpenMP)
# and, where the build has CUDA, its variant vtkVFRayMapper.cuda.SUFFIX on the CUDA
# backend (labels vtk and gpu), which exits with the skip code where no device is usable.
function(vfray_mapper_add_test suffix)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SKIP_RETURN_CODE" "LABELS;ENVIRONMENT;COMMAND")
  set(variants "")
  if(VFRAY_HAVE_CUDA)
    set(variants cuda)
  endif()
  foreach(variant "" ${variants})
    set(name vtkVFRayMapper.${suffix})
    set(labels vtk ${arg_LABELS})
    set(environment ${arg_ENVIRONMENT})
    if(variant STREQUAL "cuda")
      set(name vtkVFRayMapper.cuda.${suffix})
      list(APPEND labels gpu)
      list(PREPEND environment "VFRAY_TEST_BACKEND=CUDA")
    endif()
    vfray_add_x_test(${name} COMMAND ${arg_COMMAND})
    set_tests_properties(${name} PROPERTIES LABELS "${labels}" SKIP_RETURN_CODE ${arg_SKIP_RETURN_CODE})
    if(environment)
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}")
    endif()
  endforeach()
endfunction()

# A GoogleTest program of this folder, with GoogleTest's main.
function(vfray_mapper_executable name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE VFRay::vtkVFRayMapper vfray_core vfray_reference ${_vfray_mapper_test_vtk})
  if(NOT ARGN)
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  target_compile_options(${name} PRIVATE ${VFRAY_WARNINGS})
  vtk_module_autoinit(TARGETS ${name} MODULES ${_vfray_mapper_test_vtk})
endfunction()

# vfray_mapper_test(name [gtest arguments]): a program that renders through the mapper,
# its test and CUDA variant. Its main is mapper_test_main.cpp, which exits with 77 where
# every test skipped (the CUDA backend asked for without a device, no Blunt Fin) and with
# 1 where any test failed.
function(vfray_mapper_test name)
  vfray_mapper_executable(${name} mapper_test_main.cpp)
  target_link_libraries(${name} PRIVATE GTest::gtest)
  vfray_mapper_add_test(${name} SKIP_RETURN_CODE 77 COMMAND ${name} ${ARGN})
endfunction()

set(_vfray_bluntfin_env "VFRAY_BLUNTFIN_DIR=${VFRAY_BLUNTFIN_DIR}")

vfray_mapper_test(test_mapper_image --gtest_filter=-*BluntFin*)
# Blunt Fin on its own: ctest reports it skipped where the data is missing (a skip
# would otherwise hide the other image tests' results).
vfray_mapper_add_test(test_mapper_image.bluntfin SKIP_RETURN_CODE 77 ENVIRONMENT "${_vfray_bluntfin_env}"
  COMMAND test_mapper_image --gtest_filter=*BluntFin*)
# The one vtkCamera conversion against vtkCamera's own projection matrices. It renders
# nothing, so it has no CUDA variant.
vfray_mapper_executable(test_camera_from_vtk)
add_test(NAME vtkVFRayMapper.test_camera_from_vtk COMMAND test_camera_from_vtk)
set_tests_properties(vtkVFRayMapper.test_camera_from_vtk PROPERTIES LABELS vtk)
vfray_mapper_test(test_mapper_state)
vfray_mapper_test(test_mapper_input)
# Multi-component arrays: the colour function's vector mode, against the reference.
vfray_mapper_test(test_mapper_vectors)
# Cells that are not 3D left out; quadratic tetrahedra split.
vfray_mapper_test(test_mapper_cell_types)
# Tangled meshes of hexahedra (the folded cube, the crushed shell): folded faces cut and
# warned of, against the reference.
vfray_mapper_test(test_mapper_tangled)
# The crushed shell for the ParaView tests (fixture vfray_crushed_shell): its grid as .vtu,
# its views and their reference images, in the folder of the global property
# VFRAY_CRUSHED_SHELL_DIR.
add_executable(write_crushed_shell write_crushed_shell.cpp)
target_link_libraries(write_crushed_shell PRIVATE VFRay::vtkVFRayMapper vfray_core vfray_reference
  ${_vfray_mapper_test_vtk} VTK::IOXML)
target_compile_options(write_crushed_shell PRIVATE ${VFRAY_WARNINGS})
vtk_module_autoinit(TARGETS write_crushed_shell MODULES ${_vfray_mapper_test_vtk} VTK::IOXML)
set(_vfray_crushed_shell_dir "${CMAKE_CURRENT_BINARY_DIR}/crushed_shell")
file(MAKE_DIRECTORY "${_vfray_crushed_shell_dir}")
set_property(GLOBAL PROPERTY VFRAY_CRUSHED_SHELL_DIR "${_vfray_crushed_shell_dir}")
vfray_add_x_test(vtkVFRayMapper.crushed_shell.files COMMAND write_crushed_shell "${_vfray_crushed_shell_dir}")
set_tests_properties(vtkVFRayMapper.crushed_shell.files PROPERTIES LABELS "vtk;paraview"
  FIXTURES_SETUP vfray_crushed_shell)
# Units of every size and meshes far from the origin, against the reference at unit scale.
vfray_mapper_test(test_mapper_scale)
# A volume out of host memory under an address-space limit: an error, the rest drawn.
vfray_mapper_test(test_mapper_memory)
vfray_mapper_test(test_mapper_scene)
# The window against the mapper's own rays, in 8 bits and in a float framebuffer.
vfray_mapper_test(test_mapper_display)
# The 8-bit display: the window against the float rays rounded, and where it stays float.
vfray_mapper_test(test_mapper_eight_bit)

# The mapper and its C++ tests built again with AddressSanitizer and
# UndefinedBehaviorSanitizer and run (Testing/Core/flagged_build.sh sanitized-mapper),
# every report an error; all but test_mapper_memory, whose address-space limit the
# sanitizer's shadow memory would take. In SanitizedHostBuild's build, after it.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_GENERATOR STREQUAL "Ninja")
  vfray_add_x_test(SanitizedMapperBuild COMMAND bash ${PROJECT_SOURCE_DIR}/Testing/Core/flagged_build.sh
    sanitized-mapper ${PROJECT_SOURCE_DIR} ${VFRAY_SANITIZED_BUILD_DIR} ${CMAKE_CXX_COMPILER} mapper
    test_mapper_input test_mapper_state test_mapper_cell_types test_mapper_tangled test_mapper_vectors
    test_mapper_scene test_mapper_scale test_mapper_image test_mapper_display test_mapper_eight_bit)
  set_tests_properties(SanitizedMapperBuild PROPERTIES LABELS "vtk;host" SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 2400
    FIXTURES_REQUIRED vfray_sanitized_build)
endif()

# Regression images (vtkRegressionTestImage) against Testing/Data/Baseline/, and the check
# of every baseline against the reference renderer.
set(VFRAY_BASELINE_DIR "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")
# The scenes of regression_scenes.h, each with its baseline TestVFRayMapper<scene>.png.
set(VFRAY_REGRESSION_SCENES Wavelet WaveletPlaneParallel WaveletSphere
  Default DefaultParallel DefaultSampleDistance2 DefaultInside Hexahedra BluntFin)
if(TARGET VTK::TestingRendering)
  add_executable(TestVFRayMapperRegression TestVFRayMapperRegression.cxx)
  target_link_libraries(TestVFRayMapperRegression PRIVATE VFRay::vtkVFRayMapper vfray_core
    vfray_reference ${_vfray_mapper_test_vtk} VTK::TestingRendering)
  target_compile_options(TestVFRayMapperRegression PRIVATE ${VFRAY_WARNINGS})
  vtk_module_autoinit(TARGETS TestVFRayMapperRegression MODULES ${_vfray_mapper_test_vtk})
  foreach(scene IN LISTS VFRAY_REGRESSION_SCENES)
    # Exit 125: Blunt Fin's data is not there, or the CUDA backend cannot draw here.
    vfray_mapper_add_test(TestVFRayMapper${scene} SKIP_RETURN_CODE 125 LABELS regression
      ENVIRONMENT "${_vfray_bluntfin_env}"
      COMMAND TestVFRayMapperRegression ${scene}
        -V "${VFRAY_BASELINE_DIR}/TestVFRayMapper${scene}.png"
        -T "${CMAKE_CURRENT_BINARY_DIR}")
  endforeach()
endif()
# Where the build has CUDA: the CUDA backend against OpenMP through the mapper, on each
# of those scenes (and Blunt Fin at 512 x 512); skipped where no device is usable.
if(VFRAY_HAVE_CUDA)
  vfray_mapper_executable(test_mapper_backends mapper_test_main.cpp)
  target_link_libraries(test_mapper_backends PRIVATE GTest::gtest)
  string(JOIN "," _vfray_scene_names ${VFRAY_REGRESSION_SCENES})
  target_compile_definitions(test_mapper_backends PRIVATE VFRAY_TEST_NEEDS_CUDA
    VFRAY_REGRESSION_SCENES="${_vfray_scene_names}")
  vfray_add_x_test(vtkVFRayMapper.test_mapper_backends COMMAND test_mapper_backends)
  set_tests_properties(vtkVFRayMapper.test_mapper_backends PROPERTIES LABELS "vtk;gpu" SKIP_RETURN_CODE 77
    ENVIRONMENT "${_vfray_bluntfin_env}")
endif()
# Where the build has CUDA: device faults through the mapper (a failed kernel launch,
# another process holding the memory: Testing/Core's device_memory_hog); skipped where no
# device is usable, and run alone.
if(VFRAY_HAVE_CUDA)
  vfray_mapper_executable(test_mapper_device_faults mapper_test_main.cpp)
  target_link_libraries(test_mapper_device_faults PRIVATE GTest::gtest)
  target_include_directories(test_mapper_device_faults PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Core)
  target_compile_definitions(test_mapper_device_faults PRIVATE VFRAY_TEST_NEEDS_CUDA
    VFRAY_DEVICE_HOG="$<TARGET_FILE:device_memory_hog>")
  add_dependencies(test_mapper_device_faults device_memory_hog)
  vfray_add_x_test(vtkVFRayMapper.test_mapper_device_faults COMMAND test_mapper_device_faults)
  set_tests_properties(vtkVFRayMapper.test_mapper_device_faults PROPERTIES LABELS "vtk;gpu" SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE)
endif()
# Some of the same scenes from Python (vtkmodules.test.Testing), against the same baselines.
if(VFRAY_WRAP_PYTHON)
  foreach(scene Wavelet WaveletSphere)
    vfray_add_x_test(vtkVFRayMapper.python.TestVFRayMapper${scene}
      COMMAND ${VFRAY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_regression.py ${scene}
        "${VFRAY_BASELINE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(vtkVFRayMapper.python.TestVFRayMapper${scene} PROPERTIES
      LABELS "vtk;python;regression" ENVIRONMENT "${_vfray_py_env}")
  endforeach()
endif()
# Every baseline against the reference renderer: nothing is rendered through the mapper,
# so it has no CUDA variant.
vfray_mapper_executable(test_baselines)
target_compile_definitions(test_baselines PRIVATE VFRAY_BASELINE_DIR="${VFRAY_BASELINE_DIR}")
add_test(NAME vtkVFRayMapper.test_baselines COMMAND test_baselines --gtest_filter=-*BluntFin*)
set_tests_properties(vtkVFRayMapper.test_baselines PROPERTIES LABELS vtk)
# Its one Blunt Fin test: skipped where the data is missing.
add_test(NAME vtkVFRayMapper.test_baselines.bluntfin COMMAND test_baselines --gtest_filter=*BluntFin*)
set_tests_properties(vtkVFRayMapper.test_baselines.bluntfin PROPERTIES LABELS vtk
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ENVIRONMENT "${_vfray_bluntfin_env}")

# The Python scripts of vtkVFRayMapper/README.md (render.py, plot3d.py), run as they
# stand; Blunt Fin on its own, skipped (77) where the data is missing.
if(VFRAY_WRAP_PYTHON)
  vfray_mapper_executable(test_readme mapper_test_main.cpp)
  target_link_libraries(test_readme PRIVATE GTest::gtest VTK::IOXML VTK::IOLegacy VTK::IOImage)
  vfray_add_x_test(vtkVFRayMapper.test_readme COMMAND test_readme --gtest_filter=-*BluntFin*)
  vfray_add_x_test(vtkVFRayMapper.test_readme.bluntfin COMMAND test_readme --gtest_filter=*BluntFin*)
  target_compile_definitions(test_readme PRIVATE VFRAY_README="${PROJECT_SOURCE_DIR}/vtkVFRayMapper/README.md"
    VFRAY_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}" VFRAY_PYTHON="${VFRAY_PYTHON}"
    VFRAY_PYTHONPATH="${VFRAY_PYTHONPATH}")
  set_tests_properties(vtkVFRayMapper.test_readme vtkVFRayMapper.test_readme.bluntfin PROPERTIES
    LABELS "vtk;python" SKIP_RETURN_CODE 77)
  set_tests_properties(vtkVFRayMapper.test_readme.bluntfin PROPERTIES ENVIRONMENT "${_vfray_bluntfin_env}")
endif()

# cmake --install into a scratch prefix, then the import from there alone (no build-tree
# paths): the installed package finds its library through its run path.
if(VFRAY_WRAP_PYTHON)
  set(_vfray_prefix "${CMAKE_CURRENT_BINARY_DIR}/install-prefix")
  add_test(NAME vtkVFRayMapper.install
    COMMAND ${CMAKE_COMMAND} --install "${PROJECT_BINARY_DIR}" --prefix "${_vfray_prefix}")
  add_test(NAME vtkVFRayMapper.install.import
    COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${_vfray_prefix}/${VFRAY_PYTHON_MODULE_DESTINATION}"
      ${VFRAY_PYTHON} -c "import vfray, sys; from vfray import vtkVFRayMapper; assert vfray.__file__.startswith('${_vfray_prefix}'), vfray.__file__; print(vtkVFRayMapper().GetClassName())")
  set_tests_properties(vtkVFRayMapper.install PROPERTIES LABELS "vtk;python" FIXTURES_SETUP vfray_installed)
  set_tests_properties(vtkVFRayMapper.install.import PROPERTIES LABELS "vtk;python"
    FIXTURES_REQUIRED vfray_installed PASS_REGULAR_EXPRESSION "^vtkVFRayMapper")
endif()
