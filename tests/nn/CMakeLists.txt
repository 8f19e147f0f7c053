# The nn suite: every *_test.cpp here is one executable's source.
file(GLOB nn_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vkg_add_test(nn_test SOURCES ${nn_test_sources} LIBS vkg_nn vkg_test_common)
