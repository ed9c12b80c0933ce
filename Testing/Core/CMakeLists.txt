# Unit and image tests of the kernel library (GoogleTest). Image tests run on OpenMP
# (label core) and, where CUDA is built, again on the device with each stage-3 schedule
# (label gpu); without a usable device those exit with the skip code 77.
include(GoogleTest)

function(vfray_core_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vfray_core vfray_reference GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${VFRAY_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS core)
endfunction()

vfray_core_test(test_integrate)
vfray_core_test(test_layout)
# The snapshot fuzzer's corpus and regression inputs, read back by Snapshot.*.
target_compile_definitions(test_layout PRIVATE VFRAY_FUZZ_DIR="${PROJECT_SOURCE_DIR}/Testing/Fuzz")
vfray_core_test(test_face_schedule)
vfray_core_test(test_backend)
vfray_core_test(test_residency)
vfray_core_test(test_compact_topology)
vfray_core_test(test_device_choice)
vfray_core_test(test_packets)
# The plugin XML's enumerations against the library's tables (no ParaView needed).
vfray_core_test(test_plugin_xml)
target_compile_definitions(test_plugin_xml PRIVATE VFRAY_PLUGIN_XML="${PROJECT_SOURCE_DIR}/xml/VFRay.xml")

set(VFRAY_GPU_VARIANTS "cuda" "cuda-face")
set(VFRAY_GPU_ENV_cuda "VFRAY_TEST_BACKEND=cuda")
set(VFRAY_GPU_ENV_cuda-face "VFRAY_TEST_BACKEND=cuda;VFRAY_TEST_SCHEDULE=face")

function(vfray_image_test_executable name)
  add_executable(${name} ${name}.cpp gpu_test_main.cpp)
  target_link_libraries(${name} PRIVATE vfray_core vfray_reference GTest::gtest)
  target_compile_options(${name} PRIVATE ${VFRAY_WARNINGS})
endfunction()

# Image tests, on OpenMP with each schedule (the face schedule's as "face.") and again on
# the device with each schedule.
set(VFRAY_IMAGE_TESTS test_render test_scale test_tangled test_fuzz test_stiff test_transparent test_cell_scalars test_specialise test_footprint test_grid_layout)
foreach(name IN LISTS VFRAY_IMAGE_TESTS)
  vfray_image_test_executable(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS core)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 TEST_PREFIX "face." PROPERTIES LABELS core
    ENVIRONMENT "VFRAY_TEST_SCHEDULE=face")
  if(VFRAY_HAVE_CUDA)
    foreach(variant IN LISTS VFRAY_GPU_VARIANTS)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 TEST_PREFIX "${variant}."
        PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 ENVIRONMENT "${VFRAY_GPU_ENV_${variant}}")
    endforeach()
  endif()
endforeach()

