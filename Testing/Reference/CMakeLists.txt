# The independent float64 reference renderer (no code shared with the kernel library:
# only the plain data structs of vfray/scene.h) and its tests.
add_library(vfray_reference STATIC
  ref_analytic.cpp
  ref_binning.cpp
  ref_camera.cpp
  ref_quadrature.cpp
  ref_tet.cpp
  ref_transfer.cpp
  reference_renderer.cpp)
target_include_directories(vfray_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vfray_reference PUBLIC vfray_core_headers OpenMP::OpenMP_CXX glm::glm)
target_compile_options(vfray_reference PRIVATE ${VFRAY_WARNINGS})

if(BUILD_TESTING)
  add_executable(test_reference test_reference.cpp)
  target_link_libraries(test_reference PRIVATE vfray_reference GTest::gtest_main)
  target_compile_options(test_reference PRIVATE ${VFRAY_WARNINGS})
  include(GoogleTest)
  gtest_discover_tests(test_reference)
endif()
