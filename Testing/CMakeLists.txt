# The independent reference renderer, vfray-bench, the VTK converter and the tests.

# vfray_add_x_test(NAME COMMAND PROGRAM ARGS...): a test that opens a window. It runs on
# an X server of its own (Benchmarks/own_xvfb.sh: Xvfb on a free display, with its own
# cookie and -noreset, stopped when the test ends), so tests that open windows run side
# by side, never on a server that another test's start or end could reset, and ctest
# needs no X server around it. A target's name as PROGRAM stands for its file.
set(VFRAY_OWN_X "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/own_xvfb.sh")
function(vfray_add_x_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "COMMAND")
  set(command ${arg_COMMAND})
  list(GET command 0 program)
  if(TARGET "${program}")
    list(REMOVE_AT command 0)
    list(PREPEND command "$<TARGET_FILE:${program}>")
  endif()
  add_test(NAME ${name} COMMAND "${VFRAY_OWN_X}" ${command})
endfunction()

add_subdirectory(Reference)
add_subdirectory(Benchmarks)
if(VTK_FOUND)
  add_subdirectory(Tools)
endif()
# The build that SanitizedHostBuild (Core) and SanitizedMapperBuild (Mapper) share.
set(VFRAY_SANITIZED_BUILD_DIR "${CMAKE_CURRENT_BINARY_DIR}/sanitized")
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

# The snapshot reader's fuzzer (Fuzz/fuzz_snapshot.sh): built with Clang in a tree of its
# own, then 30 s from a fixed seed over the committed corpus and regression inputs;
# skipped (77) where Clang cannot build a libFuzzer target.
if(BUILD_TESTING)
  add_test(NAME FuzzSnapshot COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/Fuzz/fuzz_snapshot.sh ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/fuzz-snapshot 30)
  set_tests_properties(FuzzSnapshot PROPERTIES LABELS "core;host" SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 900)
endif()

# The sources as .clang-format has them (clang-format 14; skipped where it is missing).
if(BUILD_TESTING)
  add_test(NAME FormatCheck COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(FormatCheck PROPERTIES LABELS "core;host" SKIP_RETURN_CODE 77)
endif()
