# The engine's op tests: hand-computed cases, finite-difference checks of the backward
# kernels, optimizer replays, the parameter registry and tensors.
file(GLOB nn_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vkg_add_test(nn_test SOURCES ${nn_test_sources} LIBS vkg_nn vkg_conformance vkg_test_common)
# The convolution tile rules under each lavapipe profile, whichever the host would get.
foreach(profile lavapipe-avx512 lavapipe-avx2)
  add_test(NAME conv_plan_${profile}_test COMMAND nn_test --gtest_filter=ConvPlan.*)
  set_tests_properties(conv_plan_${profile}_test PROPERTIES ENVIRONMENT "VKG_TILE_PROFILE=${profile}")
endforeach()
