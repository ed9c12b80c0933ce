add_executable(vfray-bench vfray_bench.cpp image_io.cpp)
target_link_libraries(vfray-bench PRIVATE vfray_core vfray_reference OpenMP::OpenMP_CXX)
target_compile_options(vfray-bench PRIVATE ${VFRAY_WARNINGS})
