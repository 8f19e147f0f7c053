file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
# The commands as an object library: the vkgesture binary, and the test that walks the
# command line (tests/cli/command_line_test.cpp).
add_library(vkg_cli OBJECT app.cpp file_options.cpp ${command_sources} ${bench_sources})
add_executable(vkgesture vkgesture.cpp)
# The Eigen baseline runs at the host CPU's best (AVX-512 where present) on all cores.
# GCC 12 reports false maybe-uninitialized warnings inside its AVX-512 intrinsics headers.
find_package(OpenMP REQUIRED)
set_source_files_properties(bench/eigen_baseline.cpp PROPERTIES
  COMPILE_OPTIONS "-march=native;-fopenmp;-Wno-maybe-uninitialized")
target_link_libraries(vkg_cli PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
vkg_target_defaults(vkg_cli)
vkg_target_defaults(vkgesture)
target_link_libraries(vkg_cli PUBLIC CLI11::CLI11 benchmark::benchmark nlohmann_json::nlohmann_json)
# The PyTorch baseline script the model rows run (VKG_PYTORCH_BASELINE overrides it).
set_source_files_properties(bench/pytorch_baseline.cpp PROPERTIES COMPILE_DEFINITIONS
  "VKG_PYTORCH_BASELINE_SCRIPT=\"${PROJECT_SOURCE_DIR}/tools/bench/pytorch_baseline.py\"")
foreach(lib vkg_io vkg_runtime vkg_conformance vkg_nn vkg_audio vkg_body vkg_speaker vkg_metrics
            vkg_synthetic vkg_gesture vkg_fitting vkg_render vkg_pipeline)
  if(TARGET ${lib})
    target_link_libraries(vkg_cli PUBLIC ${lib})
  endif()
endforeach()
target_link_libraries(vkgesture PRIVATE vkg_cli)
