file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
# The bench's GPU rows and its runner: `vkgesture bench`, and vkgesture-baselines
# (baselines/), which sets CPU baselines that are no part of the product beside them.
add_library(vkg_bench STATIC ${bench_sources})
vkg_target_defaults(vkg_bench)
target_link_libraries(vkg_bench PUBLIC CLI11::CLI11 benchmark::benchmark
                                       nlohmann_json::nlohmann_json)
# The commands as an object library: the vkgesture binary, and the test that walks the
# command line (tests/cli/command_line_test.cpp).
add_library(vkg_cli OBJECT app.cpp clip_list.cpp file_options.cpp shaped_motion.cpp ${command_sources})
add_executable(vkgesture vkgesture.cpp)
vkg_target_defaults(vkg_cli)
vkg_target_defaults(vkgesture)
target_link_libraries(vkg_cli PUBLIC CLI11::CLI11 benchmark::benchmark nlohmann_json::nlohmann_json)
target_link_libraries(vkg_cli PUBLIC vkg_bench)
foreach(lib vkg_io vkg_runtime vkg_conformance vkg_nn vkg_audio vkg_body vkg_speaker vkg_metrics
            vkg_synthetic vkg_gesture vkg_fitting vkg_render vkg_pipeline vkg_interchange)
  if(TARGET ${lib})
    target_link_libraries(vkg_bench PUBLIC ${lib})
    target_link_libraries(vkg_cli PUBLIC ${lib})
  endif()
endforeach()
target_link_libraries(vkgesture PRIVATE vkg_cli)
add_subdirectory(baselines)
