vkg_add_test(runtime_test SOURCES recorder_test.cpp binding_test.cpp buffer_test.cpp pipeline_test.cpp
             LIBS vkg_runtime vkg_nn vkg_test_common)
