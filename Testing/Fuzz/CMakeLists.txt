# The snapshot reader's fuzzer (libFuzzer) and the generator of its seed corpus: a
# project of its own, which fuzz_snapshot.sh configures with Clang whatever compiler the
# main build uses. It compiles only the kernel library's sources that the fuzzer
# reaches, under AddressSanitizer and UndefinedBehaviorSanitizer: the whole library so
# built takes minutes on two cores.
cmake_minimum_required(VERSION 3.20)
project(VFRayFuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(glm CONFIG QUIET)
if(NOT TARGET glm::glm)
  find_path(VFRAY_GLM_INCLUDE_DIR glm/glm.hpp PATHS ${CMAKE_CURRENT_SOURCE_DIR}/../../.glm REQUIRED)
  add_library(glm::glm INTERFACE IMPORTED)
  set_target_properties(glm::glm PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${VFRAY_GLM_INCLUDE_DIR})
endif()

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
set(core ${CMAKE_CURRENT_SOURCE_DIR}/../../cuda)
# readSnapshot, buildLayout, TFTable and Camera::fromDesc, and what they call;
# generate.cpp for the corpus' meshes.
add_library(vfray_fuzz_core STATIC
  ${core}/src/camera.cpp
  ${core}/src/compact_topology.cpp
  ${core}/src/generate.cpp
  ${core}/src/host_memory.cpp
  ${core}/src/layout.cpp
  ${core}/src/scene.cpp
  ${core}/src/transfer_function.cpp)
target_include_directories(vfray_fuzz_core PUBLIC ${core}/include)
target_compile_definitions(vfray_fuzz_core PUBLIC GLM_FORCE_XYZW_ONLY)
target_compile_options(vfray_fuzz_core PUBLIC -ffp-contract=off ${sanitizers} -Wall -Wextra
  PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(vfray_fuzz_core PUBLIC glm::glm OpenMP::OpenMP_CXX)
target_link_options(vfray_fuzz_core PUBLIC ${sanitizers})

add_executable(fuzz_snapshot fuzz_snapshot.cpp)
target_compile_options(fuzz_snapshot PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_snapshot PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_snapshot PRIVATE vfray_fuzz_core)

add_executable(make_corpus make_corpus.cpp)
target_link_libraries(make_corpus PRIVATE vfray_fuzz_core)
