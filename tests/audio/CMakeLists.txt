add_library(vkg_audio_test_signals STATIC signals.cpp)
vkg_target_defaults(vkg_audio_test_signals)
target_link_libraries(vkg_audio_test_signals PUBLIC PkgConfig::SNDFILE)

vkg_add_test(audio_test
  SOURCES clock_test.cpp decode_test.cpp features_test.cpp resample_test.cpp
  LIBS vkg_audio vkg_audio_test_signals)
