# synthetic/: the synthetic speaker (espeak-ng speech, grammar, style, gesture rules).
file(GLOB synthetic_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vkg_synthetic ${synthetic_sources})
vkg_target_defaults(vkg_synthetic)
target_link_libraries(vkg_synthetic PUBLIC vkg_body vkg_audio vkg_io Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
