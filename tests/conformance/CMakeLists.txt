# The conformance library is part of the product (vkgesture conformance); its GoogleTest
# front end is built with the other tests.
add_library(vkg_conformance conformance.cpp registry.cpp fill_cases.cpp gemm_cases.cpp eltwise_cases.cpp
  skin_cases.cpp)
vkg_target_defaults(vkg_conformance)
target_link_libraries(vkg_conformance PUBLIC vkg_runtime vkg_nn vkg_body vkg_render)

if(BUILD_TESTING)
  vkg_add_test(conformance_test SOURCES conformance_test.cpp LIBS vkg_conformance vkg_test_common)
endif()
