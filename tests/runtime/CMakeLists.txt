vkg_add_test(runtime_test SOURCES recorder_test.cpp binding_test.cpp buffer_test.cpp pipeline_test.cpp
             LIBS vkg_runtime vkg_nn vkg_test_common)
# Links only the hazard tracker: these tests run without a Vulkan device or loader.
vkg_add_test(hazards_test SOURCES hazards_test.cpp LIBS vkg_hazards)
