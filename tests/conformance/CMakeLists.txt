# The conformance library is part of the product (vkgesture conformance); its GoogleTest
# front end is built with the other tests. Each family is one *_cases.cpp.
file(GLOB case_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cases.cpp)
add_library(vkg_conformance conformance.cpp registry.cpp ${case_sources})
vkg_target_defaults(vkg_conformance)
target_link_libraries(vkg_conformance PUBLIC vkg_runtime vkg_nn)
foreach(lib vkg_body vkg_render vkg_audio)
  if(TARGET ${lib})
    target_link_libraries(vkg_conformance PUBLIC ${lib})
  endif()
endforeach()

if(BUILD_TESTING)
  vkg_add_test(conformance_test SOURCES conformance_test.cpp LIBS vkg_conformance vkg_test_common)
  # Two processes, so that ctest -j compiles the suite's pipelines on two cores.
  set_tests_properties(conformance_test PROPERTIES ENVIRONMENT "VKG_CONFORMANCE_PART=rest")
  add_test(NAME conformance_gemm_test COMMAND conformance_test)
  set_tests_properties(conformance_gemm_test PROPERTIES ENVIRONMENT "VKG_CONFORMANCE_PART=gemm")
endif()
