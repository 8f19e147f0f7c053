# The GoogleTest front end of the conformance registry (conformance/, a library of its own).
vkg_add_test(conformance_test SOURCES conformance_test.cpp LIBS vkg_conformance vkg_test_common)
# Two processes, so that ctest -j compiles the suite's pipelines on two cores.
set_tests_properties(conformance_test PROPERTIES ENVIRONMENT "VKG_CONFORMANCE_PART=rest")
add_test(NAME conformance_gemm_test COMMAND conformance_test)
set_tests_properties(conformance_gemm_test PROPERTIES ENVIRONMENT "VKG_CONFORMANCE_PART=gemm")
