# The GPU-vs-CPU conformance registry, a library of the product: `vkgesture conformance`
# runs it on a user's driver, and tests/conformance/ drives it from GoogleTest. Each family
# is one *_cases.cpp.
file(GLOB case_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cases.cpp)
add_library(vkg_conformance conformance.cpp registry.cpp ${case_sources})
vkg_target_defaults(vkg_conformance)
target_link_libraries(vkg_conformance PUBLIC vkg_runtime vkg_nn)
foreach(lib vkg_body vkg_render vkg_audio)
  if(TARGET ${lib})
    target_link_libraries(vkg_conformance PUBLIC ${lib})
  endif()
endforeach()
