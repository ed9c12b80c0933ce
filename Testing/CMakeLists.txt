# The independent reference renderer, vfray-bench, the VTK converter and the tests.
add_subdirectory(Reference)
add_subdirectory(Benchmarks)
if(VTK_FOUND)
  add_subdirectory(Tools)
endif()
if(BUILD_TESTING)
  add_subdirectory(Core)
  # Every relative link of the documentation resolves, and nothing cites a file outside
  # the repository.
  if(EXISTS /usr/bin/python3)
    add_test(NAME doc_links COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_links.py
      ${PROJECT_SOURCE_DIR})
    set_tests_properties(doc_links PROPERTIES LABELS core)
  endif()
endif()
if(BUILD_TESTING AND TARGET VFRay::vtkVFRayMapper)
  add_subdirectory(Mapper)
endif()
if(BUILD_TESTING AND VFRAY_HAVE_PARAVIEW)
  add_subdirectory(ParaView)
endif()

# The sources as .clang-format has them (clang-format 14; skipped where it is missing).
if(BUILD_TESTING)
  add_test(NAME FormatCheck COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(FormatCheck PROPERTIES LABELS core SKIP_RETURN_CODE 77)
endif()
