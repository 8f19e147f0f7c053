add_library(vkg_audio_test_signals STATIC signals.cpp)
vkg_target_defaults(vkg_audio_test_signals)
target_link_libraries(vkg_audio_test_signals PUBLIC PkgConfig::SNDFILE)

vkg_add_test(audio_test
  SOURCES clock_test.cpp decode_test.cpp features_test.cpp import_test.cpp onsets_test.cpp
          prosody_test.cpp resample_test.cpp speech_test.cpp write_wav_test.cpp
  LIBS vkg_audio vkg_audio_test_signals)

add_test(NAME audio_cli_features
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_features.sh $<TARGET_FILE:vkgesture>)
set_tests_properties(audio_cli_features PROPERTIES SKIP_RETURN_CODE 77)

# Bad inputs: each must fail with one error line that names the file and the problem.
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
vkg_add_cli_failure_test(audio_cli_text_as_wav CODE 2 REGEX "text\\.wav: not a readable audio file"
                         ARGS features ${data}/text.wav --out bad.npy)
vkg_add_cli_failure_test(audio_cli_empty_wav CODE 2 REGEX "empty\\.wav: the file is empty"
                         ARGS features ${data}/empty.wav --out bad.npy)
vkg_add_cli_failure_test(audio_cli_truncated_header CODE 2 REGEX "truncated_header\\.wav: not a readable"
                         ARGS features ${data}/truncated_header.wav --out bad.npy)
vkg_add_cli_failure_test(audio_cli_truncated_data CODE 2
                         REGEX "truncated_data\\.wav: truncated: the header declares 32000 bytes"
                         ARGS features ${data}/truncated_data.wav --out bad.npy)
vkg_add_cli_failure_test(audio_cli_missing_wav CODE 2 REGEX "nowhere\\.wav: no such file"
                         ARGS features ${data}/nowhere.wav --out bad.npy)
vkg_add_cli_failure_test(audio_cli_npy_shape CODE 2 REGEX "shape_28\\.npy: expected shape \\[\\*, 29\\]"
                         ARGS features ${data}/shape_28.npy --feature-fps 50 --out bad.npy)
vkg_add_cli_failure_test(audio_cli_npy_nan CODE 2 REGEX "nan\\.npy: non-finite value"
                         ARGS features ${data}/nan.npy --feature-fps 50 --out bad.npy)
vkg_add_cli_failure_test(audio_cli_npy_needs_rate CODE 2 REGEX "nan\\.npy: give --feature-fps"
                         ARGS features ${data}/nan.npy --out bad.npy)
vkg_add_cli_failure_test(audio_cli_rate_for_audio CODE 2 REGEX "--feature-fps applies to imported"
                         ARGS features ${data}/text.wav --feature-fps 50 --out bad.npy)
vkg_add_cli_failure_test(audio_cli_bad_fps CODE 2 REGEX "--fps"
                         ARGS features ${data}/text.wav --fps 0 --out bad.npy)