# The image a frame gives back (float or 8-bit), on OpenMP and on the device with each
# schedule; its comparison of the CUDA backend's bytes with OpenMP's skips on OpenMP.
# (The skip pattern has no "]": CMake 4.4's GoogleTest module writes a property holding
# one into a bracket argument it cannot close.)
vfray_image_test_executable(test_image_format)
gtest_discover_tests(test_image_format DISCOVERY_TIMEOUT 30 PROPERTIES LABELS core
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED ")
if(VFRAY_HAVE_CUDA)
  foreach(variant IN LISTS VFRAY_GPU_VARIANTS)
    gtest_discover_tests(test_image_format DISCOVERY_TIMEOUT 30 TEST_PREFIX "${variant}."
      PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 ENVIRONMENT "${VFRAY_GPU_ENV_${variant}}")
  endforeach()
endif()

# The host image tests and the face schedule's again from a build that lets the
# compiler fuse multiply-adds, and the kernel library's tests from one under ASan and
# UBSan (flagged_build.sh); each skipped where the compiler or the CPU cannot.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_GENERATOR STREQUAL "Ninja")
  add_test(NAME ContractedHostBuild COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flagged_build.sh contracted
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/contracted ${CMAKE_CXX_COMPILER} core
    ${VFRAY_IMAGE_TESTS} test_face_schedule)
  # Its build is configured with the mapper where this one has it: SanitizedMapperBuild
  # (Testing/Mapper) runs after it in the same build (the fixture vfray_sanitized_build),
  # so the kernel library is compiled once under the sanitizers.
  if(TARGET VFRay::vtkVFRayMapper)
    set(_vfray_sanitized_config mapper)
  else()
    set(_vfray_sanitized_config core)
  endif()
  add_test(NAME SanitizedHostBuild COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flagged_build.sh sanitized
    ${PROJECT_SOURCE_DIR} ${VFRAY_SANITIZED_BUILD_DIR} ${CMAKE_CXX_COMPILER} ${_vfray_sanitized_config}
    ${VFRAY_IMAGE_TESTS} test_image_format test_face_schedule test_layout test_integrate test_backend
    test_residency)
  set_tests_properties(ContractedHostBuild SanitizedHostBuild PROPERTIES LABELS "core;host" SKIP_RETURN_CODE 77
    PROCESSORS 2 TIMEOUT 1500)
  set_tests_properties(SanitizedHostBuild PROPERTIES FIXTURES_SETUP vfray_sanitized_build)
endif()

if(VFRAY_HAVE_CUDA)
  # Device faults: another process holds the device's memory (device_memory_hog), so
  # these run alone.
  add_executable(device_memory_hog device_memory_hog.cpp)
  target_link_libraries(device_memory_hog PRIVATE CUDA::cudart)
  target_compile_options(device_memory_hog PRIVATE ${VFRAY_WARNINGS})
  vfray_image_test_executable(test_device_faults)
  target_compile_definitions(test_device_faults PRIVATE VFRAY_DEVICE_HOG="$<TARGET_FILE:device_memory_hog>")
  add_dependencies(test_device_faults device_memory_hog)
  gtest_discover_tests(test_device_faults DISCOVERY_TIMEOUT 30 PROPERTIES LABELS gpu SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE ENVIRONMENT "VFRAY_TEST_BACKEND=cuda")

  vfray_image_test_executable(test_cuda_backend)
  target_link_libraries(test_cuda_backend PRIVATE CUDA::cudart_static) # device memory of its own
  gtest_discover_tests(test_cuda_backend DISCOVERY_TIMEOUT 30 PROPERTIES LABELS gpu SKIP_RETURN_CODE 77
    ENVIRONMENT "VFRAY_TEST_BACKEND=cuda")
endif()

# Tests on meshes other tools make (ctest fixtures of Testing/Tools): they skip without.
function(vfray_fixture_test name fixture variable)
  vfray_image_test_executable(${name})
  set(tests ${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS core)
  if(VFRAY_HAVE_CUDA)
    foreach(variant IN LISTS VFRAY_GPU_VARIANTS)
      add_test(NAME ${variant}.${name} COMMAND ${name})
      set_tests_properties(${variant}.${name} PROPERTIES LABELS gpu SKIP_RETURN_CODE 77
        ENVIRONMENT "${VFRAY_GPU_ENV_${variant}}")
      list(APPEND tests ${variant}.${name})
    endforeach()
  endif()
  foreach(test IN LISTS tests)
    set_tests_properties(${test} PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED ")
    if(${variable})
      set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "${variable}=${${variable}}")
      set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED ${fixture})
    endif()
  endforeach()
endfunction()

vfray_fixture_test(test_delaunay_cube delaunay VFRAY_DELAUNAY_SNAPSHOT)

# Blunt Fin: vfray-convert's test writes the acceptance scene's snapshot from the shared
# data (a fixture, Testing/Tools); test_bluntfin skips when there is none.
vfray_fixture_test(test_bluntfin bluntfin VFRAY_BLUNTFIN_SNAPSHOT)
