file(GLOB synthetic_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vkg_add_test(synthetic_test SOURCES ${synthetic_test_sources}
  LIBS vkg_synthetic vkg_speaker vkg_body_test_common vkg_speaker_test_clips)

# make-speaker's bad inputs: one error line each, naming what is wrong.
vkg_add_cli_failure_test(synthetic_cli_bad_minutes REGEX "--minutes must be in .0, 600., got 0"
                         ARGS make-speaker --out bad_speaker --minutes 0)
vkg_add_cli_failure_test(synthetic_cli_missing_model REGEX "nowhere\\.npz"
                         ARGS make-speaker --out bad_speaker --minutes 0.1
                              --model ${CMAKE_CURRENT_SOURCE_DIR}/nowhere.npz)
vkg_add_cli_failure_test(synthetic_cli_out_is_a_file REGEX "CMakeLists\\.txt: exists and is not a folder"
                         ARGS make-speaker --out ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
vkg_add_cli_failure_test(synthetic_cli_no_espeak REGEX "needs the Debian package espeak-ng"
                         ARGS make-speaker --out no_espeak_speaker --minutes 0.1
                         ENV PATH=/nonexistent)
vkg_add_cli_failure_test(synthetic_cli_folder_holds_a_speaker REGEX "existing_speaker: already holds a speaker \\(speaker\\.json\\)"
                         ARGS make-speaker --out ${CMAKE_CURRENT_SOURCE_DIR}/data/existing_speaker --minutes 0.1)

