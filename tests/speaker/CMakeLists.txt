# One test executable per part of speaker/ (synthetic speaker, dataset, metrics), each
# present once its sources are.
foreach(part synthetic dataset metrics)
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}*_test.cpp)
  if(part_sources)
    vkg_add_test(speaker_${part}_test SOURCES ${part_sources}
      LIBS vkg_speaker vkg_body_test_common)
  endif()
endforeach()
