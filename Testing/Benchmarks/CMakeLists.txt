add_executable(vfray-bench vfray_bench.cpp image_io.cpp)
target_link_libraries(vfray-bench PRIVATE vfray_core vfray_reference OpenMP::OpenMP_CXX)
target_compile_options(vfray-bench PRIVATE ${VFRAY_WARNINGS})
include(GNUInstallDirs)
install(TARGETS vfray-bench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# Its choices take any of a table row's names (--list exits after the options before it
# parsed), and an unknown one is refused with the names it could have been.
add_test(NAME vfray-bench.names COMMAND vfray-bench --integration psitable --integration "Psi Table"
  --backend OpenMP --schedule Face --list integration)
set_tests_properties(vfray-bench.names PROPERTIES LABELS core FAIL_REGULAR_EXPRESSION "unknown")
add_test(NAME vfray-bench.unknown-name COMMAND vfray-bench --integration nope)
set_tests_properties(vfray-bench.unknown-name PROPERTIES LABELS core
  PASS_REGULAR_EXPRESSION "unknown integration mode 'nope' \\(exact, ")

# vfray-encoding: the bytes per tet of more compact topologies, measured on the host.
# Its test checks that it counts the current layout's bytes as the layout does.
add_executable(vfray-encoding vfray_encoding.cpp)
target_link_libraries(vfray-encoding PRIVATE vfray_core)
target_compile_options(vfray-encoding PRIVATE ${VFRAY_WARNINGS})
add_test(NAME vfray-encoding.default COMMAND vfray-encoding --scene default --n 8)
# A layer of 6,400 cells: neighbours 38,400 tets apart, so wide records.
add_test(NAME vfray-encoding.wide COMMAND vfray-encoding --scene default --n 40)
set_tests_properties(vfray-encoding.default vfray-encoding.wide PROPERTIES LABELS core)

# --direct (a grid layout) draws the image that the same grid's mesh through buildLayout
# draws, byte for byte; a grid past 32-bit tet ids is refused before anything is made.
set(_vfray_direct_args --backend openmp --scene default --n 6 --size 48x40 --frames 1 --warmup 0)
add_test(NAME vfray-bench.direct COMMAND sh -c
  "b=$1; shift; \"$b\" \"$@\" --image direct-mesh.pfm && \"$b\" \"$@\" --direct --image direct-grid.pfm && cmp direct-mesh.pfm direct-grid.pfm"
  sh $<TARGET_FILE:vfray-bench> ${_vfray_direct_args})
add_test(NAME vfray-bench.direct.refused COMMAND vfray-bench --scene default --direct --n 600)
set_tests_properties(vfray-bench.direct vfray-bench.direct.refused PROPERTIES LABELS core)
set_tests_properties(vfray-bench.direct.refused PROPERTIES
  PASS_REGULAR_EXPRESSION "5184000000 tets exceed the layout's limit of 4294967295")

# Out of memory (a virtual-memory limit): an error naming what ran out, never an abort,
# for the frame's image, the layout build and mesh refinement.
set(_vfray_oom ${CMAKE_CURRENT_SOURCE_DIR}/under_memory_limit.sh)
add_test(NAME vfray-bench.out_of_memory.frame COMMAND ${_vfray_oom} 3000000
  "frame: out of host memory for a 40000 x 40000 image"
  $<TARGET_FILE:vfray-bench> --backend openmp --size 40000x40000 --frames 1 --warmup 0 --n 4)
add_test(NAME vfray-bench.out_of_memory.layout COMMAND ${_vfray_oom} 4500000
  "mesh: out of host memory building the layout of 50331648 tets"
  $<TARGET_FILE:vfray-bench> --backend openmp --size 64x64 --frames 1 --warmup 0 --n 16 --refine 3)
# Which of the refinements is refused depends on how much of the limit the process maps
# before it starts (more where a CUDA driver is loaded): any, with its own count.
add_test(NAME vfray-bench.out_of_memory.refine COMMAND ${_vfray_oom} 3000000
  "refine8: out of host memory for [0-9]* tets"
  $<TARGET_FILE:vfray-bench> --backend openmp --size 64x64 --frames 1 --warmup 0 --n 16 --refine 4)
# They run alone for their memory (each up to its limit of 3 to 4.5 GB), not a display.
set_tests_properties(vfray-bench.out_of_memory.frame vfray-bench.out_of_memory.layout
  vfray-bench.out_of_memory.refine PROPERTIES LABELS core RUN_SERIAL ON)

# vfray-demo (make demo): the default scene through vtkVFRayMapper and VTK's own
# unstructured-grid mappers, each against the reference renderer.
if(TARGET VFRay::vtkVFRayMapper AND TARGET VTK::RenderingVolumeOpenGL2)
  set(_vfray_demo_vtk VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral VTK::FiltersSources
    VTK::IOParallel VTK::IOXML VTK::IOImage VTK::ImagingCore VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)
  add_executable(vfray-demo vfray_demo.cxx)
  target_include_directories(vfray-demo PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Mapper)
  target_link_libraries(vfray-demo PRIVATE VFRay::vtkVFRayMapper vfray_core vfray_reference ${_vfray_demo_vtk})
  target_compile_options(vfray-demo PRIVATE ${VFRAY_WARNINGS})
  vtk_module_autoinit(TARGETS vfray-demo MODULES ${_vfray_demo_vtk})
  # vfray-mappers (make bench): every mapper on every scene against the reference.
  add_executable(vfray-mappers vfray_mappers.cxx)
  target_include_directories(vfray-mappers PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Mapper)
  target_link_libraries(vfray-mappers PRIVATE VFRay::vtkVFRayMapper vfray_core vfray_reference
    ${_vfray_demo_vtk} VTK::FiltersCore)
  target_compile_options(vfray-mappers PRIVATE ${VFRAY_WARNINGS})
  vtk_module_autoinit(TARGETS vfray-mappers MODULES ${_vfray_demo_vtk} VTK::FiltersCore)
  # vfray-window: the window frame beyond the ray casting, with the float display and the
  # 8-bit one through the host and kept on the GPU, side by side.
  add_executable(vfray-window vfray_window.cxx)
  target_include_directories(vfray-window PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Mapper)
  target_link_libraries(vfray-window PRIVATE VFRay::vtkVFRayMapper vfray_core vfray_reference ${_vfray_demo_vtk})
  target_compile_options(vfray-window PRIVATE ${VFRAY_WARNINGS})
  vtk_module_autoinit(TARGETS vfray-window MODULES ${_vfray_demo_vtk})
  # vfray-mpi: one volume over several MPI ranks, each on its own device, composited by
  # VTK's own classes (vtkPDistributedDataFilter, vtkCompositeRGBAPass); where VTK has them.
  set(_vfray_mpi_vtk VTK::ParallelMPI VTK::FiltersParallel VTK::FiltersParallelDIY2 VTK::RenderingParallel VTK::IOImage)
  set(_vfray_mpi ON)
  foreach(_m IN LISTS _vfray_mpi_vtk)
    if(NOT TARGET ${_m})
      set(_vfray_mpi OFF)
    endif()
  endforeach()
  if(_vfray_mpi)
    add_executable(vfray-mpi vfray_mpi.cxx)
    # The mapper's tests' scenes, and its private input conversion (mapper_input.h).
    target_include_directories(vfray-mpi PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Mapper ${PROJECT_SOURCE_DIR}/vtkVFRayMapper)
    target_link_libraries(vfray-mpi PRIVATE VFRay::vtkVFRayMapper vfray_core vfray_reference ${_vfray_demo_vtk}
      ${_vfray_mpi_vtk})
    target_compile_options(vfray-mpi PRIVATE ${VFRAY_WARNINGS})
    vtk_module_autoinit(TARGETS vfray-mpi MODULES ${_vfray_demo_vtk} ${_vfray_mpi_vtk})
    find_program(VFRAY_MPIEXEC mpiexec)
    if(BUILD_TESTING AND VFRAY_MPIEXEC)
      # 2, 4 and 8 ranks against 1, every pixel off the silhouette within the
      # compositing's rounding (mpi_ranks.sh says why): the C shell, and Blunt Fin x8,
      # refined after the split (skipped without the data). All ranks of a test share its
      # X server.
      set(_vfray_mpi_args --size 128 --frames 2 --warmup 0 --threads 1)
      vfray_add_x_test(vfray-mpi.ranks COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks.sh $<TARGET_FILE:vfray-mpi>
        ${VFRAY_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/vfray-mpi-ranks "2 4 8" --scene default ${_vfray_mpi_args})
      vfray_add_x_test(vfray-mpi.ranks.bluntfin COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks.sh
        $<TARGET_FILE:vfray-mpi> ${VFRAY_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/vfray-mpi-ranks-bluntfin "4 8"
        --scene bluntfin --bluntfin "${VFRAY_BLUNTFIN_DIR}" --refine 1 ${_vfray_mpi_args})
      set_tests_properties(vfray-mpi.ranks vfray-mpi.ranks.bluntfin PROPERTIES LABELS vtk SKIP_RETURN_CODE 77
        PROCESSORS 2 TIMEOUT 300)
    endif()
  endif()
  if(BUILD_TESTING)
    # It runs and prints its table (small and short; make demo runs it at 512x512).
    vfray_add_x_test(vfray-demo.small COMMAND vfray-demo --size 64 --frames 1 --vtk-frames 1
      --out "${CMAKE_CURRENT_BINARY_DIR}/vfray-demo-small")
    set_tests_properties(vfray-demo.small PROPERTIES LABELS vtk
      PASS_REGULAR_EXPRESSION "vtkUnstructuredGridVolumeRayCastMapper \\(Bunyk\\) +[0-9]")
    # make bench's tool and report on a tiny window: every mapper's rows in the CSV.
    vfray_add_x_test(vfray-mappers.small COMMAND ${VFRAY_PYTHON}
      ${CMAKE_CURRENT_SOURCE_DIR}/test_mappers.py $<TARGET_FILE:vfray-mappers>
      ${CMAKE_CURRENT_SOURCE_DIR}/bench_report.py ${CMAKE_CURRENT_BINARY_DIR}/vfray-mappers-small)
    set_tests_properties(vfray-mappers.small PROPERTIES LABELS "vtk;python" TIMEOUT 240)
    # It runs and prints both displays' rows, the 8-bit one drawn in 8 bits.
    vfray_add_x_test(vfray-window.small COMMAND vfray-window --scene default --sizes 24,32 --frames 2 --warmup 1)
    set_tests_properties(vfray-window.small PROPERTIES LABELS vtk
      PASS_REGULAR_EXPRESSION "\nfloat( +[0-9.]+)+\n8-bit host( +[0-9.]+)+\n8-bit GPU( +[0-9.]+)+"
      FAIL_REGULAR_EXPRESSION "not 8-bit")
  endif()
endif()
