# The engine's op tests: hand-computed cases, finite-difference checks of the backward
# kernels, optimizer replays, the parameter registry and tensors.
file(GLOB nn_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vkg_add_test(nn_test SOURCES ${nn_test_sources} LIBS vkg_nn vkg_conformance vkg_test_common)
