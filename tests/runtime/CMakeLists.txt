vkg_add_test(runtime_test SOURCES recorder_test.cpp binding_test.cpp buffer_test.cpp pipeline_test.cpp
             gemm_plan_test.cpp
             LIBS vkg_runtime vkg_nn vkg_test_common)
# Links only the hazard tracker: these tests run without a Vulkan device or loader.
vkg_add_test(hazards_test SOURCES hazards_test.cpp LIBS vkg_hazards)
# Needs no device: the profile table and the host CPU's description. The second entry is the
# same binary seen through Mesa's override, as an AVX2 machine's lavapipe would be.
vkg_add_test(tile_profile_test SOURCES tile_profile_test.cpp LIBS vkg_runtime)
add_test(NAME tile_profile_avx2_test COMMAND tile_profile_test)
set_tests_properties(tile_profile_avx2_test PROPERTIES ENVIRONMENT "GALLIUM_OVERRIDE_CPU_CAPS=avx")
