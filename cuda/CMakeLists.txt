# The kernel library: VTK-free layout, transfer function, camera, per-ray code, and the
# OpenMP and CUDA backends. Per-ray code lives in headers (VFRAY_HD) so both backends
# compile the same functions, with the host compiler and with nvcc.
add_library(vfray_core_headers INTERFACE)
target_include_directories(vfray_core_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vfray_core_headers INTERFACE glm::glm)
target_compile_definitions(vfray_core_headers INTERFACE GLM_FORCE_XYZW_ONLY)
# No fused multiply-adds in host code that includes the per-ray headers: a compiler free
# to contract (Clang by default, GCC with -ffp-contract=fast, either with -march=native)
# fuses each inlined site its own way, and images then depend on which schedule or
# specialisation traced a ray. Device code keeps them apart with math::mulRn.
target_compile_options(vfray_core_headers INTERFACE
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU,Clang>>:-ffp-contract=off>)

add_library(vfray_core STATIC
  src/backend_openmp.cpp
  src/camera.cpp
  src/compact_topology.cpp
  src/device_choice.cpp
  src/enum_table.cpp
  src/frame_params.cpp
  src/frame_pipeline.cpp
  src/generate.cpp
  src/grid_layout.cpp
  src/host_memory.cpp
  src/layout.cpp
  src/psi_table.cpp
  src/renderer.cpp
  src/scene.cpp
  src/trace_packets_averaged.cpp
  src/trace_packets_exact.cpp
  src/trace_packets_psitable.cpp
  src/transfer_function.cpp)
# The OpenMP backend's packets (packet_tracer.h, one file per row of kIntegrationModes)
# are vectors of 8 floats, which GCC warns a baseline x86-64 passes otherwise than AVX
# does; they never cross a call that is not inlined.
set_source_files_properties(src/trace_packets_averaged.cpp src/trace_packets_exact.cpp src/trace_packets_psitable.cpp
  PROPERTIES
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)
target_link_libraries(vfray_core PUBLIC vfray_core_headers PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(vfray_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${VFRAY_WARNINGS}>)

if(VFRAY_HAVE_CUDA)
  target_sources(vfray_core PRIVATE
    src/backend_cuda.cu
    src/frame_kernels.cu
    # Stage 3c's pixel kernels, one file per row of kIntegrationModes.
    src/trace_pixels_averaged.cu
    src/trace_pixels_exact.cu
    src/trace_pixels_psitable.cu)
  # The runtime linked statically: a machine without the toolkit runs the library, and
  # one without a driver gets a clear message from cudaUsable().
  target_link_libraries(vfray_core PRIVATE CUDA::cudart_static)
  target_compile_options(vfray_core PRIVATE
    # 20012: GLM 0.9.9 marks defaulted members __host__ __device__, which nvcc notes.
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012
      -Xcompiler=-Wall,-Wextra>)
  set_target_properties(vfray_core PROPERTIES CUDA_RUNTIME_LIBRARY Static)
else()
  target_sources(vfray_core PRIVATE src/backend_cuda_unavailable.cpp)
endif()
