# How the build is batched, so that a cold build on two cores fits (docs/tests.md, "Running
# them"). Most of a translation unit's time goes to the third-party headers it includes (CLI11,
# GoogleTest, Eigen, nlohmann/json, Ceres) and to the inline code it instantiates from them, so
# each library and tool compiles its sources in batches of VKG_UNITY_BATCH (a unity build), and
# every test executable compiles its files one by one (each test file stands alone) on one
# precompiled GoogleTest/GMock header.
option(VKG_UNITY_BUILD "Compile each target's sources in batches (faster cold builds)" ON)
set(VKG_UNITY_BATCH 8 CACHE STRING "Sources per unity batch")
# ccache caches a file compiled on a precompiled header only with this sloppiness (else it
# compiles it every time, "could_not_use_precompiled_header").
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache$")
  set(CMAKE_CXX_COMPILER_LAUNCHER env CCACHE_SLOPPINESS=pch_defines,time_macros
                                  ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

function(vkg_batch_sources target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${VKG_UNITY_BUILD}
                                             UNITY_BUILD_BATCH_SIZE ${VKG_UNITY_BATCH})
endfunction()

# One precompiled header for all the tests; a test target takes it with vkg_reuse_test_pch.
# Built with the flags every test compiles with (vkg_target_defaults and GoogleTest's), which
# GCC requires of a header it reuses; -Winvalid-pch under -Werror fails a test whose flags
# drift from them instead of silently parsing the headers again.
function(vkg_add_test_pch)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp
       CONTENT "// The translation unit that builds the tests' precompiled header.\n")
  add_library(vkg_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
  vkg_target_defaults(vkg_test_pch)
  target_link_libraries(vkg_test_pch PRIVATE GTest::gtest GTest::gmock)
  target_precompile_headers(vkg_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>)
endfunction()

function(vkg_reuse_test_pch target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD OFF)
  target_precompile_headers(${target} REUSE_FROM vkg_test_pch)
  target_compile_options(${target} PRIVATE -Winvalid-pch)
endfunction()
