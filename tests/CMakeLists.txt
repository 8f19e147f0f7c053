# One GoogleTest executable per suite, one ctest entry per executable. Each module's tests
# live in tests/<module>/ with their own CMakeLists.txt.
function(vkg_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  vkg_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "VKG_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}")
endfunction()

# A command-line case: `vkgesture ARGS...` must exit non-zero (exactly CODE when given: 2 for
# bad input, 1 for an internal failure) with one line on stderr of the form "error: ..."
# matching REGEX. ENV sets variables for that run.
function(vkg_add_cli_failure_test name)
  cmake_parse_arguments(T "" "REGEX;CODE" "ARGS;ENV" ${ARGN})
  if(NOT DEFINED T_CODE)
    set(T_CODE any)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/expect_failure.sh "${T_REGEX}" ${T_CODE}
                   env ${T_ENV} $<TARGET_FILE:vkgesture> ${T_ARGS}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

add_subdirectory(common)
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_dirs)
foreach(dir ${test_dirs})
  get_filename_component(leaf ${dir} NAME)
  # common/ comes first.
  if(leaf STREQUAL "common")
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
