cmake_minimum_required(VERSION 3.20)
project(VFRay VERSION 0.1.0 LANGUAGES C CXX)

# VFRAY_CORE_ONLY: the kernel library, its tests and vfray-bench, without VTK or
# ParaView (how it builds on the GPU machine).
option(VFRAY_CORE_ONLY "Build only the VTK-free kernel library, its tests and vfray-bench" OFF)
option(VFRAY_ENABLE_CUDA "Compile the CUDA code when nvcc is found" ON)
option(BUILD_TESTING "Build the tests" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
# GLM: its CMake package where installed, else a header folder (VFRAY_GLM_INCLUDE_DIR,
# for example GLM carried to the GPU machine).
find_package(glm CONFIG QUIET)
if(NOT TARGET glm::glm)
  find_path(VFRAY_GLM_INCLUDE_DIR glm/glm.hpp PATHS ${CMAKE_SOURCE_DIR}/.glm REQUIRED)
  add_library(glm::glm INTERFACE IMPORTED)
  set_target_properties(glm::glm PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${VFRAY_GLM_INCLUDE_DIR})
endif()

set(VFRAY_HAVE_CUDA OFF)
if(VFRAY_ENABLE_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      # Real code for Turing through Hopper (sm_80 code runs on 8.6 and 8.9 cards too),
      # plus PTX for newer cards. Each arch compiles every specialised kernel.
      set(CMAKE_CUDA_ARCHITECTURES 75-real 80-real 90-real 90-virtual)
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(VFRAY_HAVE_CUDA ON)
  endif()
endif()

# Python tests and scripts use the system Python, where python3-paraview lives; VTK's
# Python wrapping of the mapper must build against the same interpreter.
set(VFRAY_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with vtkmodules and scipy")

if(NOT VFRAY_CORE_ONLY)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS "${VFRAY_PYTHON}")
    set(Python3_EXECUTABLE "${VFRAY_PYTHON}")
  endif()
  # The SDKs VF-Ray builds against, and their differences.
  include(vtkVFRayMapper/platform.cmake)
  vfray_find_vtk(
    COMPONENTS CommonCore CommonDataModel FiltersCore FiltersGeneral IOLegacy IOXML IOParallel RenderingCore
    OPTIONAL_COMPONENTS RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2 InteractionStyle
      TestingRendering IOImage Python WrappingPythonCore)
  if(VTK_FOUND)
    # ParaView's package finds VTK again with its own components, so keep this list.
    set(VFRAY_VTK_LIBRARIES ${VTK_LIBRARIES})
    message(STATUS "VF-Ray: VTK ${VTK_VERSION} found")
  else()
    message(STATUS "VF-Ray: VTK not found; building the kernel library only")
  endif()
endif()

set(VFRAY_WARNINGS -Wall -Wextra)

# Real data for tests and benchmarks, beside the checkout; tests skip without it.
set(VFRAY_BLUNTFIN_DIR "${PROJECT_SOURCE_DIR}/../shared/data/bluntfin" CACHE PATH
  "Folder with Blunt Fin's bluntfinxyz.bin and bluntfinq.bin")

add_subdirectory(cuda)

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    # Where no GoogleTest package is installed (the GPU machine), its sources carried into
    # .gtest/ (Debian's /usr/src/googletest) build with the project.
    if(NOT EXISTS "${PROJECT_SOURCE_DIR}/.gtest/CMakeLists.txt")
      message(FATAL_ERROR "GoogleTest not found: install libgtest-dev (setup.sh does), or put its sources in .gtest/")
    endif()
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory("${PROJECT_SOURCE_DIR}/.gtest" "${PROJECT_BINARY_DIR}/googletest" EXCLUDE_FROM_ALL)
    if(NOT TARGET GTest::gtest_main)
      add_library(GTest::gtest_main ALIAS gtest_main)
    endif()
  endif()
endif()
# The VTK mapper: a VTK module, Python-wrapped as the package `vfray`.
if(VTK_FOUND AND TARGET VTK::RenderingVolume AND TARGET VTK::RenderingOpenGL2)
  include(vtkVFRayMapper/module.cmake)
elseif(VTK_FOUND)
  message(STATUS "VF-Ray: VTK lacks RenderingVolume or RenderingOpenGL2; vtkVFRayMapper not built")
endif()

# The ParaView plugin VFRay, where ParaView's SDK is found.
option(VFRAY_ENABLE_PARAVIEW "Build the ParaView plugin when ParaView is found" ON)
set(VFRAY_HAVE_PARAVIEW OFF)
if(VFRAY_ENABLE_PARAVIEW AND TARGET VFRay::vtkVFRayMapper)
  # The plugin's GUI part (plugin/CMakeLists.txt) needs ParaView's Qt client and Qt's
  # development files; found here, where VTK's and ParaView's targets are.
  # Its libraries link VTK modules whose own packages the first find of VTK did not look
  # for (setup.sh names them).
  vfray_find_qt()
  set(_vfray_paraview_optional)
  if(VFRAY_QT_FOUND)
    vfray_find_vtk(OPTIONAL_COMPONENTS libxml2 hdf5 netcdf xdmf3 GUISupportQt)
    set(_vfray_paraview_optional OPTIONAL_COMPONENTS pqComponents)
  endif()
  vfray_find_paraview(COMPONENTS RemotingViews ${_vfray_paraview_optional})
  if(ParaView_FOUND)
    include(plugin/plugin.cmake)
  endif()
endif()

add_subdirectory(Testing)

if(NOT VFRAY_CORE_ONLY)
  include(plugin/package.cmake)
endif()

message(STATUS "VF-Ray: CUDA ${VFRAY_HAVE_CUDA}, core only ${VFRAY_CORE_ONLY}, ParaView plugin ${VFRAY_HAVE_PARAVIEW}")
