# speaker/: a speaker's data between body/ + audio/ and nn/: the synthetic speaker, the
# training dataset (clips -> normalised parameter windows and back) and the motion metrics.
file(GLOB speaker_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(speaker_sources)
  add_library(vkg_speaker ${speaker_sources})
  vkg_target_defaults(vkg_speaker)
  target_link_libraries(vkg_speaker PUBLIC vkg_body vkg_audio vkg_io Eigen3::Eigen
    PRIVATE nlohmann_json::nlohmann_json)
endif()
