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

# make-speaker's bad inputs: one error line each, naming what is wrong.
vkg_add_cli_failure_test(speaker_cli_bad_minutes REGEX "--minutes must be in .0, 600., got 0"
                         ARGS make-speaker --out bad_speaker --minutes 0)
vkg_add_cli_failure_test(speaker_cli_missing_model REGEX "nowhere\\.npz"
                         ARGS make-speaker --out bad_speaker --minutes 0.1
                              --model ${CMAKE_CURRENT_SOURCE_DIR}/nowhere.npz)
vkg_add_cli_failure_test(speaker_cli_out_is_a_file REGEX "CMakeLists\\.txt: exists and is not a folder"
                         ARGS make-speaker --out ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
vkg_add_cli_failure_test(speaker_cli_no_espeak REGEX "needs the Debian package espeak-ng"
                         ARGS make-speaker --out no_espeak_speaker --minutes 0.1
                         ENV PATH=/nonexistent)
vkg_add_cli_failure_test(speaker_cli_folder_holds_a_speaker REGEX "existing_speaker: already holds a speaker \\(speaker\\.json\\)"
                         ARGS make-speaker --out ${CMAKE_CURRENT_SOURCE_DIR}/data/existing_speaker --minutes 0.1)

# evaluate's bad inputs (InputErrors: exit code 2).
vkg_add_cli_failure_test(speaker_cli_evaluate_missing REGEX "nowhere\\.npz: no such file" CODE 2
                         ARGS evaluate --reference nowhere.npz --motion nowhere.npz)
vkg_add_cli_failure_test(speaker_cli_evaluate_empty_folder
                         REGEX "speaker: no motion \\.npz files" CODE 2
                         ARGS evaluate --reference ${CMAKE_CURRENT_SOURCE_DIR}
                              --motion ${CMAKE_CURRENT_SOURCE_DIR})
