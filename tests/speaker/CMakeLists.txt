# Small smooth motions and speech-like WAVs shared by the dataset and metrics suites.
add_library(vkg_speaker_test_clips STATIC clip_maker.cpp)
vkg_target_defaults(vkg_speaker_test_clips)
target_link_libraries(vkg_speaker_test_clips PUBLIC vkg_body vkg_audio_test_signals)

# One test executable per part of speaker/ (synthetic speaker, dataset, metrics), each
# present once its sources are.
foreach(part synthetic dataset metrics)
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}*_test.cpp)
  if(part_sources)
    vkg_add_test(speaker_${part}_test SOURCES ${part_sources}
      LIBS vkg_speaker vkg_body_test_common vkg_speaker_test_clips)
  endif()
endforeach()
