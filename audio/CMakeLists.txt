# GLOBAL: the tests write their WAV fixtures with libsndfile too.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET GLOBAL sndfile)
find_package(OpenCV REQUIRED COMPONENTS core)

add_library(vkg_audio
  analysis.cpp decode.cpp feature_track.cpp features.cpp import.cpp onsets.cpp pitch.cpp
  prosody.cpp resample.cpp write_wav.cpp)
vkg_target_defaults(vkg_audio)
target_include_directories(vkg_audio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vkg_audio PUBLIC vkg_io PRIVATE PkgConfig::SNDFILE ${OpenCV_LIBS})
