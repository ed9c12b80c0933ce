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
