# The independent reference renderer, vfray-bench, the VTK converter and the tests.
add_subdirectory(Reference)
add_subdirectory(Benchmarks)
if(VTK_FOUND)
  add_subdirectory(Tools)
endif()
if(BUILD_TESTING)
  add_subdirectory(Core)
endif()
