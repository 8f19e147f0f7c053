# speaker/: a speaker's training data between body/ + audio/ and the network: clips, the
# dataset and its splits, the bases, normalisation and the per-frame motion vector.
file(GLOB speaker_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vkg_speaker ${speaker_sources})
vkg_target_defaults(vkg_speaker)
target_link_libraries(vkg_speaker PUBLIC vkg_body vkg_audio vkg_io Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
