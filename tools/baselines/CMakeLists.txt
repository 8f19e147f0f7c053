# vkgesture-baselines (vkgesture_baselines.cpp, README.md): the bench's GPU rows beside
# Eigen and PyTorch on this CPU. A developer tool, kept out of the vkgesture binary: its
# Eigen code is built for this host only and it runs a Python script of the source tree.
find_package(OpenMP REQUIRED)
add_executable(vkgesture-baselines vkgesture_baselines.cpp eigen_baseline.cpp
                                   pytorch_baseline.cpp)
vkg_target_defaults(vkgesture-baselines)
# The Eigen baseline runs at the host CPU's best (AVX-512 where present) on all cores (OpenMP;
# OMP_NUM_THREADS sets them). VKG_BASELINES_ARCH=x86-64-v3 builds it as an AVX2 machine would,
# beside lavapipe under GALLIUM_OVERRIDE_CPU_CAPS=avx (docs/benchmarks.md).
# GCC 12 reports false maybe-uninitialized warnings inside its AVX-512 intrinsics headers.
set(VKG_BASELINES_ARCH native CACHE STRING "-march of the Eigen baseline")
set_source_files_properties(eigen_baseline.cpp PROPERTIES
  COMPILE_OPTIONS "-march=${VKG_BASELINES_ARCH};-fopenmp;-Wno-maybe-uninitialized"
  COMPILE_DEFINITIONS "VKG_BASELINES_ARCH=\"${VKG_BASELINES_ARCH}\"")
target_link_libraries(vkgesture-baselines PRIVATE vkg_bench OpenMP::OpenMP_CXX Eigen3::Eigen)
# The PyTorch script and the model it imports, copied beside the executable (its default
# script), so that the binary names no source path and a build folder is self-contained.
foreach(script pytorch_baseline.py audio2gestures.py)
  configure_file(${PROJECT_SOURCE_DIR}/python/${script}
                 ${CMAKE_CURRENT_BINARY_DIR}/python/${script} COPYONLY)
endforeach()
