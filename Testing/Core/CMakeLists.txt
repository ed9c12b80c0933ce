# Unit and image tests of the kernel library (GoogleTest).
include(GoogleTest)

function(vfray_core_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE vfray_core vfray_reference GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${VFRAY_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS core)
endfunction()

vfray_core_test(test_integrate)
vfray_core_test(test_layout)
vfray_core_test(test_render)

# Tests on meshes other tools make (ctest fixtures of Testing/Tools): they skip without.
function(vfray_fixture_test name fixture variable)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vfray_core vfray_reference GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${VFRAY_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS core SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  if(${variable})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${fixture}
      ENVIRONMENT "${variable}=${${variable}}")
  endif()
endfunction()

vfray_fixture_test(test_delaunay_cube delaunay VFRAY_DELAUNAY_SNAPSHOT)

# Blunt Fin: vfray-convert's test writes the acceptance scene's snapshot from the shared
# data (a fixture, Testing/Tools); test_bluntfin skips when there is none.
vfray_fixture_test(test_bluntfin bluntfin VFRAY_BLUNTFIN_SNAPSHOT)
