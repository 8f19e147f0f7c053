# metrics/: motion metrics on the posed joints and face, the evaluation table and the verdict.
file(GLOB metrics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vkg_metrics ${metrics_sources})
vkg_target_defaults(vkg_metrics)
target_link_libraries(vkg_metrics PUBLIC vkg_speaker vkg_body vkg_audio vkg_io Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
