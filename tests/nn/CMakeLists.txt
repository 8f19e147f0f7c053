# nn op tests: hand-computed cases, finite-difference checks of the backward kernels, and
# optimizer replays. Every *_test.cpp here joins the one nn_test executable.
file(GLOB nn_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER nn_test_sources EXCLUDE REGEX "_command_test\\.cpp$")
vkg_add_test(nn_test SOURCES ${nn_test_sources} LIBS vkg_nn vkg_conformance vkg_test_common)

# The forward / train-step commands run as a user runs them.
vkg_add_test(interchange_command_test SOURCES interchange_command_test.cpp
  LIBS vkg_nn vkg_conformance vkg_test_common)
target_compile_definitions(interchange_command_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(interchange_command_test vkgesture)
