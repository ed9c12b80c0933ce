# The kernel library: VTK-free layout, transfer function, camera, per-ray code, and the
# OpenMP backend. Per-ray code lives in headers (VFRAY_HD) so the CUDA backend compiles
# the same functions with nvcc.
add_library(vfray_core_headers INTERFACE)
target_include_directories(vfray_core_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vfray_core_headers INTERFACE glm::glm)
target_compile_definitions(vfray_core_headers INTERFACE GLM_FORCE_XYZW_ONLY)

add_library(vfray_core STATIC
  src/camera.cpp
  src/generate.cpp
  src/layout.cpp
  src/render_openmp.cpp
  src/scene.cpp
  src/transfer_function.cpp)
target_link_libraries(vfray_core PUBLIC vfray_core_headers PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(vfray_core PRIVATE ${VFRAY_WARNINGS})

if(VFRAY_HAVE_CUDA)
  # The shared per-ray code must compile for the device; the CUDA backend proper builds
  # on this object library.
  add_library(vfray_cuda_kernels OBJECT src/trace_kernel.cu)
  target_link_libraries(vfray_cuda_kernels PRIVATE vfray_core_headers)
  target_compile_options(vfray_cuda_kernels PRIVATE
    # 20012: GLM 0.9.9 marks defaulted members __host__ __device__, which nvcc notes.
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012 -Xcompiler=-Wall,-Wextra>)
endif()
