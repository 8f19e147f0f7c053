file(GLOB metrics_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vkg_add_test(metrics_test SOURCES ${metrics_test_sources}
  LIBS vkg_metrics vkg_synthetic vkg_body_test_common vkg_speaker_test_clips)
# On the precompiled header GCC 12 reports a false -Warray-bounds inside std::string for this
# file's vector<string>::push_back (the same file compiles clean without the header), so this
# one file parses GoogleTest itself.
set_source_files_properties(metrics_verdict_test.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

# evaluate's bad inputs (InputErrors: exit code 2).
vkg_add_cli_failure_test(metrics_cli_evaluate_missing REGEX "nowhere\\.npz: no such file" CODE 2
                         ARGS evaluate --reference nowhere.npz --motion nowhere.npz)
vkg_add_cli_failure_test(metrics_cli_evaluate_empty_folder
                         REGEX "metrics: no motion \\.npz files" CODE 2
                         ARGS evaluate --reference ${CMAKE_CURRENT_SOURCE_DIR}
                              --motion ${CMAKE_CURRENT_SOURCE_DIR})
