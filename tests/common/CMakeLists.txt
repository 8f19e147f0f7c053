add_library(vkg_test_common STATIC test_device.cpp)
vkg_target_defaults(vkg_test_common)
target_link_libraries(vkg_test_common PUBLIC vkg_runtime GTest::gtest)
